//! Preparing a scenario: the solver selection checked and the initial state resolved (Newton
//! shooting for the periodic orbit), so that everything that can be refused is refused before
//! any solver runs.

use crate::error::InputError;
use crate::model::State;
use crate::periodic::{self, PeriodicOrbit};
use crate::scenario::{Initial, Scenario};
use crate::solvers::Problem;
use crate::spec::{SolverId, SolverSpec};

use super::warnings::{self, Warning};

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

/// Checks the `--solvers` selection against the scenario and resolves the initial state.
/// `selection` lists solver ids; `reference` always runs whether listed or not.
pub fn prepare(scenario: Scenario, selection: Option<&[SolverId]>) -> Result<Prepared, InputError> {
    prepare_as(scenario, selection, "--solvers")
}

/// [`prepare`], a refused selection named as `flag` (the Python binding's `solvers`).
pub fn prepare_as(
    scenario: Scenario,
    selection: Option<&[SolverId]>,
    flag: &str,
) -> Result<Prepared, InputError> {
    let specs = select(&scenario, selection, flag)?;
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
        Initial::Formula { formula } => {
            let unsatisfiable = |message: String| InputError::Unsatisfiable {
                file: scenario.source.clone(),
                key: format!("initial.from = \"{formula}\""),
                message,
            };
            let Some(SolverSpec::Formula(spec)) = scenario.find_solver(formula) else {
                return Err(unsatisfiable("the scenario defines no such formula".into()));
            };
            let state = crate::solvers::formula::state_at(spec, &scenario.params, 0.0)
                .map_err(|e| unsatisfiable(e.to_string()))?;
            (state, None)
        }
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
    flag: &str,
) -> Result<Vec<SolverSpec>, InputError> {
    let Some(ids) = selection else {
        return Ok(scenario.solvers.clone());
    };
    if let Some(id) = ids.iter().find(|id| scenario.find_solver(**id).is_none()) {
        return Err(InputError::Argument {
            message: format!(
                "{flag}: scenario `{}` ({}) does not configure `{id}`: add it to its \
                 [solvers] table",
                scenario.name, scenario.source
            ),
        });
    }
    Ok(scenario
        .solvers
        .iter()
        .filter(|s| s.id() == SolverId::Reference || ids.contains(&s.id()))
        .cloned()
        .collect())
}
