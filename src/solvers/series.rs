//! The analytic series as solvers (`series-printed`, `series-corrected`,
//! `series-small-forcing`): each variant evaluated in closed form at every sample time, with
//! analytic derivatives, in physical angles and rad/s. A series describes the periodic
//! response only, so it is compared fairly with numerical solvers that start on the exact
//! periodic orbit or on the series' own state.

use super::{Cost, Problem, Sample, Samples, Solver};
use crate::error::SolveError;
use crate::spec::SeriesSpec;

pub struct Series {
    pub spec: SeriesSpec,
}

impl Solver for Series {
    fn solve(&self, problem: &Problem, out: &mut dyn Samples) -> Result<Cost, SolveError> {
        let p = problem.params;
        let harmonics = crate::series::harmonics(self.spec, p, problem.groups);
        let grid = problem.grid;
        for k in 0..grid.n_samples() {
            let t = grid.time(k);
            out.push(&Sample::bare(k, t, harmonics.state(p.omega, t)));
        }
        Ok(Cost {
            wall_s: 0.0,
            steps: 0,
            rhs_evals: None,
        })
    }
}
