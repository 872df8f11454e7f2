//! `solidpend claims FILE`: judge a claims file's claims in each of its worlds and write the
//! ledger `DIR/claims-<name>/`. The ledger reports: the exit code is 0 whatever the verdicts,
//! unless `--fail-on WORLD` asks for 1 when any claim fails in that world (for CI).

use std::path::Path;

use solidpend::claims::{self, ClaimsError};
use solidpend::error::InputError;
use solidpend::output::Kind;
use solidpend::render::claims::{headline, sentence, world_name};
use solidpend::spec::SolverId;
use solidpend::{output, render};

use super::progress::Progress;
use super::{CliError, Format};

pub(super) fn claims_command(
    file: &Path,
    out: &Path,
    fail_on: Option<SolverId>,
    jobs: Option<usize>,
    format: Format,
) -> Result<(), CliError> {
    let pool = super::pool(jobs)?;
    super::check_writable(out, "--out")?;
    let spec = claims::read(file)?;
    if let Some(w) = fail_on
        && !spec.worlds.contains(&w)
    {
        return Err(InputError::Argument {
            message: format!(
                "--fail-on {w}: {} judges its claims in {} only",
                spec.file,
                spec.worlds
                    .iter()
                    .map(|w| w.to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        }
        .into());
    }
    // The ledger's folder is replaced only if it is a ledger holding none of the inputs.
    let folder = out.join(format!("claims-{}", spec.name));
    let inputs: Vec<&Path> = std::iter::once(file)
        .chain(
            spec.scenarios
                .iter()
                .map(|(_, s)| Path::new(s.source.as_str())),
        )
        .collect();
    output::check_folder(&folder, Kind::Claims, &inputs)?;
    let progress = Progress::new(spec.scenarios.len() as u64);
    let ledger = pool
        .install(|| claims::evaluate(spec, &|name| progress.start(name, "claims")))
        .map_err(|e| match e {
            ClaimsError::Input(e) => CliError::Input(e),
            ClaimsError::Solve(e) => CliError::Solve(e),
        })?;
    progress.finish();
    let dir = output::write_scenario(
        out,
        &format!("claims-{}", ledger.name),
        Kind::Claims,
        &render::claims::files(&ledger),
    )?;
    match format {
        Format::Text => {
            println!("{}", headline(&ledger));
            for j in &ledger.judged {
                println!("- {}", sentence(&ledger, j));
            }
            println!("ledger: {}", dir.join("claims.html").display());
        }
        Format::Json => {
            let mut v = render::claims::json(&ledger);
            v["out"] = serde_json::json!(dir);
            println!(
                "{}",
                serde_json::to_string_pretty(&v).expect("serializable")
            );
        }
    }
    if let Some(w) = fail_on {
        let (_, fails, _) = ledger.count(w);
        if fails > 0 {
            eprintln!("{fails} claim(s) fail in {} (--fail-on {w})", world_name(w));
            return Err(CliError::ClaimsFailed(fails));
        }
    }
    Ok(())
}
