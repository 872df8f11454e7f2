//! An imported trajectory as a solver (`imported-<name>`): the states were read from the
//! user's CSV file and put on the sample grid when the scenario was validated (by the `import`
//! module), so running it only hands them on. It has no diagnostics: a file gives angles and
//! rates, not the string's tension.

use std::sync::Arc;

use super::{Cost, Problem, Sample, Samples, Solver};
use crate::error::SolveError;
use crate::spec::ImportSpec;

pub struct Imported {
    pub spec: Arc<ImportSpec>,
}

impl Solver for Imported {
    fn solve(&self, problem: &Problem, out: &mut dyn Samples) -> Result<Cost, SolveError> {
        let grid = problem.grid;
        if self.spec.states.len() != grid.n_samples() {
            // Validation resampled the file onto this scenario's grid; a different grid
            // means the spec was not validated with this problem.
            return Err(SolveError::Failed {
                solver: self.spec.id.to_string(),
                t_s: 0.0,
                message: format!(
                    "the file was put on a grid of {} samples, the run has {}",
                    self.spec.states.len(),
                    grid.n_samples()
                ),
            });
        }
        for (k, state) in self.spec.states.iter().enumerate() {
            out.push(&Sample::bare(k, grid.time(k), *state));
        }
        Ok(Cost {
            wall_s: 0.0,
            steps: 0,
            rhs_evals: None,
        })
    }
}
