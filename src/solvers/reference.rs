//! The `reference` solver: DOP853 on the exact equations at tight tolerances, output exactly at
//! the sample times. It always runs; every other solver is measured against it.

use super::diagnostics::{Augmented, augmented};
use super::system::ExactSystem;
use super::{Cost, Problem, Samples, Solver, dop853};
use crate::error::SolveError;
use crate::spec::Tolerances;

/// A sample interval that needs more steps than this is a runaway solution (a smooth valid
/// scenario takes a few steps per sample even at rtol 1e-14).
const MAX_STEPS_PER_SAMPLE: usize = 1_000_000;

pub struct Reference {
    pub tol: Tolerances,
}

impl Solver for Reference {
    fn solve(&self, problem: &Problem, out: &mut dyn Samples) -> Result<Cost, SolveError> {
        let system = ExactSystem {
            params: problem.params,
        };
        let grid = problem.grid;
        let mut samples = Augmented::new(problem.params, out);
        let (steps, rhs_evals) = dop853::solve_each(
            &system,
            0.0,
            augmented(problem.initial),
            (0..grid.n_samples()).map(|k| grid.time(k)),
            grid.duration_s(),
            self.tol,
            MAX_STEPS_PER_SAMPLE,
            |k, y| samples.push(k, grid.time(k), y),
        )
        .map_err(|f| SolveError::Failed {
            solver: "reference".into(),
            t_s: f.t_s,
            message: f.message,
        })?;
        Ok(Cost {
            wall_s: 0.0,
            steps,
            rhs_evals: Some(rhs_evals),
        })
    }
}
