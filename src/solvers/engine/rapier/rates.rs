//! Which way of reading the engine's rates is right, measured: the raw velocities rapier
//! leaves behind, a half-substep correction of them, and the central difference of the
//! step-unwrapped angles (what the solver reports). Each is compared with the reference's
//! rates on `paper-h200.toml` (from its periodic orbit) and `moderate.toml`, at the default
//! engine settings (dt 1e-3 s, 4 substeps), for every formulation, in this precision.

use super::*;
use crate::solvers::engine::cases::{max_errors, rate_cases};
use crate::spec::Precision;

/// max |engine - reference| over the samples: [theta, phi, theta_dot, phi_dot].
fn errors(p: &Params, x0: State, seconds: f64, string: StringModel, rates: Rates) -> [f64; 4] {
    max_errors(p, x0, seconds, |problem, out| {
        run(
            problem,
            &EngineConfig::rapier(string, Precision::F64, 1e-3, 4),
            rates,
            out,
        )
        .unwrap();
    })
}

#[test]
fn slow_central_differences_give_the_rates_at_the_sample_instant() {
    let f64_build = std::mem::size_of::<Real>() == 8;
    for (name, p, x0, seconds) in rate_cases() {
        for string in [
            StringModel::Distance,
            StringModel::Rope,
            StringModel::Multibody,
        ] {
            let [raw, half, central] = [Rates::Raw, Rates::HalfStep, Rates::Central]
                .map(|r| errors(&p, x0, seconds, string, r));
            eprintln!(
                "{name} {string} f{}: theta_dot error raw {:.3e}, half-step {:.3e}, central {:.3e}; \
                 phi_dot raw {:.3e}, half-step {:.3e}, central {:.3e}; theta {:.3e}",
                8 * std::mem::size_of::<Real>(),
                raw[2],
                half[2],
                central[2],
                raw[3],
                half[3],
                central[3],
                central[0]
            );
            // The angles do not depend on how the rates are read.
            assert_eq!(raw[0], central[0]);
            if f64_build {
                // Measured (f64): on paper-h200 the distance and rope joints' theta_dot error is
                // 3.10e-5 raw, 3.07e-5 half-step and 2.96e-8 central (1000x: the raw rates pair
                // a body velocity centred half a substep early with the anchor's velocity at
                // the sample, and the half-step correction cannot undo that). Where the
                // formulation's own error dominates (the multibody, the rope on moderate) the
                // three agree to within 6%, central once 1.06x the best; 1.1 allows that.
                for q in [2, 3] {
                    let best = raw[q].min(half[q]);
                    assert!(
                        central[q] <= 1.1 * best,
                        "{name} {string} q{q}: {central:?} {raw:?} {half:?}"
                    );
                }
            }
        }
    }
}
