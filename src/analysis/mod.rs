//! The analysis stage: one scenario in, one [`Analysis`] out, without I/O. [`prepare`] resolves
//! the initial state (Newton shooting for the periodic orbit) and the solver selection, so that
//! everything that can be refused is refused before any solver runs; [`execute`] runs the
//! solvers and computes everything downstream needs: every solver's error metrics against the
//! reference, the diagnostics' summaries, the warnings and the evaluated `[check]` bounds.
//! The report, summary.json, the console table, JUnit and `check` only render an `Analysis`;
//! none of them recomputes a metric.

pub mod checks;
pub mod convergence;
pub mod metrics;
pub mod warnings;

use serde::Serialize;

use crate::error::{InputError, SolveError};
use crate::model::State;
use crate::periodic::{self, PeriodicOrbit};
use crate::scenario::{Initial, Scenario};
use crate::solvers::{self, Problem, Trajectory};
use crate::spec::{SolverId, SolverSpec};

pub use checks::{CheckResult, CheckStatus};
pub use convergence::{Convergence, Finding};
pub use metrics::{ErrorMetrics, QuantityError};
pub use warnings::Warning;

/// A scenario whose initial state is known and whose solver selection is checked: everything
/// that can be refused has been refused by the time one of these exists.
#[derive(Clone, Debug)]
pub struct Prepared {
    pub scenario: Scenario,
    pub initial: State,
    pub orbit: Option<PeriodicOrbit>,
    /// The solvers to run, `reference` first.
    pub specs: Vec<SolverSpec>,
    pub warnings: Vec<Warning>,
}

impl Prepared {
    /// How many times `execute` reports a start: each solver, and each convergence study.
    pub fn tasks(&self) -> usize {
        let studies = if self.scenario.convergence_levels.is_some() {
            self.specs.iter().filter(|s| s.dt_s().is_some()).count()
        } else {
            0
        };
        self.specs.len() + studies
    }

    /// What every solver of this scenario is given.
    pub fn problem(&self) -> Problem<'_> {
        let sc = &self.scenario;
        Problem {
            params: &sc.params,
            groups: &sc.groups,
            body: &sc.body,
            initial: self.initial,
            grid: sc.time,
        }
    }
}

/// Summaries of a trajectory's diagnostics (each `None` when the solver does not provide it).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct DiagnosticSummary {
    /// The smallest string tension of the exact model along the trajectory, N.
    pub min_tension_n: Option<f64>,
    /// The first sample time with negative tension, s.
    pub first_slack_s: Option<f64>,
    /// max |E - E0 - W|, J.
    pub max_abs_energy_residual_j: Option<f64>,
    /// max ||O1 O2| - l| of the engine, m.
    pub max_abs_drift_m: Option<f64>,
    /// The fraction of samples at which the engine's rope carried no force.
    pub slack_fraction: Option<f64>,
}

impl DiagnosticSummary {
    fn of(t: &Trajectory) -> DiagnosticSummary {
        let d = &t.diagnostics;
        let max_abs = |v: &Option<Vec<f64>>| {
            v.as_ref()
                .map(|v| v.iter().fold(0.0_f64, |m, x| m.max(x.abs())))
        };
        DiagnosticSummary {
            min_tension_n: d
                .tension
                .as_ref()
                .map(|v| v.iter().copied().fold(f64::INFINITY, f64::min)),
            first_slack_s: d
                .tension
                .as_ref()
                .and_then(|v| v.iter().position(|&x| x < 0.0).map(|k| t.t[k])),
            max_abs_energy_residual_j: max_abs(&d.energy_residual),
            max_abs_drift_m: max_abs(&d.drift),
            slack_fraction: d
                .slack
                .as_ref()
                .map(|s| s.iter().filter(|&&b| b).count() as f64 / s.len() as f64),
        }
    }
}

/// One solver's trajectory and what was computed from it.
#[derive(Clone, Debug)]
pub struct SolverRun {
    pub spec: SolverSpec,
    pub trajectory: Trajectory,
    pub diagnostics: DiagnosticSummary,
}

impl SolverRun {
    pub fn id(&self) -> SolverId {
        self.spec.id()
    }

    /// Runs `spec` on `problem` and summarises its diagnostics.
    pub fn run(spec: &SolverSpec, problem: &Problem) -> Result<SolverRun, SolveError> {
        let trajectory = solvers::run(spec, problem)?;
        Ok(SolverRun {
            spec: *spec,
            diagnostics: DiagnosticSummary::of(&trajectory),
            trajectory,
        })
    }
}

/// A solver other than the reference, with its errors against the reference.
#[derive(Clone, Debug)]
pub struct Compared {
    pub run: SolverRun,
    pub error: ErrorMetrics,
    /// The convergence study of a fixed-step solver, when the scenario asks for one.
    pub convergence: Option<Convergence>,
}

/// A solver that failed while the others ran on: which, when, and why (the message names the
/// quantity that stopped being finite, or the integrator's reason).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SolverFailure {
    pub solver: SolverId,
    /// The sample time at which it failed, s.
    pub t_s: f64,
    pub message: String,
}

impl SolverFailure {
    fn of(e: SolveError, solver: SolverId) -> SolverFailure {
        match e {
            SolveError::Failed { t_s, message, .. } => SolverFailure {
                solver,
                t_s,
                message,
            },
        }
    }

    /// One sentence for the report, the console and a failed check.
    pub fn sentence(&self) -> String {
        format!(
            "{} failed at t = {} s: {}",
            self.solver, self.t_s, self.message
        )
    }
}

/// Everything known about one finished scenario.
#[derive(Clone, Debug)]
pub struct Analysis {
    pub scenario: Scenario,
    /// The state every numerical solver started from.
    pub initial: State,
    pub orbit: Option<PeriodicOrbit>,
    /// The yardstick.
    pub reference: SolverRun,
    /// The reference's max |quantity|, per quantity: the response amplitudes.
    pub amplitudes: [f64; 4],
    /// Every other solver that ran, in registry order.
    pub compared: Vec<Compared>,
    /// The solvers that failed; the others' results are complete without them.
    pub failed: Vec<SolverFailure>,
    /// The paper's own ODE against its printed series, when both ran: how closely the paper's
    /// two solutions agree with each other (their own "full agreement").
    pub paper_ode_vs_printed: Option<ErrorMetrics>,
    /// Model warnings plus the trajectory warnings (slack string).
    pub warnings: Vec<Warning>,
    pub checks: Vec<CheckResult>,
    /// With a convergence study: the reference against itself at 100x tighter tolerances
    /// (max angle difference, rad), the yardstick's own accuracy.
    pub yardstick: Option<f64>,
}

impl Analysis {
    /// The reference, then every compared solver.
    pub fn runs(&self) -> impl Iterator<Item = &SolverRun> {
        std::iter::once(&self.reference).chain(self.compared.iter().map(|c| &c.run))
    }

    /// The compared solver `id`, if it ran.
    pub fn find(&self, id: SolverId) -> Option<&Compared> {
        self.compared.iter().find(|c| c.run.id() == id)
    }
}

/// Checks the `--solvers` selection against the scenario and resolves the initial state.
/// `selection` lists solver ids; `reference` always runs whether listed or not.
pub fn prepare(scenario: Scenario, selection: Option<&[SolverId]>) -> Result<Prepared, InputError> {
    let specs = select(&scenario, selection)?;
    let (initial, orbit) = match scenario.initial {
        Initial::State { state } => (state, None),
        Initial::Periodic => {
            let orbit = periodic::find(&scenario.params, &scenario.groups).map_err(|e| {
                InputError::Unsatisfiable {
                    file: scenario.source.clone(),
                    key: "initial.from = \"periodic\"".into(),
                    message: e.message,
                }
            })?;
            (orbit.initial, Some(orbit))
        }
        Initial::Series { series } => (
            crate::series::harmonics(series, &scenario.params, &scenario.groups)
                .state(scenario.params.omega, 0.0),
            None,
        ),
    };
    let warnings = warnings::scenario_warnings(&scenario);
    Ok(Prepared {
        scenario,
        initial,
        orbit,
        specs,
        warnings,
    })
}

fn select(
    scenario: &Scenario,
    selection: Option<&[SolverId]>,
) -> Result<Vec<SolverSpec>, InputError> {
    let Some(ids) = selection else {
        return Ok(scenario.solvers.clone());
    };
    if let Some(id) = ids.iter().find(|id| scenario.find_solver(**id).is_none()) {
        return Err(InputError::Argument {
            message: format!(
                "--solvers: scenario `{}` ({}) does not configure `{id}`: add it to its \
                 [solvers] table",
                scenario.name, scenario.source
            ),
        });
    }
    Ok(scenario
        .solvers
        .iter()
        .filter(|s| s.id() == SolverId::Reference || ids.contains(&s.id()))
        .copied()
        .collect())
}

/// Runs every selected solver and analyses the results; `on_solver` is called with each id
/// before it starts. After the reference, the solvers and then their convergence studies run
/// in parallel on the current rayon pool (the caller sets its size; `--jobs`): each is a
/// pure function of the scenario, so the results are the same bytes as a sequential run.
pub fn execute(
    prepared: Prepared,
    on_solver: &(dyn Fn(SolverId) + Sync),
) -> Result<Analysis, SolveError> {
    use rayon::prelude::*;
    let problem = prepared.problem();
    let (reference_spec, others) = prepared
        .specs
        .split_first()
        .expect("the reference always runs (prepare puts it first)");
    // Without the reference nothing can be compared: its failure is the scenario's.
    on_solver(reference_spec.id());
    let reference = SolverRun::run(reference_spec, &problem)?;
    let mut failed = Vec::new();
    let mut runs = Vec::with_capacity(others.len());
    let amplitudes = metrics::amplitudes(&reference.trajectory.states);
    let levels = prepared.scenario.convergence_levels;
    // The yardstick (the reference against itself at tighter tolerances) needs only the
    // reference: it runs beside the other solvers.
    let (yardstick, results) = rayon::join(
        || match levels {
            Some(_) => {
                convergence::yardstick(&problem, &reference.spec, &reference.trajectory.states)
                    .map(Some)
            }
            None => Ok(None),
        },
        || {
            // In registry order, whatever order they finish in.
            others
                .par_iter()
                .with_max_len(1)
                .map(|spec| {
                    on_solver(spec.id());
                    (spec.id(), SolverRun::run(spec, &problem))
                })
                .collect::<Vec<(SolverId, Result<SolverRun, SolveError>)>>()
        },
    );
    let yardstick = yardstick?;
    for (id, result) in results {
        match result {
            Ok(run) => runs.push(run),
            Err(e) => failed.push(SolverFailure::of(e, id)),
        }
    }
    // The studies, dearest first (a study costs about 6x its base run at 3 levels), so that
    // the longest does not start last; each result goes back to its solver. Scheduling
    // order does not change any result.
    let mut order: Vec<usize> = (0..runs.len()).collect();
    order.sort_by(|&a, &b| {
        runs[b]
            .trajectory
            .cost
            .wall_s
            .total_cmp(&runs[a].trajectory.cost.wall_s)
    });
    let mut studied: Vec<(usize, Option<Result<Convergence, SolveError>>)> = order
        .par_iter()
        .with_max_len(1)
        .map(|&i| {
            let run = &runs[i];
            let study = match (levels, run.spec.dt_s()) {
                (Some(levels), Some(_)) => {
                    on_solver(run.id());
                    Some(convergence::study(
                        &problem,
                        &reference.trajectory.states,
                        &amplitudes,
                        yardstick.unwrap_or(0.0),
                        &run.spec,
                        &run.trajectory,
                        levels,
                    ))
                }
                _ => None,
            };
            (i, study)
        })
        .collect();
    studied.sort_by_key(|(i, _)| *i);
    let studies: Vec<Option<Result<Convergence, SolveError>>> =
        studied.into_iter().map(|(_, s)| s).collect();
    let mut compared: Vec<Compared> = Vec::with_capacity(runs.len());
    for (run, study) in runs.into_iter().zip(studies) {
        let convergence = match study {
            Some(Ok(study)) => Some(study),
            // The run itself holds; only its refinement failed: keep the run.
            Some(Err(e)) => {
                let mut f = SolverFailure::of(e, run.id());
                f.message = format!("its convergence study failed: {}", f.message);
                failed.push(f);
                None
            }
            None => None,
        };
        compared.push(Compared {
            error: metrics::against(
                &reference.trajectory.states,
                &run.trajectory.states,
                &amplitudes,
            ),
            convergence,
            run,
        });
    }
    let errors: Vec<(SolverId, ErrorMetrics)> =
        compared.iter().map(|c| (c.run.id(), c.error)).collect();
    let states = |id| {
        compared
            .iter()
            .find(|c| c.run.id() == id)
            .map(|c| &c.run.trajectory.states)
    };
    let paper_ode_vs_printed = match (states(SolverId::PaperOde), states(SolverId::SeriesPrinted)) {
        (Some(ode), Some(series)) => {
            Some(metrics::against(series, ode, &metrics::amplitudes(series)))
        }
        _ => None,
    };
    let mut all_warnings = prepared.warnings.clone();
    all_warnings.extend(
        std::iter::once(&reference)
            .chain(compared.iter().map(|c| &c.run))
            // The taut-string model's tension: the engine's own is its joint's, shown in its
            // columns (a rope's slack flag), not a statement about the model.
            .filter(|r| !matches!(r.spec, SolverSpec::Engine(_)))
            .filter_map(|r| warnings::slack_warning(r.id(), &r.diagnostics)),
    );
    all_warnings.extend(compared.iter().filter_map(|c| {
        warnings::rope_substeps_warning(
            &c.run.spec,
            reference.diagnostics.min_tension_n,
            &prepared.scenario.params,
        )
    }));
    let checks = checks::evaluate(&prepared.scenario.checks, &errors, &failed);
    Ok(Analysis {
        scenario: prepared.scenario,
        initial: prepared.initial,
        orbit: prepared.orbit,
        reference,
        amplitudes,
        compared,
        failed,
        paper_ode_vs_printed,
        warnings: all_warnings,
        checks,
        yardstick,
    })
}
