//! `solidpend run`: run every scenario's solvers, write its folder, print a summary table.

use std::path::PathBuf;

use serde_json::json;

use solidpend::analysis::{self, Prepared};
use solidpend::spec::SolverId;
use solidpend::{output, render};

use super::progress::Progress;
use super::{CliError, Format, load_all};

pub(super) fn run_command(
    paths: &[PathBuf],
    out: &std::path::Path,
    selection: Option<&[SolverId]>,
    convergence: Option<u32>,
    jobs: Option<usize>,
    format: Format,
) -> Result<(), CliError> {
    let pool = super::pool(jobs)?;
    // Everything that can be refused is refused before anything runs or is written.
    super::check_writable(out, "--out")?;
    let prepared = load_all(paths)?
        .into_iter()
        .map(|s| {
            let s = match convergence {
                None => s,
                Some(1) => s.with_convergence(None, "--convergence")?,
                Some(n) => s.with_convergence(Some(n), "--convergence")?,
            };
            analysis::prepare(s, selection)
        })
        .collect::<Result<Vec<Prepared>, _>>()?;
    let now = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let invocation = render::Invocation {
        command: std::env::args().collect(),
        started_utc: render::utc(now),
    };
    let total: usize = prepared.iter().map(Prepared::tasks).sum();
    let progress = Progress::new(total as u64);
    let mut reports = Vec::new();
    for p in prepared {
        let name = p.scenario.name.clone();
        let a = pool.install(|| analysis::execute(p, &|id| progress.start(&name, id.as_str())))?;
        let dir = output::write_scenario(out, &name, &render::scenario_files(&a, &invocation))?;
        progress.suspend(|| {
            for w in &a.warnings {
                eprintln!("warning: {name}: {}", w.message);
            }
            if format == Format::Text {
                print!("{}", render::console::run_text(&a, &dir));
            }
        });
        reports.push((a, dir));
    }
    progress.finish();
    let failed: usize = reports.iter().map(|(a, _)| a.failed.len()).sum();
    // Several scenarios: an index across them beside their folders.
    if reports.len() >= 2 {
        let analyses: Vec<_> = reports.iter().map(|(a, _)| a).collect();
        for (name, bytes) in render::index::render(&analyses) {
            output::write_file(&out.join(&name), &bytes)?;
        }
    }
    match format {
        Format::Text => {}
        Format::Json => {
            let all: Vec<_> = reports
                .iter()
                .map(|(a, dir)| {
                    let mut summary = render::summary::value(a);
                    summary["out"] = json!(dir);
                    summary["run"] = render::summary::run_value(a, &invocation);
                    summary
                })
                .collect();
            println!(
                "{}",
                serde_json::to_string_pretty(&all).expect("serializable")
            );
        }
    }
    if failed > 0 {
        return Err(CliError::SolversFailed(failed));
    }
    Ok(())
}
