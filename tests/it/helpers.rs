//! Shared fixtures: scenario loading by name and small physical parameter sets.

use std::path::PathBuf;

use solidpend::model::Params;
use solidpend::scenario::Scenario;

/// The shipped scenario `name` (file stem under `scenarios/`).
pub fn shipped(name: &str) -> Scenario {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join(format!("{name}.toml"));
    Scenario::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// `moderate.toml`'s parameters: l 1, h 2, a 0.1, b 0.08, w 2, m 2, J 0.5.
pub fn moderate() -> Params {
    Params {
        g: 9.81,
        l: 1.0,
        h: 2.0,
        m: 2.0,
        j: 0.5,
        a: 0.1,
        b: 0.08,
        omega: 2.0,
    }
}

/// A deterministic spread of states well away from equilibrium, for pointwise identities.
pub fn sample_states() -> Vec<(f64, [f64; 4])> {
    (0..25)
        .map(|k| {
            let s = k as f64;
            (
                0.37 * s,
                [
                    0.9 * (1.3 * s).sin(),
                    -0.7 * (0.7 * s + 0.4).cos(),
                    1.5 * (2.1 * s).cos(),
                    -1.1 * (0.9 * s).sin(),
                ],
            )
        })
        .collect()
}
