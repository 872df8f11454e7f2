//! One scenario end to end, without I/O: resolve the initial state (solving for the periodic
//! orbit when asked), run the selected solvers, and compare each with the reference. The
//! binary prints and writes what this returns.

use serde::Serialize;

use crate::compare::{self, ErrorMetrics};
use crate::error::{InputError, SolveError};
use crate::model::State;
use crate::periodic::{self, PeriodicOrbit};
use crate::scenario::{Initial, Scenario};
use crate::solvers::{self, Cost, KNOWN_IDS, Problem, SolverSpec, Trajectory};
use crate::warnings::{self, Warning};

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

/// One solver's result and its comparison with the reference (`None` for the reference).
#[derive(Clone, Debug)]
pub struct SolverRun {
    pub spec: SolverSpec,
    pub trajectory: Trajectory,
    pub error: Option<ErrorMetrics>,
    pub first_slack_s: Option<f64>,
}

/// A finished scenario.
#[derive(Clone, Debug)]
pub struct Outcome {
    pub prepared: Prepared,
    pub runs: Vec<SolverRun>,
    /// Model warnings plus the trajectory warnings (slack string).
    pub warnings: Vec<Warning>,
}

/// A summary row of one solver, as written to summary.json.
#[derive(Clone, Debug, Serialize)]
pub struct SolverSummary<'a> {
    pub id: &'static str,
    pub config: &'a SolverSpec,
    pub cost: Cost,
    pub error_vs_reference: Option<ErrorMetrics>,
    pub first_slack_s: Option<f64>,
}

/// Checks the `--solvers` selection against the scenario and resolves the initial state.
/// `selection` lists solver ids; `reference` always runs whether listed or not.
pub fn prepare(scenario: Scenario, selection: Option<&[String]>) -> Result<Prepared, InputError> {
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
            series
                .harmonics(&scenario.params, &scenario.groups)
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
    selection: Option<&[String]>,
) -> Result<Vec<SolverSpec>, InputError> {
    let Some(ids) = selection else {
        return Ok(scenario.solvers.clone());
    };
    for id in ids {
        if !KNOWN_IDS.contains(&id.as_str()) {
            return Err(InputError::Argument {
                message: format!(
                    "--solvers: unknown solver `{id}`; known solvers are {}",
                    KNOWN_IDS.join(", ")
                ),
            });
        }
        if scenario.find_solver(id).is_none() {
            return Err(InputError::Argument {
                message: format!(
                    "--solvers: scenario `{}` ({}) does not configure `{id}`: add it to its \
                     [solvers] table",
                    scenario.name, scenario.source
                ),
            });
        }
    }
    Ok(scenario
        .solvers
        .iter()
        .filter(|s| matches!(s, SolverSpec::Reference(_)) || ids.iter().any(|id| id == s.id()))
        .copied()
        .collect())
}

/// Runs every selected solver; `on_solver` is called with each id before it starts.
pub fn execute(prepared: Prepared, on_solver: &mut dyn FnMut(&str)) -> Result<Outcome, SolveError> {
    let problem = prepared.problem();
    let mut runs: Vec<SolverRun> = Vec::with_capacity(prepared.specs.len());
    for spec in &prepared.specs {
        on_solver(spec.id());
        let trajectory = solvers::run(spec, &problem)?;
        let error = runs
            .first()
            .map(|r| compare::against(&r.trajectory, &trajectory));
        runs.push(SolverRun {
            spec: *spec,
            first_slack_s: warnings::first_slack_time(&trajectory),
            trajectory,
            error,
        });
    }
    let mut all_warnings = prepared.warnings.clone();
    all_warnings.extend(
        runs.iter()
            .filter_map(|r| warnings::slack_warning(r.spec.id(), &r.trajectory)),
    );
    Ok(Outcome {
        prepared,
        runs,
        warnings: all_warnings,
    })
}

impl Outcome {
    /// The per-solver rows of the summary.
    pub fn solver_summaries(&self) -> Vec<SolverSummary<'_>> {
        self.runs
            .iter()
            .map(|r| SolverSummary {
                id: r.spec.id(),
                config: &r.spec,
                cost: r.trajectory.cost,
                error_vs_reference: r.error,
                first_slack_s: r.first_slack_s,
            })
            .collect()
    }
}
