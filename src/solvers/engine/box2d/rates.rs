//! Which way of reading Box2D's rates is right, measured: the raw velocities Box2D leaves
//! behind against the central difference of the step-continued angles (what the solver
//! reports), each compared with the reference's rates on `paper-h200.toml` (from its periodic
//! orbit) and `moderate.toml` at the default engine settings (dt 1e-3 s, 4 substeps).

use super::*;
use crate::solvers::engine::cases::{max_errors, rate_cases};
use crate::spec::{EngineModel, EngineName, Integrator, Precision};

pub(super) fn config(string: StringModel, dt_s: f64, substeps: usize) -> EngineConfig {
    let model = EngineModel {
        engine: EngineName::Box2d,
        string,
        precision: Precision::F32,
        integrator: Integrator::Euler,
    };
    EngineConfig::new(model, dt_s, substeps)
}

/// max |engine - reference| over the samples: [theta, phi, theta_dot, phi_dot].
fn errors(p: &Params, x0: State, seconds: f64, string: StringModel, rates: Rates) -> [f64; 4] {
    max_errors(p, x0, seconds, |problem, out| {
        run(problem, &config(string, 1e-3, 4), rates, out).unwrap();
    })
}

#[test]
fn central_differences_give_the_rates_at_the_sample_instant() {
    for (name, p, x0, seconds) in rate_cases() {
        for string in [StringModel::Distance, StringModel::Rope] {
            let [raw, central] =
                [Rates::Raw, Rates::Central].map(|r| errors(&p, x0, seconds, string, r));
            eprintln!(
                "{name} {string}: theta_dot error raw {:.3e}, central {:.3e}; \
                 phi_dot raw {:.3e}, central {:.3e}; theta {:.3e}",
                raw[2], central[2], raw[3], central[3], central[0]
            );
            // The angles do not depend on how the rates are read.
            assert_eq!(raw[0], central[0]);
            // Measured (dt 1e-3, 4 substeps, double-precision positions), theta_dot and
            // phi_dot errors raw / central: moderate distance 2.03e-4 / 1.41e-4 and
            // 1.73e-4 / 8.29e-5, rope 1.41e-4 / 1.08e-4 and 1.51e-4 / 6.92e-5 rad/s: central
            // is better, as in rapier. On paper-h200 both read f32 noise (the 200 m arm's
            // rotation is stored as f32 cosine and sine): distance 8.47e-5 / 2.61e-4 and
            // 3.32e-7 / 1.26e-6, rope 3.73e-4 / 2.84e-4 and 1.84e-6 / 1.37e-6. Central is
            // kept everywhere for one rule; the band pins paper-h200's 3-4x from above.
            let factor = if name == "moderate" { 1.0 } else { 5.0 };
            for q in [2, 3] {
                assert!(
                    central[q] <= factor * raw[q],
                    "{name} {string} q{q}: {central:?} {raw:?}"
                );
            }
        }
    }
}
