//! Convergence studies: rerun a fixed-step solver at dt, dt/2, ... against the reference and
//! report the error and observed order per level, plus the same levels of rk4 and every
//! engine formulation the scenario configures for a work-precision comparison. A study is
//! many runs of the analysis' solvers; `render::convergence` draws it.

use std::fmt::Write as _;

use crate::analysis::{Prepared, metrics};
use crate::error::{InputError, SolveError};
use crate::solvers::{self, Trajectory};
use crate::spec::{SolverId, SolverKind, SolverSpec};

/// One refinement level.
#[derive(Clone, Debug, PartialEq)]
pub struct Level {
    pub dt_s: f64,
    /// max over theta and phi of max |solver - reference| (rad).
    pub error: f64,
    /// log2 of the error ratio to the previous level.
    pub order: Option<f64>,
    pub wall_s: f64,
}

/// A finished study.
#[derive(Clone, Debug)]
pub struct Study {
    pub scenario: String,
    pub solver: SolverId,
    pub levels: Vec<Level>,
    /// (solver id, levels) for the work-precision plot.
    pub work: Vec<(SolverId, Vec<Level>)>,
}

fn refine(
    prepared: &Prepared,
    reference: &Trajectory,
    spec: &SolverSpec,
    levels: u32,
) -> Result<Vec<Level>, SolveError> {
    let problem = prepared.problem();
    let dt0 = spec.dt_s().expect("refine takes fixed-step solvers");
    let amplitudes = metrics::amplitudes(&reference.states);
    let mut out: Vec<Level> = Vec::new();
    for k in 0..levels {
        let dt = dt0 / 2f64.powi(k as i32);
        let spec = spec.with_dt(dt).expect("fixed-step");
        let t = solvers::run(&spec, &problem)?;
        let error = metrics::against(&reference.states, &t.states, &amplitudes).angle_error();
        let order = out.last().map(|l| (l.error / error).log2());
        out.push(Level {
            dt_s: dt,
            error,
            order,
            wall_s: t.cost.wall_s,
        });
    }
    Ok(out)
}

/// Why a study could not be made: a bad request (exit 2) or a solver that failed (exit 1).
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    #[error(transparent)]
    Input(#[from] InputError),
    #[error(transparent)]
    Solve(#[from] SolveError),
}

/// Runs the study of `solver` over `levels` halvings of its configured dt.
pub fn study(prepared: &Prepared, solver: SolverId, levels: u32) -> Result<Study, StudyError> {
    let sc = &prepared.scenario;
    let spec = sc.find_solver(solver).ok_or_else(|| InputError::Argument {
        message: format!(
            "--solver: scenario `{}` does not configure `{solver}`",
            sc.name
        ),
    })?;
    if spec.dt_s().is_none() {
        return Err(InputError::Argument {
            message: format!("--solver: `{solver}` has no fixed step to refine"),
        }
        .into());
    }
    if !(2..=12).contains(&levels) {
        return Err(InputError::Argument {
            message: format!("--levels: {levels} must be from 2 to 12"),
        }
        .into());
    }
    let reference = solvers::run(&sc.solvers[0], &prepared.problem())?;
    let main = refine(prepared, &reference, spec, levels)?;
    let work = sc
        .solvers
        .iter()
        .filter(|s| s.id() == SolverId::Rk4 || matches!(s.id().kind(), SolverKind::Engine { .. }))
        .map(|s| {
            let levels = if s.id() == solver {
                main.clone()
            } else {
                refine(prepared, &reference, s, levels)?
            };
            Ok((s.id(), levels))
        })
        .collect::<Result<_, SolveError>>()?;
    Ok(Study {
        scenario: sc.name.clone(),
        solver,
        levels: main,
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
        for l in &self.levels {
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
