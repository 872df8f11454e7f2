//! The `reference` solver: DOP853 on the exact equations at tight tolerances, output exactly at
//! the sample times. It always runs; every other solver is measured against it.

use super::diagnostics::{augmented, from_augmented};
use super::system::ExactSystem;
use super::{Cost, Problem, Solver, Trajectory, dop853};
use crate::error::SolveError;
use crate::spec::Tolerances;

/// A sample interval that needs more steps than this is a runaway solution (a smooth valid
/// scenario takes a few steps per sample even at rtol 1e-14).
const MAX_STEPS_PER_SAMPLE: usize = 1_000_000;

pub struct Reference {
    pub tol: Tolerances,
}

impl Solver for Reference {
    fn solve(&self, problem: &Problem) -> Result<Trajectory, SolveError> {
        let system = ExactSystem {
            params: problem.params,
        };
        let t = problem.grid.times();
        let dense = dop853::solve(
            &system,
            0.0,
            augmented(problem.initial),
            &t,
            self.tol,
            MAX_STEPS_PER_SAMPLE,
        )
        .map_err(|f| SolveError::Failed {
            solver: "reference".into(),
            t_s: f.t_s,
            message: f.message,
        })?;
        let cost = Cost {
            wall_s: 0.0,
            steps: dense.steps,
            rhs_evals: Some(dense.rhs_evals),
        };
        Ok(from_augmented(problem.params, t, &dense.states, cost))
    }
}
