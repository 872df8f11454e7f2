//! The diagnostic columns every ODE trajectory carries: the string tension of the exact model
//! at each sampled state, and the energy-work residual E(t) - E(0) - W(t).

use super::Column;
use crate::model::{Params, State, diagnostics};

/// Tension (N) and energy-work residual (J) columns for sampled states `states` at times `t`,
/// given the anchor work `work` (J) accumulated along the same trajectory.
pub fn diagnostic_columns(p: &Params, t: &[f64], states: &[State], work: &[f64]) -> Vec<Column> {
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
    vec![
        Column {
            name: "tension",
            unit: "N",
            values: tension,
        },
        Column {
            name: "energy_residual",
            unit: "J",
            values: residual,
        },
    ]
}
