//! summary.json: the scenario's inputs, derived groups, initial state (with the periodic
//! orbit's Floquet multipliers), warnings, the evaluated checks, and per solver its settings,
//! cost (steps, right-hand-side evaluations), diagnostics' summaries and its max-abs, RMS and
//! relative difference against the reference, and the engines against each other. It depends
//! on the scenario's content alone: wall times, the scenario's path and the command line go to
//! `run.json` ([`run`]).

use serde::Serialize;

use super::Invocation;
use super::report::verdict::worst_relative;
use crate::analysis::{
    Analysis, CheckResult, Class, Convergence, DiagnosticSummary, Engines, ErrorMetrics,
    SolverFailure, Warning,
};
use crate::model::{Groups, State};
use crate::periodic::PeriodicOrbit;
use crate::scenario::Scenario;
use crate::spec::{Quantity, SolverId, SolverSpec};

#[derive(Serialize)]
struct Summary<'a> {
    solidpend_version: &'static str,
    scenario: &'a Scenario,
    groups: GroupsOut,
    initial: InitialOut<'a>,
    /// The reference's max |quantity|, rad and rad/s.
    amplitudes: Amplitudes,
    warnings: &'a [Warning],
    checks: &'a [CheckResult],
    solvers: Vec<SolverOut<'a>>,
    /// The solvers that failed (solver, t_s, message); empty when every one ran.
    failed: &'a [SolverFailure],
    /// The engines against each other (pairs of different engines with one string model) and
    /// each engine's energy budget over the oscillation energy E(0) - E_rest.
    engines: &'a Engines,
}

#[derive(Serialize)]
struct GroupsOut {
    #[serde(flatten)]
    groups: Groups,
    omega_n: f64,
    big_omega: f64,
}

#[derive(Serialize)]
struct InitialOut<'a> {
    /// [theta, phi, theta_dot, phi_dot] at t = 0, rad and rad/s.
    state: State,
    periodic_orbit: Option<&'a PeriodicOrbit>,
}

#[derive(Serialize)]
struct Amplitudes {
    theta: f64,
    phi: f64,
    theta_dot: f64,
    phi_dot: f64,
}

#[derive(Serialize)]
struct VerdictOut {
    /// `agrees`, `approximates` or `disagrees`.
    class: Class,
    /// The quantity whose error relative to its amplitude is the largest.
    worst: Quantity,
    /// That relative error.
    relative: f64,
}

#[derive(Serialize)]
struct SolverOut<'a> {
    id: SolverId,
    config: &'a SolverSpec,
    steps: u64,
    /// Right-hand-side evaluations; null for the engine and the series, which evaluate none.
    rhs_evals: Option<u64>,
    diagnostics: &'a DiagnosticSummary,
    /// Null for the reference itself.
    error_vs_reference: Option<&'a ErrorMetrics>,
    /// The report's verdict on it: its class by the quantity that decided; null for the
    /// reference.
    verdict: Option<VerdictOut>,
    /// The convergence study, when the scenario asks for one and the solver has a fixed step.
    convergence: Option<&'a Convergence>,
}

/// The JSON bytes of `analysis`'s summary (fields in the order above: a golden).
pub fn render(a: &Analysis) -> Vec<u8> {
    json(&summary(a))
}

/// The summary as a JSON value, for `run --format json` to extend.
pub fn value(a: &Analysis) -> serde_json::Value {
    serde_json::to_value(summary(a)).expect("the summary serializes")
}

fn summary(a: &Analysis) -> Summary<'_> {
    let groups = a.scenario.groups;
    let [theta, phi, theta_dot, phi_dot] = a.amplitudes;
    let solvers = a
        .runs()
        .map(|r| SolverOut {
            id: r.id(),
            config: &r.spec,
            steps: r.cost.steps,
            rhs_evals: r.cost.rhs_evals,
            diagnostics: &r.diagnostics,
            error_vs_reference: a.find(r.id()).map(|c| &c.error),
            verdict: a.find(r.id()).map(|c| {
                let (relative, worst) = worst_relative(c);
                VerdictOut {
                    class: Class::of(relative),
                    worst,
                    relative,
                }
            }),
            convergence: a.find(r.id()).and_then(|c| c.convergence.as_ref()),
        })
        .collect();
    Summary {
        solidpend_version: env!("CARGO_PKG_VERSION"),
        failed: &a.failed,
        scenario: &a.scenario,
        groups: GroupsOut {
            omega_n: groups.omega_n(),
            big_omega: groups.big_omega(),
            groups,
        },
        initial: InitialOut {
            state: a.initial,
            periodic_orbit: a.orbit.as_ref(),
        },
        amplitudes: Amplitudes {
            theta,
            phi,
            theta_dot,
            phi_dot,
        },
        warnings: &a.warnings,
        checks: &a.checks,
        solvers,
        engines: &a.engines,
    }
}

/// run.json: what belongs to this invocation: the scenario's source, the command line, the
/// version, and each solver's wall-clock time (s). Kept apart from summary.json because it
/// changes from run to run while nothing of the physics does.
pub fn run(a: &Analysis, invocation: &Invocation) -> Vec<u8> {
    json(&run_value(a, invocation))
}

/// run.json as a JSON value.
pub fn run_value(a: &Analysis, invocation: &Invocation) -> serde_json::Value {
    #[derive(Serialize)]
    struct Row {
        id: SolverId,
        wall_s: f64,
        /// The convergence levels' wall times, s (the first is `wall_s`).
        #[serde(skip_serializing_if = "Vec::is_empty")]
        levels_wall_s: Vec<f64>,
    }
    let rows: Vec<Row> = a
        .runs()
        .map(|r| Row {
            id: r.id(),
            wall_s: r.cost.wall_s,
            levels_wall_s: a
                .find(r.id())
                .and_then(|c| c.convergence.as_ref())
                .map(|s| s.levels.iter().map(|l| l.wall_s).collect())
                .unwrap_or_default(),
        })
        .collect();
    serde_json::json!({
        "scenario": a.scenario.name,
        "source": a.scenario.source,
        "command": invocation.command,
        "started_utc": invocation.started_utc,
        "solidpend_version": env!("CARGO_PKG_VERSION"),
        // The commit the binary was built from, when built from a checkout (build.rs).
        "git_commit": option_env!("SOLIDPEND_GIT_COMMIT"),
        "solvers": rows,
    })
}

fn json(v: &impl Serialize) -> Vec<u8> {
    let mut bytes = serde_json::to_vec_pretty(v).expect("the summary serializes");
    bytes.push(b'\n');
    bytes
}
