//! Convergence studies: rerun a fixed-step solver at dt, dt/2, ... against the reference and
//! report the error and observed order per level, with a convergence plot and a
//! work-precision plot (error against wall time) of rk4 and every engine formulation the
//! scenario configures.

use std::fmt::Write as _;

use crate::compare;
use crate::error::{InputError, SolveError};
use crate::report::plot::{Curve, Panel, svg};
use crate::run::Prepared;
use crate::solvers::{self, SolverSpec, Trajectory};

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
    pub solver: String,
    pub levels: Vec<Level>,
    /// (solver id, levels) for the work-precision plot.
    pub work: Vec<(String, Vec<Level>)>,
}

fn with_dt(spec: &SolverSpec, dt_s: f64) -> Option<SolverSpec> {
    match *spec {
        SolverSpec::Rk4 { .. } => Some(SolverSpec::Rk4 { dt_s }),
        SolverSpec::PaperOde { .. } => Some(SolverSpec::PaperOde { dt_s }),
        SolverSpec::Engine(mut c) => {
            c.dt_s = dt_s;
            Some(SolverSpec::Engine(c))
        }
        _ => None,
    }
}

fn refine(
    prepared: &Prepared,
    reference: &Trajectory,
    spec: &SolverSpec,
    levels: u32,
) -> Result<Vec<Level>, SolveError> {
    let problem = prepared.problem();
    let dt0 = match spec {
        SolverSpec::Rk4 { dt_s } | SolverSpec::PaperOde { dt_s } => *dt_s,
        SolverSpec::Engine(c) => c.dt_s,
        _ => unreachable!("refine takes fixed-step solvers"),
    };
    let mut out: Vec<Level> = Vec::new();
    for k in 0..levels {
        let dt = dt0 / 2f64.powi(k as i32);
        let spec = with_dt(spec, dt).expect("fixed-step");
        let t = solvers::run(&spec, &problem)?;
        let error = compare::angle_error(&compare::against(reference, &t));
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
pub fn study(prepared: &Prepared, solver: &str, levels: u32) -> Result<Study, StudyError> {
    let sc = &prepared.scenario;
    let spec = sc.find_solver(solver).ok_or_else(|| InputError::Argument {
        message: format!(
            "--solver: scenario `{}` does not configure `{solver}`",
            sc.name
        ),
    })?;
    if with_dt(spec, 1.0).is_none() {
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
        .filter(|s| matches!(s, SolverSpec::Rk4 { .. } | SolverSpec::Engine(_)))
        .map(|s| {
            let levels = if s.id() == solver {
                main.clone()
            } else {
                refine(prepared, &reference, s, levels)?
            };
            Ok((s.id().to_string(), levels))
        })
        .collect::<Result<_, SolveError>>()?;
    Ok(Study {
        scenario: sc.name.clone(),
        solver: solver.to_string(),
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

    /// convergence.svg (error against dt) and work-precision.svg (error against wall time).
    pub fn figures(&self) -> Vec<(String, Vec<u8>)> {
        let curve = |name: &str, levels: &[Level], x: fn(&Level) -> f64| Curve {
            name: name.to_string(),
            points: levels.iter().map(|l| (x(l), l.error)).collect(),
        };
        let mut conv = Panel::new(
            &format!("{}: error against dt", self.solver),
            "dt [s]",
            "max angle error [rad]",
            vec![curve(&self.solver, &self.levels, |l| l.dt_s)],
        );
        conv.log_x = true;
        conv.log_y = true;
        let mut work = Panel::new(
            "work-precision",
            "wall time [s]",
            "max angle error [rad]",
            self.work
                .iter()
                .map(|(id, l)| curve(id, l, |l| l.wall_s.max(1e-7)))
                .collect(),
        );
        work.log_x = true;
        work.log_y = true;
        vec![
            (
                "convergence.svg".into(),
                svg(&[conv], 1, (700, 500)).into_bytes(),
            ),
            (
                "work-precision.svg".into(),
                svg(&[work], 1, (700, 500)).into_bytes(),
            ),
        ]
    }
}
