//! `solidpend run`: run every scenario's solvers, write its folder, print a summary table.

use std::fmt::Write as _;
use std::path::PathBuf;

use serde_json::json;

use solidpend::output;
use solidpend::periodic::Stability;
use solidpend::run::{self, Outcome, Prepared};

use super::progress::Progress;
use super::{CliError, Format, load_all};

pub(super) fn run_command(
    paths: &[PathBuf],
    out: &std::path::Path,
    selection: Option<&[String]>,
    format: Format,
) -> Result<(), CliError> {
    // Everything that can be refused is refused before anything runs or is written.
    let prepared = load_all(paths)?
        .into_iter()
        .map(|s| run::prepare(s, selection))
        .collect::<Result<Vec<Prepared>, _>>()?;
    let total: usize = prepared.iter().map(|p| p.specs.len()).sum();
    let progress = Progress::new(total as u64);
    let mut reports = Vec::new();
    for p in prepared {
        let name = p.scenario.name.clone();
        let outcome = run::execute(p, &mut |id| progress.start(&name, id))?;
        let dir = output::write_scenario(out, &name, &output::render(&outcome))?;
        progress.suspend(|| {
            for w in &outcome.warnings {
                eprintln!("warning: {name}: {}", w.message);
            }
            if format == Format::Text {
                print!("{}", run_text(&outcome, &dir));
            }
        });
        reports.push((outcome, dir));
    }
    progress.finish();
    match format {
        Format::Text => {}
        Format::Json => {
            let all: Vec<_> = reports
                .iter()
                .map(|(o, dir)| {
                    json!({
                        "name": o.prepared.scenario.name,
                        "out": dir,
                        "initial": o.prepared.initial,
                        "periodic_orbit": o.prepared.orbit,
                        "warnings": o.warnings,
                        "solvers": o.solver_summaries(),
                    })
                })
                .collect();
            println!(
                "{}",
                serde_json::to_string_pretty(&all).expect("serializable")
            );
        }
    }
    Ok(())
}

fn run_text(outcome: &Outcome, dir: &std::path::Path) -> String {
    let p = &outcome.prepared;
    let mut s = String::new();
    let _ = writeln!(s, "{}  ->  {}", p.scenario.name, dir.display());
    let x = p.initial;
    match &p.orbit {
        Some(o) => {
            let _ = writeln!(
                s,
                "  initial: periodic orbit theta = {:.6e}, phi = {:.6e} rad, theta_dot = {:.6e}, phi_dot = {:.6e} rad/s",
                x[0], x[1], x[2], x[3]
            );
            let _ = writeln!(
                s,
                "           residual {:.1e} after {} Newton iterations; max |Floquet multiplier| = {:.9} ({})",
                o.residual,
                o.iterations,
                o.max_modulus,
                match o.stability {
                    Stability::Stable => "stable",
                    Stability::Unstable => "UNSTABLE",
                }
            );
        }
        None => {
            let _ = writeln!(
                s,
                "  initial: theta = {}, phi = {} rad, theta_dot = {}, phi_dot = {} rad/s",
                x[0], x[1], x[2], x[3]
            );
        }
    }
    let _ = writeln!(
        s,
        "  {:<16} {:>9} {:>10} {:>10}  {:>11} {:>11} {:>11} {:>11}",
        "solver", "wall [s]", "steps", "rhs evals", "theta", "phi", "theta_dot", "phi_dot"
    );
    for r in &outcome.runs {
        let c = r.trajectory.cost;
        let errs = match &r.error {
            Some(e) => {
                e.0.iter()
                    .map(|d| format!("{:>11.3e}", d.max_abs))
                    .collect::<Vec<_>>()
                    .join(" ")
            }
            None => format!("{:>47}", "(the yardstick)"),
        };
        let _ = writeln!(
            s,
            "  {:<16} {:>9.3} {:>10} {:>10}  {}",
            r.spec.id(),
            c.wall_s,
            c.steps,
            c.rhs_evals.map_or("-".to_string(), |n| n.to_string()),
            errs
        );
    }
    let _ = writeln!(s, "  (errors: max |solver - reference| in rad and rad/s)");
    s
}
