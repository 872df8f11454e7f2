//! First-order systems the numerical integrators run: the exact equations and the paper's
//! (13)-(14), each augmented with the work the anchor has done, so that the energy-work
//! residual E(t) - E(0) - W(t) of a trajectory is available at every sample.

use crate::model::{Groups, Params, Terms, diagnostics, paper_ode};

/// dy/dt = f(t, y) on a fixed-size state; implementations allocate nothing.
pub trait OdeSystem<const N: usize> {
    fn rhs(&self, t: f64, y: &[f64; N]) -> [f64; N];
}

/// The exact Lagrange equations plus W' = P, the anchor's power: y = [theta, phi, theta_dot,
/// phi_dot, W] (rad, rad, rad/s, rad/s, J).
///
/// Its right-hand side is what the reference (and rk4) spend their time in, so it evaluates
/// the model on one set of sines ([`Terms`], four `sin_cos`).
pub struct ExactSystem<'a> {
    pub params: &'a Params,
}

impl OdeSystem<5> for ExactSystem<'_> {
    #[inline]
    fn rhs(&self, t: f64, y: &[f64; 5]) -> [f64; 5] {
        let e = Terms::at(self.params, t, &[y[0], y[1], y[2], y[3]]);
        [
            y[2],
            y[3],
            e.theta_dd,
            e.phi_dd,
            e.anchor_power(self.params),
        ]
    }
}

/// The paper's (13)-(14) in physical variables, plus W' = P evaluated with the exact model's
/// tension at the paper trajectory's state (so its energy-work residual measures how far the
/// paper's dynamics stray from the physical energy balance).
pub struct PaperSystem<'a> {
    pub params: &'a Params,
    pub groups: &'a Groups,
}

impl OdeSystem<5> for PaperSystem<'_> {
    #[inline]
    fn rhs(&self, t: f64, y: &[f64; 5]) -> [f64; 5] {
        let x = [y[0], y[1], y[2], y[3]];
        let [theta_dd, phi_dd] = paper_ode::accelerations(self.params, self.groups, t, &x);
        let power = diagnostics::anchor_power(self.params, t, &x);
        [y[2], y[3], theta_dd, phi_dd, power]
    }
}
