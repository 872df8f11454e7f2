//! Command-line interface: flag parsing (clap) and dispatch to the `run`, `check`,
//! `convergence`, `sweep`, `sweep-merge`, `claims`, `diff` and `explain` commands, each in its own
//! file, with their text and JSON printing and the progress bar. Inputs are all validated before any solver runs, and outputs
//! are written only once everything they depend on is known good.

mod check;
mod claims;
mod diff;
mod explain;
mod progress;
mod run;
mod shard;
mod sweep;

use std::path::PathBuf;

use clap::{Parser, Subcommand, ValueEnum};

use solidpend::error::{InputError, OutputError, SolveError};
use solidpend::scenario::Scenario;
use solidpend::spec::SolverId;

#[derive(Parser)]
#[command(
    name = "solidpend",
    version,
    about = "Cross-validate the large-parameter solid pendulum model against independent solvers"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run the scenarios' solvers and write DIR/<name>/<solver>.csv and summary.json.
    Run {
        /// Scenario files (TOML); with none, the embedded paper scenario with h = 200.
        scenarios: Vec<PathBuf>,
        /// Output folder.
        #[arg(long, default_value = "reports")]
        out: PathBuf,
        /// Only these solvers (comma-separated ids); `reference` always runs.
        #[arg(long, value_delimiter = ',', value_parser = parse_solver)]
        solvers: Option<Vec<SolverId>>,
        /// Rerun every fixed-step solver at dt/2, ..., dt/2^(N-1) and report the observed order,
        /// the extrapolated error and whether it converges to the exact equations (N from 3 to
        /// 6; 1 turns a scenario's own `[convergence]` off).
        #[arg(long, value_name = "N")]
        convergence: Option<u32>,
        /// Worker threads for the solvers; default: the machine's cores, at most 4 per core.
        /// The results are the same bytes for any N.
        #[arg(long, value_name = "N")]
        jobs: Option<usize>,
        #[arg(long, value_enum, default_value_t = Format::Text)]
        format: Format,
    },
    /// Run the scenarios and evaluate their [check] bounds: exit 0 when all pass, 1 when any fails.
    Check {
        /// Scenario files; with none, the embedded default.
        scenarios: Vec<PathBuf>,
        #[arg(long, value_enum, default_value_t = Format::Text)]
        format: Format,
        /// Also write the results as JUnit XML to this file.
        #[arg(long)]
        junit: Option<PathBuf>,
        /// Worker threads for the solvers; default: the machine's cores, at most 4 per core.
        #[arg(long, value_name = "N")]
        jobs: Option<usize>,
        /// Also diff the runs against the reports of the same scenarios in DIR (a folder of
        /// reports, such as the committed `reports/`): exit 1 when a value regressed, as
        /// `solidpend diff DIR <these runs>` would. Scenarios without [check] run too.
        #[arg(long, value_name = "DIR")]
        baseline: Option<PathBuf>,
        /// With --baseline: a relative change up to REL is unchanged.
        #[arg(long, value_name = "REL", allow_negative_numbers = true, default_value_t = solidpend::diff::DEFAULT_TOLERANCE, requires = "baseline")]
        tolerance: f64,
        /// With --baseline: exit 1 on any change, not only a regression.
        #[arg(long, requires = "baseline")]
        strict: bool,
    },
    /// Compare two runs: OLD and NEW are each a report folder, a folder of them (sweeps and
    /// claims ledgers too) or a summary.json. Exit 0 when nothing regressed, 1 when a value
    /// regressed (or, with --strict, anything changed), 2 on bad input (docs/ci.md).
    Diff {
        old: PathBuf,
        new: PathBuf,
        /// A relative change up to REL is unchanged (as is a value below the reference's
        /// measured resolution on both sides).
        #[arg(long, value_name = "REL", allow_negative_numbers = true, default_value_t = solidpend::diff::DEFAULT_TOLERANCE)]
        tolerance: f64,
        #[arg(long, value_enum, default_value_t = diff::DiffFormat::Text)]
        format: diff::DiffFormat,
        /// Also write JUnit XML to this file: a failing test case per regressed value.
        #[arg(long, value_name = "FILE")]
        junit: Option<PathBuf>,
        /// Also write DIR/diff/ (diff.txt, diff.md, diff.json, diff.html with the changed
        /// figures side by side).
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// Exit 1 on any change (a value, an input, a document on one side only), not only a
        /// regression.
        #[arg(long)]
        strict: bool,
    },
    /// Rerun a fixed-step solver at dt, dt/2, ... and report the error and observed order per
    /// level, with convergence and work-precision plots written to DIR/<name>-convergence/.
    Convergence {
        scenario: PathBuf,
        /// The solver to refine (rk4, paper-ode or a rapier formulation); default rk4.
        #[arg(long, default_value = "rk4", value_parser = parse_solver)]
        solver: SolverId,
        /// How many levels (dt, dt/2, ..., dt/2^(N-1)), 3 to 12; the finest level of each
        /// refined solver may take at most 1e9 steps, as in `run --convergence`.
        #[arg(long, default_value_t = 4)]
        levels: u32,
        /// Output folder for the plots.
        #[arg(long, default_value = "reports")]
        out: PathBuf,
        #[arg(long, value_enum, default_value_t = Format::Text)]
        format: Format,
    },
    /// Run a sweep file's points (a base scenario over one to three axes) and write
    /// DIR/<name>/points.csv, summary.json and a report with maps; a rerun resumes.
    Sweep {
        /// The sweep file (TOML; docs/sweeps.md).
        sweep: PathBuf,
        /// Output folder.
        #[arg(long, default_value = "reports")]
        out: PathBuf,
        /// Worker threads; default: the machine's cores, at most 4 per core.
        #[arg(long, value_name = "N")]
        jobs: Option<usize>,
        /// Run only shard K of N (points K, K+N, ...) into DIR/<name>/shards/K-of-N.csv;
        /// `slurm` takes K and N from the Slurm job array.
        #[arg(long, value_name = "K/N|slurm")]
        shard: Option<String>,
        #[arg(long, value_enum, default_value_t = Format::Text)]
        format: Format,
    },
    /// Merge a sharded sweep's shards into the same points.csv, summary.json and report as an
    /// unsharded run: give the sweep's folder, or the sweep file and --out.
    SweepMerge {
        /// DIR/<name>, or the sweep file.
        target: PathBuf,
        /// With a sweep file: the output folder it was run into.
        #[arg(long)]
        out: Option<PathBuf>,
        #[arg(long, value_enum, default_value_t = Format::Text)]
        format: Format,
    },
    /// Judge a claims file's claims (the paper's statements) in each of its worlds and write
    /// the ledger DIR/claims-<name>/: claims.json, claims.md, claims.html and a figure per
    /// trend claim. Exit 0 whatever the verdicts, unless --fail-on.
    Claims {
        /// The claims file (TOML; docs/claims.md).
        file: PathBuf,
        /// Output folder.
        #[arg(long, default_value = "reports")]
        out: PathBuf,
        /// Exit 1 when any claim fails in this world (one of the file's worlds).
        #[arg(long, value_name = "WORLD", value_parser = parse_solver)]
        fail_on: Option<SolverId>,
        /// Worker threads for the solvers; default: the machine's cores, at most 4 per core.
        #[arg(long, value_name = "N")]
        jobs: Option<usize>,
        #[arg(long, value_enum, default_value_t = Format::Text)]
        format: Format,
    },
    /// Print derived groups, mode frequencies, resonance distances and warnings, without running.
    Explain {
        /// A scenario file; with none, the embedded default.
        scenario: Option<PathBuf>,
        #[arg(long, value_enum, default_value_t = Format::Text)]
        format: Format,
    },
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum Format {
    Text,
    Json,
}

/// Why a command failed, and so its exit code.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    #[error(transparent)]
    Input(#[from] InputError),
    #[error(transparent)]
    Solve(#[from] SolveError),
    #[error(transparent)]
    Output(#[from] OutputError),
    #[error("some checks failed")]
    ChecksFailed,
    /// `diff` (or `check --baseline`) found regressed values.
    #[error("{0} value(s) regressed")]
    Regressed(usize),
    /// `diff --strict` found a change.
    #[error("something changed (--strict)")]
    Changed,
    /// The ledger was written, but claims fail in the world `--fail-on` names.
    #[error("{0} claim(s) fail in the --fail-on world; the ledger was written")]
    ClaimsFailed(usize),
    /// Every output was written, but these solvers failed (named in the reports).
    #[error("{0} solver run(s) failed; the other solvers' results and the reports were written")]
    SolversFailed(usize),
}

impl CliError {
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Input(_) => 2,
            CliError::Solve(_)
            | CliError::Output(_)
            | CliError::ChecksFailed
            | CliError::Regressed(_)
            | CliError::Changed
            | CliError::ClaimsFailed(_)
            | CliError::SolversFailed(_) => 1,
        }
    }
}

pub fn main() -> Result<(), CliError> {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // clap prints help/version itself and exits 0; usage errors exit 2.
            e.exit();
        }
    };
    match cli.command {
        Command::Run {
            scenarios,
            out,
            solvers,
            convergence,
            jobs,
            format,
        } => run::run_command(
            &scenarios,
            &out,
            solvers.as_deref(),
            convergence,
            jobs,
            format,
        ),
        Command::Check {
            scenarios,
            format,
            junit,
            jobs,
            baseline,
            tolerance,
            strict,
        } => check::check_command(
            &scenarios,
            format,
            junit.as_deref(),
            jobs,
            baseline.as_deref().map(|b| (b, tolerance, strict)),
        ),
        Command::Diff {
            old,
            new,
            tolerance,
            format,
            junit,
            out,
            strict,
        } => diff::diff_command(
            &old,
            &new,
            &diff::Options {
                tolerance,
                format,
                junit: junit.as_deref(),
                out: out.as_deref(),
                strict,
            },
        ),
        Command::Convergence {
            scenario,
            solver,
            levels,
            out,
            format,
        } => check::convergence_command(&scenario, solver, levels, &out, format),
        Command::Sweep {
            sweep,
            out,
            jobs,
            shard,
            format,
        } => sweep::sweep_command(&sweep, &out, jobs, shard.as_deref(), format),
        Command::SweepMerge {
            target,
            out,
            format,
        } => sweep::merge_command(&target, out.as_deref(), format),
        Command::Claims {
            file,
            out,
            fail_on,
            jobs,
            format,
        } => claims::claims_command(&file, &out, fail_on, jobs, format),
        Command::Explain { scenario, format } => {
            let scenario = load_all(scenario.as_slice())?.remove(0);
            print!("{}", explain::explain(&scenario, format));
            Ok(())
        }
    }
}

/// The worker pool of `--jobs N` (the rule and its messages: [`solidpend::analysis::pool`]).
pub(crate) fn pool(jobs: Option<usize>) -> Result<rayon::ThreadPool, CliError> {
    Ok(solidpend::analysis::pool(jobs, "--jobs")?)
}

/// Checks, before any work, that `dir` (an output folder given as `flag`) can be written
/// ([`solidpend::output::check_writable`]).
pub(crate) fn check_writable(dir: &std::path::Path, flag: &str) -> Result<(), InputError> {
    solidpend::output::check_writable(dir, flag)
}

/// A solver id from the command line; the message lists every id this build knows.
fn parse_solver(s: &str) -> Result<SolverId, String> {
    s.parse().map_err(|_| {
        format!(
            "unknown solver `{s}`; known solvers are {}",
            SolverId::list()
        )
    })
}

pub(crate) fn load_all(paths: &[PathBuf]) -> Result<Vec<Scenario>, InputError> {
    if paths.is_empty() {
        return Ok(vec![Scenario::embedded_default()]);
    }
    let scenarios = paths
        .iter()
        .map(|p| Scenario::load(p))
        .collect::<Result<Vec<_>, _>>()?;
    for (i, s) in scenarios.iter().enumerate() {
        if let Some(other) = scenarios[..i].iter().find(|o| o.name == s.name) {
            return Err(InputError::Argument {
                message: format!(
                    "{} and {} are both named `{}` and would write the same output folder",
                    other.source, s.source, s.name
                ),
            });
        }
    }
    Ok(scenarios)
}
