//! The diagnostics every ODE sample carries: the string tension of the exact model at the
//! sampled state, and the energy-work residual E(t) - E(0) - W(t); and the turning of an
//! integrated (state + work) sequence into [`Sample`]s.

use super::{Sample, Samples};
use crate::model::{Params, State, Terms};

/// The integrators' augmented initial state: the state with zero work done.
pub(super) fn augmented(x0: State) -> [f64; 5] {
    [x0[0], x0[1], x0[2], x0[3], 0.0]
}

/// Turns augmented states `[theta, phi, theta_dot, phi_dot, W]` into samples with the exact
/// model's tension (N) and the energy-work residual (J), E(0) taken at the first sample.
pub(super) struct Augmented<'a> {
    pub params: &'a Params,
    pub out: &'a mut dyn Samples,
    e0: Option<f64>,
}

impl<'a> Augmented<'a> {
    pub fn new(params: &'a Params, out: &'a mut dyn Samples) -> Augmented<'a> {
        Augmented {
            params,
            out,
            e0: None,
        }
    }

    /// Pushes sample `k` at time `t`: the model's tension and energy, on one set of sines
    /// ([`Terms`]).
    pub fn push(&mut self, k: usize, t: f64, y: &[f64; 5]) {
        let p = self.params;
        let x = [y[0], y[1], y[2], y[3]];
        let terms = Terms::at(p, t, &x);
        let energy = terms.energy(p);
        let e0 = *self.e0.get_or_insert(energy);
        self.out.push(&Sample {
            tension: Some(terms.tension),
            energy_residual: Some(energy - e0 - y[4]),
            ..Sample::bare(k, t, x)
        });
    }
}
