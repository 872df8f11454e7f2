//! The diagnostic columns every ODE trajectory carries: the string tension of the exact model
//! at each sampled state, and the energy-work residual E(t) - E(0) - W(t); and the packing of
//! an integrated (state + work) sequence into a [`Trajectory`].

use super::{Cost, Diagnostics, Trajectory};
use crate::model::{Params, State, diagnostics};

/// The integrators' augmented initial state: the state with zero work done.
pub(super) fn augmented(x0: State) -> [f64; 5] {
    [x0[0], x0[1], x0[2], x0[3], 0.0]
}

/// A trajectory from augmented states `[theta, phi, theta_dot, phi_dot, W]` sampled at `t`.
pub(super) fn from_augmented(p: &Params, t: Vec<f64>, ys: &[[f64; 5]], cost: Cost) -> Trajectory {
    let states: Vec<State> = ys.iter().map(|y| [y[0], y[1], y[2], y[3]]).collect();
    let work: Vec<f64> = ys.iter().map(|y| y[4]).collect();
    let diagnostics = diagnostics_of(p, &t, &states, &work);
    Trajectory {
        t,
        states,
        diagnostics,
        cost,
    }
}

/// Tension (N) and energy-work residual (J) for sampled states `states` at times `t`, given
/// the anchor work `work` (J) accumulated along the same trajectory.
pub fn diagnostics_of(p: &Params, t: &[f64], states: &[State], work: &[f64]) -> Diagnostics {
    let tension = t
        .iter()
        .zip(states)
        .map(|(&t, x)| diagnostics::tension(p, t, x))
        .collect();
    let e0 = diagnostics::energy(p, t[0], &states[0]);
    let residual = t
        .iter()
        .zip(states)
        .zip(work)
        .map(|((&t, x), w)| diagnostics::energy(p, t, x) - e0 - w)
        .collect();
    Diagnostics {
        tension: Some(tension),
        energy_residual: Some(residual),
        ..Diagnostics::default()
    }
}
