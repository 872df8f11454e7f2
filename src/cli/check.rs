//! `solidpend check` (evaluate `[check]` bounds, print a row each, JUnit XML) and
//! `solidpend convergence` (dt-halving study and its plots).

use std::path::{Path, PathBuf};

use solidpend::analysis::{self, Analysis, CheckResult, Prepared};
use solidpend::convergence::StudyError;
use solidpend::output::{self, Kind};
use solidpend::render::{self, tables};
use solidpend::scenario::Scenario;
use solidpend::spec::SolverId;

use super::progress::Progress;
use super::{CliError, Format, load_all};

pub(super) fn check_command(
    paths: &[PathBuf],
    format: Format,
    junit: Option<&Path>,
    jobs: Option<usize>,
    baseline: Option<(&Path, f64, bool)>,
) -> Result<(), CliError> {
    let pool = super::pool(jobs)?;
    if let Some(path) = junit {
        let files: Vec<&Path> = paths.iter().map(PathBuf::as_path).collect();
        let folders: Vec<&Path> = baseline.map(|(dir, _, _)| dir).into_iter().collect();
        super::diff::check_junit(path, &folders, &files)?;
    }
    // The baseline is read, and refused if it is not one, before any work.
    if let Some((_, tolerance, _)) = baseline {
        solidpend::diff::check_tolerance(tolerance)?;
    }
    let base = baseline
        .map(|(dir, _, _)| solidpend::diff::load(dir, "--baseline"))
        .transpose()?;
    let scenarios = load_all(paths)?;
    if let (Some(side), Some((dir, _, _))) = (&base, baseline) {
        super::diff::check_baseline_matches(side, dir, &scenarios)?;
    }
    let prepared = scenarios
        .into_iter()
        .map(|s| analysis::prepare(s, None))
        .collect::<Result<Vec<Prepared>, _>>()?;
    let total: usize = prepared.iter().map(Prepared::tasks).sum();
    let progress = Progress::new(total as u64);
    let mut analyses: Vec<Analysis> = Vec::new();
    for p in prepared {
        let name = p.scenario.name.clone();
        if p.scenario.checks.is_empty() && base.is_none() {
            progress.suspend(|| eprintln!("warning: {name}: no [check] table; nothing to check"));
            continue;
        }
        let start = |id: SolverId| progress.start(&name, id.as_str());
        analyses.push(pool.install(|| analysis::execute(p, &start, &analysis::Nowhere))?);
    }
    progress.finish();
    let per_scenario: Vec<(&str, &[CheckResult])> = analyses
        .iter()
        .map(|a| (a.scenario.name.as_str(), a.checks.as_slice()))
        .collect();
    let rows: Vec<(&str, &CheckResult)> = per_scenario
        .iter()
        .flat_map(|(name, results)| results.iter().map(move |r| (*name, r)))
        .collect();
    let failed = rows.iter().filter(|(_, r)| !r.passed()).count();
    let compared = match (&base, baseline) {
        (Some(side), Some((_, tolerance, strict))) => {
            let runs = analyses
                .iter()
                .map(|a| (a.scenario.source.clone(), render::summary::value(a)))
                .collect();
            let options = super::diff::Options {
                tolerance,
                format: super::diff::DiffFormat::Text,
                junit: None,
                out: None,
                strict,
            };
            Some((
                super::diff::against_baseline(side, runs, &options)?,
                options,
            ))
        }
        _ => None,
    };
    if let Some(path) = junit {
        // With --baseline, the diff's suites after the bounds': a regressed value fails there.
        let more = compared.as_ref().map_or((0, 0, String::new()), |(d, _)| {
            render::diff::junit_suites(d)
        });
        let xml = render::junit::render_with(&per_scenario, more);
        output::write_file(path, xml.as_bytes())?;
    }
    match format {
        Format::Text => {
            if !(compared.is_some() && rows.is_empty()) {
                print!("{}", tables::checks(&rows, true).text(""));
                println!("{} passed, {failed} failed", rows.len() - failed);
            }
            if let Some((d, _)) = &compared {
                println!();
                print!("{}", render::diff::text(d));
            }
        }
        Format::Json => {
            let json: Vec<_> = rows
                .iter()
                .map(|(name, r)| {
                    let mut v = serde_json::to_value(r).expect("serializable");
                    v["scenario"] = serde_json::json!(name);
                    v
                })
                .collect();
            // With --baseline, one document: the checks and the diff.
            let json = match &compared {
                Some((d, _)) => serde_json::json!({
                    "checks": json,
                    "baseline": render::diff::json(d),
                }),
                None => serde_json::json!(json),
            };
            println!(
                "{}",
                serde_json::to_string_pretty(&json).expect("serializable")
            );
        }
    }
    let baseline_verdict = compared
        .as_ref()
        .map(|(d, o)| super::diff::verdict(d, o.strict));
    if failed > 0 {
        return Err(CliError::ChecksFailed);
    }
    if let Some(v) = baseline_verdict {
        v?;
    }
    let solvers_failed: usize = analyses.iter().map(|a| a.failed.len()).sum();
    if solvers_failed > 0 {
        for f in analyses.iter().flat_map(|a| &a.failed) {
            eprintln!("warning: {}", f.sentence());
        }
        return Err(CliError::SolversFailed(solvers_failed));
    }
    Ok(())
}

pub(super) fn convergence_command(
    path: &Path,
    solver: SolverId,
    levels: u32,
    out: &Path,
    format: Format,
) -> Result<(), CliError> {
    super::check_writable(out, "--out")?;
    output::check_names(out)?;
    let scenario = Scenario::load(path)?;
    // Every refusal before any work, the periodic orbit's search included.
    let refined =
        solidpend::convergence::refined(&scenario.name, &scenario.solvers, solver, levels)?;
    scenario.check_study_steps("--levels", levels, &refined)?;
    let name = scenario.name.clone();
    // Beside the scenario's folder, never in it: `run` replaces DIR/<name>/ whole and would
    // delete them. One file per solver and plot, so studies of several solvers coexist in a
    // folder of its own kind; anything else at its place is refused before the study runs.
    let dir = out.join(format!("{name}-convergence"));
    output::check_folder(&dir, Kind::Convergence, &[path])?;
    // The names `render::convergence::figures` gives its two plots.
    let plot_names: Vec<String> = ["convergence.svg", "work-precision.svg"]
        .iter()
        .map(|f| format!("{solver}-{f}"))
        .collect();
    output::check_files(
        &dir,
        &plot_names.iter().map(String::as_str).collect::<Vec<_>>(),
    )?;
    let prepared = analysis::prepare(scenario, Some(&[]))?;
    let study = solidpend::convergence::study(&prepared, solver, levels).map_err(|e| match e {
        StudyError::Input(e) => CliError::Input(e),
        StudyError::Solve(e) => CliError::Solve(e),
    })?;
    let files: Vec<(String, Vec<u8>)> = render::convergence::figures(&study)
        .into_iter()
        .map(|(f, bytes)| (format!("{solver}-{f}"), bytes))
        .collect();
    output::ensure_folder(&dir, Kind::Convergence, &[])?;
    for (file, bytes) in &files {
        output::write_file(&dir.join(file), bytes)?;
    }
    let plots: Vec<String> = files
        .iter()
        .map(|(f, _)| dir.join(f).display().to_string())
        .collect();
    match format {
        Format::Text => {
            print!("{}", study.table());
            println!(
                "{}",
                render::report::verdict::convergence_sentence(solver, &study.convergence)
            );
            println!("plots: {}", plots.join(", "));
        }
        Format::Json => {
            let mut v = serde_json::to_value(&study).expect("serializable");
            v["plots"] = serde_json::json!(plots);
            println!(
                "{}",
                serde_json::to_string_pretty(&v).expect("serializable")
            );
        }
    }
    Ok(())
}
