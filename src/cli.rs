//! Command-line interface: flag parsing (clap), the `run`, `check`, `convergence` and `explain`
//! commands, their text
//! and JSON printing, and the progress bar. Inputs are all validated before any solver runs,
//! and outputs are written only once everything they depend on is known good.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Duration;

use clap::{Parser, Subcommand, ValueEnum};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use serde_json::json;

use solidpend::error::{InputError, OutputError, SolveError};
use solidpend::periodic::Stability;
use solidpend::run::{self, Outcome, Prepared};
use solidpend::scenario::{Initial, Scenario};
use solidpend::warnings;
use solidpend::{check, output};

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
        #[arg(long, value_delimiter = ',')]
        solvers: Option<Vec<String>>,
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
    },
    /// Rerun a fixed-step solver at dt, dt/2, ... and report the error and observed order per
    /// level, with convergence and work-precision plots written to DIR/<name>/.
    Convergence {
        scenario: PathBuf,
        /// The solver to refine (rk4, paper-ode or a rapier formulation); default rk4.
        #[arg(long, default_value = "rk4")]
        solver: String,
        /// How many levels (dt, dt/2, ..., dt/2^(N-1)).
        #[arg(long, default_value_t = 4)]
        levels: u32,
        /// Output folder for the plots.
        #[arg(long, default_value = "reports")]
        out: PathBuf,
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
enum Format {
    Text,
    Json,
}

fn check_command(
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

fn convergence_command(
    path: &std::path::Path,
    solver: &str,
    levels: u32,
    out: &std::path::Path,
) -> Result<(), CliError> {
    let scenario = Scenario::load(path)?;
    let prepared = run::prepare(scenario, Some(&[]))?;
    let study = solidpend::convergence::study(&prepared, solver, levels)?;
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
}

impl CliError {
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Input(_) => 2,
            CliError::Solve(_) | CliError::Output(_) | CliError::ChecksFailed => 1,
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
            format,
        } => run_command(&scenarios, &out, solvers.as_deref(), format),
        Command::Check {
            scenarios,
            format,
            junit,
        } => check_command(&scenarios, format, junit.as_deref()),
        Command::Convergence {
            scenario,
            solver,
            levels,
            out,
        } => convergence_command(&scenario, &solver, levels, &out),
        Command::Explain { scenario, format } => {
            let scenario = load_all(scenario.as_slice())?.remove(0);
            print!("{}", explain(&scenario, format));
            Ok(())
        }
    }
}

fn load_all(paths: &[PathBuf]) -> Result<Vec<Scenario>, InputError> {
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

fn run_command(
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

fn explain(sc: &Scenario, format: Format) -> String {
    let gr = &sc.groups;
    let p = &sc.params;
    let warnings = warnings::scenario_warnings(sc);
    if format == Format::Json {
        let v = json!({
            "scenario": sc,
            "groups": gr,
            "omega_n": gr.omega_n(),
            "big_omega": gr.big_omega(),
            "warnings": warnings,
        });
        return serde_json::to_string_pretty(&v).expect("serializable") + "\n";
    }
    let mut s = String::new();
    let _ = writeln!(s, "{} ({})", sc.name, sc.source);
    if let Some(d) = &sc.description {
        let _ = writeln!(s, "  {d}");
    }
    let _ = writeln!(
        s,
        "inputs: g = {} m/s^2, l = {} m, h = {} m, m = {} kg, J = {} kg m^2, a = {} m, b = {} m, w = {} rad/s",
        p.g, p.l, p.h, p.m, p.j, p.a, p.b, p.omega
    );
    let _ = writeln!(
        s,
        "forcing period 2 pi/w = {:.6} s; {} samples every {} s",
        p.period(),
        sc.time.n_intervals + 1,
        sc.time.sample_s
    );
    let _ = writeln!(s, "groups:");
    let rows = [
        ("eps = h/l", gr.eps),
        ("delta = a/h", gr.delta),
        ("sigma = b/h", gr.sigma),
        ("mu = h^2/(h^2 + J/m)", gr.mu),
        ("gamma = l^2/(h^2 + J/m)", gr.gamma),
        ("omega_n^2 = g/(l w^2)", gr.omega_n2),
        ("Omega^2 = g h/((h^2 + J/m) w^2)", gr.big_omega2),
    ];
    for (k, v) in rows {
        let _ = writeln!(s, "  {k:<34} {v:.6e}");
    }
    let _ = writeln!(
        s,
        "modes (units of w): nu_slow = {:.6}, nu_fast = {:.6}",
        gr.nu_slow, gr.nu_fast
    );
    let _ = writeln!(
        s,
        "resonance distances: D1 = {:.6e}, D2 = {:.6e}, D3 = {:.6e}",
        gr.resonance[0], gr.resonance[1], gr.resonance[2]
    );
    let initial = match sc.initial {
        Initial::Periodic => "the exact periodic orbit (Newton shooting)".to_string(),
        Initial::Series { series } => format!("the {} series at t = 0", series.name()),
        Initial::State { state } => format!("{state:?}"),
    };
    let _ = writeln!(s, "initial state: {initial}");
    let ids: Vec<_> = sc.solvers.iter().map(|s| s.id()).collect();
    let _ = writeln!(s, "solvers: {}", ids.join(", "));
    if warnings.is_empty() {
        let _ = writeln!(s, "warnings: none");
    } else {
        for w in &warnings {
            let _ = writeln!(s, "warning: {}", w.message);
        }
    }
    s
}

/// A progress bar on stderr that appears only once the work has lasted about a second, and
/// never when stderr is not a terminal (indicatif hides it then).
struct Progress {
    bar: ProgressBar,
}

impl Progress {
    fn new(total: u64) -> Progress {
        let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::hidden());
        bar.set_style(
            ProgressStyle::with_template("{elapsed_precise} [{bar:30}] {pos}/{len} {msg}")
                .expect("valid template")
                .progress_chars("=> "),
        );
        let delayed = bar.clone();
        std::thread::spawn(move || {
            std::thread::sleep(Duration::from_secs(1));
            if !delayed.is_finished() {
                delayed.set_draw_target(ProgressDrawTarget::stderr());
                delayed.enable_steady_tick(Duration::from_millis(200));
            }
        });
        Progress { bar }
    }

    fn start(&self, scenario: &str, solver: &str) {
        if self.bar.message().is_empty() {
            self.bar.set_message(format!("{scenario}: {solver}"));
        } else {
            self.bar.inc(1);
            self.bar.set_message(format!("{scenario}: {solver}"));
        }
    }

    /// Runs `f` (which prints) with the bar cleared, so lines and bar do not interleave.
    fn suspend(&self, f: impl FnOnce()) {
        self.bar.suspend(f);
    }

    fn finish(&self) {
        self.bar.finish_and_clear();
    }
}
