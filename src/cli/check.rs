//! `solidpend check` (evaluate `[check]` bounds, print a row each, JUnit XML) and
//! `solidpend convergence` (dt-halving study and its plots).

use std::path::PathBuf;

use solidpend::convergence::StudyError;
use solidpend::run::{self, Prepared};
use solidpend::scenario::Scenario;
use solidpend::{check, output};

use super::progress::Progress;
use super::{CliError, Format, load_all};

pub(super) fn check_command(
    paths: &[PathBuf],
    format: Format,
    junit: Option<&std::path::Path>,
) -> Result<(), CliError> {
    let prepared = load_all(paths)?
        .into_iter()
        .map(|s| run::prepare(s, None))
        .collect::<Result<Vec<Prepared>, _>>()?;
    let total: usize = prepared.iter().map(|p| p.specs.len()).sum();
    let progress = Progress::new(total as u64);
    let mut results = Vec::new();
    for p in prepared {
        let name = p.scenario.name.clone();
        if p.scenario.checks.is_empty() {
            progress.suspend(|| eprintln!("warning: {name}: no [check] table; nothing to check"));
            continue;
        }
        let outcome = run::execute(p, &mut |id| progress.start(&name, id))?;
        results.extend(check::evaluate(&outcome));
    }
    progress.finish();
    if let Some(path) = junit {
        output::write_file(path, check::junit(&results).as_bytes())?;
    }
    match format {
        Format::Text => {
            println!(
                "{:<16} {:<22} {:<10} {:<9} {:>11}  {:<22} result",
                "scenario", "solver", "quantity", "metric", "measured", "bound"
            );
            for r in &results {
                println!(
                    "{:<16} {:<22} {:<10} {:<9} {:>11.3e}  {:<22} {}",
                    r.scenario,
                    r.solver,
                    r.quantity,
                    r.metric.name(),
                    r.measured,
                    r.bound_text(),
                    if r.pass { "pass" } else { "FAIL" }
                );
            }
            let failed = results.iter().filter(|r| !r.pass).count();
            println!("{} passed, {failed} failed", results.len() - failed);
        }
        Format::Json => println!(
            "{}",
            serde_json::to_string_pretty(&results).expect("serializable")
        ),
    }
    if results.iter().any(|r| !r.pass) {
        return Err(CliError::ChecksFailed);
    }
    Ok(())
}

pub(super) fn convergence_command(
    path: &std::path::Path,
    solver: &str,
    levels: u32,
    out: &std::path::Path,
) -> Result<(), CliError> {
    let scenario = Scenario::load(path)?;
    let prepared = run::prepare(scenario, Some(&[]))?;
    let study = solidpend::convergence::study(&prepared, solver, levels).map_err(|e| match e {
        StudyError::Input(e) => CliError::Input(e),
        StudyError::Solve(e) => CliError::Solve(e),
    })?;
    print!("{}", study.table());
    let name = prepared.scenario.name.clone();
    let files = study.figures();
    let dir = out.join(&name);
    for (file, bytes) in &files {
        output::write_file(&dir.join(file), bytes)?;
    }
    println!(
        "plots: {}",
        files
            .iter()
            .map(|(f, _)| dir.join(f).display().to_string())
            .collect::<Vec<_>>()
            .join(", ")
    );
    Ok(())
}
