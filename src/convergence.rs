//! The `solidpend convergence` study: one fixed-step solver over N levels of dt (the same
//! study the analysis makes inside a run, `analysis::convergence`, with as many levels as
//! asked), plus the same levels of rk4 and every engine formulation the scenario configures
//! for a work-precision comparison. `render::convergence` draws it.

use std::fmt::Write as _;

use serde::Serialize;

use crate::analysis::convergence::{self, Convergence};
use crate::analysis::{Prepared, ReferenceRun};
use crate::error::{InputError, SolveError};
use crate::spec::{SolverId, SolverKind, SolverSpec};

/// The levels a study may take: at least three for a self-convergence order; each doubles the
/// cost, and a single solver may take more than a whole scenario's `[convergence]` (<= 6).
pub const STUDY_LEVELS: std::ops::RangeInclusive<u32> = 3..=12;

/// A finished study.
#[derive(Clone, Debug, Serialize)]
pub struct Study {
    pub scenario: String,
    pub solver: SolverId,
    #[serde(flatten)]
    pub convergence: Convergence,
    /// (solver id, its study) for the work-precision plot: rk4 and every engine formulation.
    #[serde(skip)]
    pub work: Vec<(SolverId, Convergence)>,
}

/// Why a study could not be made: a bad request (exit 2) or a solver that failed (exit 1).
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    #[error(transparent)]
    Input(#[from] InputError),
    #[error(transparent)]
    Solve(#[from] SolveError),
}

/// Refuses, before any work, a study that cannot be made (`solver` not among the scenario
/// `name`'s `solvers`, or without a fixed step; `levels` outside [`STUDY_LEVELS`]), and
/// otherwise returns the solvers it refines: `solver`, and rk4 and the engine formulations
/// for the work-precision plot. Their finest levels must then pass
/// `Scenario::check_study_steps`, the step limit `run --convergence` applies.
pub fn refined(
    name: &str,
    solvers: &[SolverSpec],
    solver: SolverId,
    levels: u32,
) -> Result<Vec<SolverId>, InputError> {
    let spec = solvers
        .iter()
        .find(|s| s.id() == solver)
        .ok_or_else(|| InputError::Argument {
            message: format!("--solver: scenario `{name}` does not configure `{solver}`"),
        })?;
    if spec.dt_s().is_none() {
        return Err(InputError::Argument {
            message: format!("--solver: `{solver}` has no fixed step to refine"),
        });
    }
    if !STUDY_LEVELS.contains(&levels) {
        return Err(InputError::Argument {
            message: format!(
                "--levels: {levels} must be from {} to {}",
                STUDY_LEVELS.start(),
                STUDY_LEVELS.end()
            ),
        });
    }
    Ok(std::iter::once(solver)
        .chain(
            solvers
                .iter()
                .map(SolverSpec::id)
                .filter(|&id| in_work_plot(id)),
        )
        .collect())
}

/// Whether solver `id` is refined beside the studied one, for the work-precision plot.
fn in_work_plot(id: SolverId) -> bool {
    id == SolverId::Rk4 || matches!(id.kind(), SolverKind::Engine(_))
}

/// Runs the study of `solver` over `levels` halvings of its configured dt.
pub fn study(prepared: &Prepared, solver: SolverId, levels: u32) -> Result<Study, StudyError> {
    let sc = &prepared.scenario;
    let ids = refined(&sc.name, &sc.solvers, solver, levels)?;
    sc.check_study_steps("--levels", levels, &ids)?;
    let spec = sc
        .find_solver(solver)
        .expect("refined() found the solver configured");
    let problem = prepared.problem();
    let reference = ReferenceRun::run(&sc.solvers[0], &problem, None)?;
    let yardstick = convergence::yardstick(&problem, &sc.solvers[0], &reference.states)?;
    let one = |spec: &SolverSpec| -> Result<Convergence, SolveError> {
        convergence::study_levels(
            &problem,
            &reference.states,
            &reference.amplitudes,
            yardstick,
            spec,
            levels,
        )
    };
    let main = one(spec)?;
    let work = sc
        .solvers
        .iter()
        .filter(|s| in_work_plot(s.id()))
        .map(|s| {
            let c = if s.id() == solver {
                main.clone()
            } else {
                one(s)?
            };
            Ok((s.id(), c))
        })
        .collect::<Result<_, SolveError>>()?;
    Ok(Study {
        scenario: sc.name.clone(),
        solver,
        convergence: main,
        work,
    })
}

impl Study {
    /// The table printed by `solidpend convergence`.
    pub fn table(&self) -> String {
        let mut s = format!(
            "{} / {}: max angle error against the reference\n",
            self.scenario, self.solver
        );
        let _ = writeln!(
            s,
            "{:>12} {:>12} {:>8} {:>10}",
            "dt [s]", "error [rad]", "order", "wall [s]"
        );
        for l in &self.convergence.levels {
            let order = l.order.map_or("-".to_string(), |o| format!("{o:.3}"));
            let _ = writeln!(
                s,
                "{:>12.4e} {:>12.3e} {:>8} {:>10.4}",
                l.dt_s, l.error, order, l.wall_s
            );
        }
        s
    }
}
