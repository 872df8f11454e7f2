//! Which way of reading the engine's rates is right, measured: the raw velocities rapier
//! leaves behind, a half-substep correction of them, and the central difference of the
//! step-unwrapped angles (what the solver reports). Each is compared with the reference's
//! rates on `paper-h200.toml` (from its periodic orbit) and `moderate.toml`, at the default
//! engine settings (dt 1e-3 s, 4 substeps), for every formulation, in this precision.

use super::*;
use crate::solvers::Trajectory;
use crate::spec::{Precision, SolverSpec, TimeGrid, Tolerances};

/// (name, params, initial state, duration in s).
fn cases() -> Vec<(&'static str, Params, State, f64)> {
    let w = 0.7004;
    let paper = Params {
        g: 9.81,
        l: 1.0,
        h: 200.0,
        m: 10.0,
        j: 10.0 * 200.0 * 200.0 / 3.0,
        a: 0.5,
        b: 0.4,
        omega: w,
    };
    let moderate = Params {
        g: 9.81,
        l: 1.0,
        h: 2.0,
        m: 2.0,
        j: 0.5,
        a: 0.1,
        b: 0.08,
        omega: 2.0,
    };
    // paper-h200's periodic orbit at t = 0 (docs/model.md, d/dtau times w).
    let orbit = [0.0, 0.0, 4.6451300e-3 * w, -2.0466479e-3 * w];
    vec![
        ("paper-h200", paper, orbit, 90.0),
        ("moderate", moderate, [0.05, 0.05, 0.0, 0.0], 60.0),
    ]
}

/// max |engine - reference| over the samples: [theta, phi, theta_dot, phi_dot].
fn errors(p: &Params, x0: State, seconds: f64, string: StringModel, rates: Rates) -> [f64; 4] {
    let gr = crate::model::Groups::new(p);
    let grid = TimeGrid {
        sample_s: 0.05,
        n_intervals: (seconds / 0.05).round() as usize,
    };
    let problem = Problem {
        params: p,
        groups: &gr,
        body: &Body::MassProperties,
        initial: x0,
        grid,
    };
    let reference = crate::solvers::run(
        &SolverSpec::Reference(Tolerances {
            rtol: 1e-12,
            atol: 1e-14,
        }),
        &problem,
    )
    .unwrap();
    let config = EngineConfig::rapier(string, Precision::F64, 1e-3, 4);
    let mut engine = Trajectory::default();
    run(&problem, &config, rates, &mut engine).unwrap();
    std::array::from_fn(|q| {
        engine
            .states
            .iter()
            .zip(&reference.states)
            .fold(0.0_f64, |m, (a, b)| m.max((a[q] - b[q]).abs()))
    })
}

#[test]
fn slow_central_differences_give_the_rates_at_the_sample_instant() {
    let f64_build = std::mem::size_of::<Real>() == 8;
    for (name, p, x0, seconds) in cases() {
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
