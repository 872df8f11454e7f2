//! The `paper-ode-consistent` solver: classical RK4 on the paper's eqs. (13)-(14) with the
//! errata of `docs/series.md` fixed and the gravity cubics restored, read with e = h/l. That
//! pair is the exact equations truncated at e^3 in the paper's bookkeeping (third order in the
//! angles but for one O(sigma x^3) term; see `model::paper_ode::consistent_accelerations`), so
//! its difference from `reference` is the truncation alone, while `paper-ode`'s is the
//! truncation plus the errata: running both says how much of the paper's disagreement its
//! typos cause.

use super::rk4::fixed_step_trajectory;
use super::system::OdeSystem;
use super::{Cost, Problem, Samples, Solver};
use crate::error::SolveError;
use crate::model::{Groups, Params, diagnostics, paper_ode};

/// RK4 with fixed step `dt_s` (s) on the consistent pair.
pub struct PaperOdeConsistent {
    pub dt_s: f64,
}

/// The consistent pair with e = h/l in physical variables, plus W' = P with the exact
/// model's tension at the trajectory's state (as for `paper-ode`).
pub struct ConsistentSystem<'a> {
    pub params: &'a Params,
    pub groups: &'a Groups,
}

impl OdeSystem<5> for ConsistentSystem<'_> {
    #[inline]
    fn rhs(&self, t: f64, y: &[f64; 5]) -> [f64; 5] {
        let p = self.params;
        let x = [y[0], y[1], y[2], y[3]];
        let [theta_dd, phi_dd] =
            paper_ode::consistent_accelerations(p, self.groups, p.h / p.l, t, &x);
        let power = diagnostics::anchor_power(p, t, &x);
        [y[2], y[3], theta_dd, phi_dd, power]
    }
}

impl Solver for PaperOdeConsistent {
    fn solve(&self, problem: &Problem, out: &mut dyn Samples) -> Result<Cost, SolveError> {
        let system = ConsistentSystem {
            params: problem.params,
            groups: problem.groups,
        };
        fixed_step_trajectory("paper-ode-consistent", &system, problem, self.dt_s, out)
    }
}
