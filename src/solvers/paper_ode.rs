//! The `paper-ode` solver: classical RK4, as the paper used, on the paper's eqs. (13)-(14) as
//! printed, mapped to physical angles. It starts from the same physical state as every other
//! solver, so its difference from `reference` is the paper's modelling error.

use super::rk4::fixed_step_trajectory;
use super::system::PaperSystem;
use super::{Cost, Problem, Samples, Solver};
use crate::error::SolveError;

/// RK4 with fixed step `dt_s` (s) on the paper's ODE.
pub struct PaperOde {
    pub dt_s: f64,
}

impl Solver for PaperOde {
    fn solve(&self, problem: &Problem, out: &mut dyn Samples) -> Result<Cost, SolveError> {
        let system = PaperSystem {
            params: problem.params,
            groups: problem.groups,
        };
        fixed_step_trajectory("paper-ode", &system, problem, self.dt_s, out)
    }
}
