//! The paper's large-parameter series and a valid small-forcing expansion, each as a
//! trigonometric polynomial in tau = w t (harmonics 1 to 3) of the physical angles, so that
//! every variant is evaluated in closed form, with analytic derivatives, at any time.
//!
//! - [`printed`]: eqs. (23) and (22) exactly as printed, with e = l/h and theta = (h/l) Theta.
//! - [`corrected`]: the paper's method done right (errata fixed, gravity cubics restored),
//!   e = h/l; accurate only where mu is small.
//! - [`small_forcing`]: exact in eps, mu and omega_n, expanded in the forcing (delta, sigma) to
//!   order 1, 2 or 3.
//!
//! Each variant lists the denominators it divides by ([`denominators`]), so that a scenario
//! near a singular one is refused with the denominator named; `docs/series.md` has every
//! formula.

pub mod corrected;
pub mod printed;
pub mod small_forcing;

use serde::Serialize;

use crate::model::{Groups, Params, State};
use crate::spec::{SeriesSpec, SeriesVariant};

/// The denominators `spec` divides by, named as a user should see them.
pub fn denominators(spec: SeriesSpec, gr: &Groups) -> Vec<(&'static str, f64)> {
    match spec.variant {
        SeriesVariant::Printed | SeriesVariant::Corrected => {
            let d = PaperDenominators::new(gr);
            vec![
                ("W1 = omega_n^2 - 1", d.w1),
                ("W4 = omega_n^2 - 4", d.w4),
                ("W9 = omega_n^2 - 9", d.w9),
                ("O1 = Omega^2 - 1", d.o1),
                ("O4 = Omega^2 - 4", d.o4),
            ]
        }
        SeriesVariant::SmallForcing => {
            const NAMES: [&str; 3] = [
                "D1 = (omega_n^2 - 1)(Omega^2 - 1) - mu",
                "D2 = (omega_n^2 - 4)(Omega^2 - 4) - 16 mu",
                "D3 = (omega_n^2 - 9)(Omega^2 - 9) - 81 mu",
            ];
            (0..spec.order as usize)
                .map(|n| (NAMES[n], gr.resonance[n]))
                .collect()
        }
    }
}

/// The periodic response `spec` predicts.
pub fn harmonics(spec: SeriesSpec, p: &Params, gr: &Groups) -> Harmonics {
    match spec.variant {
        SeriesVariant::Printed => printed::harmonics(p, gr),
        SeriesVariant::Corrected => corrected::harmonics(p, gr),
        SeriesVariant::SmallForcing => small_forcing::harmonics(gr, spec.order),
    }
}

/// The denominators of the paper's hierarchy: W_k = omega_n^2 - k, O_k = Omega^2 - k.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PaperDenominators {
    pub w1: f64,
    pub w4: f64,
    pub w9: f64,
    pub o1: f64,
    pub o4: f64,
}

impl PaperDenominators {
    pub fn new(gr: &Groups) -> Self {
        PaperDenominators {
            w1: gr.omega_n2 - 1.0,
            w4: gr.omega_n2 - 4.0,
            w9: gr.omega_n2 - 9.0,
            o1: gr.big_omega2 - 1.0,
            o4: gr.big_omega2 - 4.0,
        }
    }
}

/// theta(tau) = sum_k theta[k-1][0] sin k tau + theta[k-1][1] cos k tau, k = 1..3 (rad), and
/// likewise phi: a 2 pi-periodic response in physical angles.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Harmonics {
    pub theta: [[f64; 2]; 3],
    pub phi: [[f64; 2]; 3],
}

impl Harmonics {
    /// The state (rad, rad/s) at time `t` (s) for forcing rate `omega` (rad/s).
    pub fn state(&self, omega: f64, t: f64) -> State {
        let tau = omega * t;
        let eval = |c: &[[f64; 2]; 3]| {
            let mut value = 0.0;
            let mut rate = 0.0;
            for (k, [s, co]) in c.iter().enumerate() {
                let n = (k + 1) as f64;
                let (sn, cn) = (n * tau).sin_cos();
                value += s * sn + co * cn;
                rate += n * (s * cn - co * sn);
            }
            (value, omega * rate)
        };
        let (theta, theta_dot) = eval(&self.theta);
        let (phi, phi_dot) = eval(&self.phi);
        [theta, phi, theta_dot, phi_dot]
    }

    /// An upper bound on |theta| and |phi| over a period: the sum of the coefficients' sizes.
    pub fn amplitude_bound(&self) -> f64 {
        let sum = |c: &[[f64; 2]; 3]| c.iter().map(|[s, co]| s.abs() + co.abs()).sum::<f64>();
        sum(&self.theta).max(sum(&self.phi))
    }

    /// Every coefficient multiplied by `factor` (the paper's mapping theta = (h/l) Theta).
    pub(crate) fn scaled(mut self, factor: f64) -> Harmonics {
        for c in self.theta.iter_mut().chain(self.phi.iter_mut()) {
            c[0] *= factor;
            c[1] *= factor;
        }
        self
    }
}
