//! `solidpend explain --format json`'s document: the scenario as validated, its derived
//! groups, the mode frequencies and every warning, without running anything. The Python
//! binding's `explain` returns the same document.

use serde_json::json;

use crate::analysis::warnings;
use crate::scenario::Scenario;

/// The scenario's explanation: `scenario`, `groups` (with the modes and resonance distances),
/// `omega_n`, `big_omega` and `warnings`.
pub fn value(sc: &Scenario) -> serde_json::Value {
    let gr = &sc.groups;
    json!({
        "scenario": sc,
        "groups": gr,
        "omega_n": gr.omega_n(),
        "big_omega": gr.big_omega(),
        "warnings": warnings::scenario_warnings(sc),
    })
}
