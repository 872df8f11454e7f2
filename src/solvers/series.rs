//! The analytic series as solvers (`series-printed`, `series-corrected`,
//! `series-small-forcing`): each variant evaluated in closed form at every sample time, with
//! analytic derivatives, in physical angles and rad/s. A series describes the periodic
//! response only, so it is compared fairly with numerical solvers that start on the exact
//! periodic orbit or on the series' own state.

use super::{Cost, Diagnostics, Problem, Solver, Trajectory};
use crate::error::SolveError;
use crate::spec::SeriesSpec;

pub struct Series {
    pub spec: SeriesSpec,
}

impl Solver for Series {
    fn solve(&self, problem: &Problem) -> Result<Trajectory, SolveError> {
        let p = problem.params;
        let harmonics = crate::series::harmonics(self.spec, p, problem.groups);
        let t = problem.grid.times();
        let states = t.iter().map(|&t| harmonics.state(p.omega, t)).collect();
        Ok(Trajectory {
            t,
            states,
            diagnostics: Diagnostics::default(),
            cost: Cost {
                wall_s: 0.0,
                steps: 0,
                rhs_evals: None,
            },
        })
    }
}
