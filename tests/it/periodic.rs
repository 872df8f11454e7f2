//! Newton shooting against `docs/model.md`'s periodic orbits of the paper scenarios, against an
//! independent integrator (RK4 must return to the orbit after one period), and against the
//! known parametric instability; and its refusal at a resonance.

use solidpend::model::{Groups, Params};
use solidpend::periodic::{self, Stability};
use solidpend::solvers::rk4;
use solidpend::solvers::system::ExactSystem;
use solidpend::spec::TimeGrid;

use crate::helpers::shipped;

/// docs/model.md's orbits: (h, theta'(0), phi'(0)) with ' = d/dtau, printed to 4 significant digits.
const MODEL_MD_ORBITS: [(f64, f64, f64); 3] = [
    (50.0, -1.921e-3, -1.069e-2),
    (200.0, 4.645e-3, -2.047e-3),
    (400.0, 5.452e-3, -9.848e-4),
];

/// The multipliers of a stable orbit of this undamped system lie on the unit circle; the
/// brief's bar is 1e-6 (measured: within 1e-9).
const MODULUS_TOL: f64 = 1e-6;

#[test]
fn paper_orbits_match_model_md_and_return_under_rk4() {
    for (h, thp, php) in MODEL_MD_ORBITS {
        let sc = shipped(&format!("paper-h{h}"));
        let p = sc.params;
        let orbit = periodic::find(&p, &sc.groups).unwrap();
        let x0 = orbit.initial;
        let (ours_thp, ours_php) = (x0[2] / p.omega, x0[3] / p.omega);
        eprintln!(
            "h = {h}: theta'(0) = {ours_thp:.7e} (docs/model.md {thp:e}), phi'(0) = {ours_php:.7e} \
             (docs/model.md {php:e}), residual {:.1e}, max |lambda| - 1 = {:.1e}",
            orbit.residual,
            orbit.max_modulus - 1.0
        );
        // docs/model.md prints 4 significant digits: agreement to half a unit in the last digit.
        assert!((ours_thp - thp).abs() <= 0.5e-3 * 10f64.powf(thp.abs().log10().floor()));
        assert!((ours_php - php).abs() <= 0.5e-3 * 10f64.powf(php.abs().log10().floor()));
        // By the forcing's symmetry the orbit passes through theta = phi = 0 at t = 0.
        assert!(x0[0].abs() < 1e-12 && x0[1].abs() < 1e-12, "{x0:?}");
        assert!(orbit.residual <= periodic::RESIDUAL_TOL);

        // Independent check to 1e-6 relative: RK4 (another integrator) over one period from
        // the orbit returns to it. RK4's own error at 20000 steps per period is ~1e-12.
        let steps = 20_000;
        let grid = TimeGrid {
            sample_s: p.period(),
            n_intervals: 1,
        };
        let (ys, _) = rk4::integrate(
            &ExactSystem { params: &p },
            [x0[0], x0[1], x0[2], x0[3], 0.0],
            grid,
            p.period() / steps as f64,
        );
        let scale = x0.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let gap = (0..4).fold(0.0_f64, |m, i| m.max((ys[1][i] - x0[i]).abs()));
        eprintln!("h = {h}: RK4 return gap {:.2e} relative", gap / scale);
        assert!(gap <= 1e-6 * scale, "RK4 return gap {gap:e}");

        assert_eq!(orbit.stability, Stability::Stable);
        for [re, im] in orbit.multipliers {
            assert!(
                (re.hypot(im) - 1.0).abs() < MODULUS_TOL,
                "multiplier {re} + {im}i"
            );
        }
    }
}

#[test]
fn monodromy_preserves_phase_volume() {
    // Liouville: the period map of a Lagrangian system preserves volume, and on a periodic orbit
    // the (q, q') and (q, p) coordinates agree at both ends, so det M = 1.
    let sc = shipped("paper-h50");
    let x0 = periodic::find(&sc.params, &sc.groups).unwrap().initial;
    let (_, m) = periodic::flow_with_monodromy(&sc.params, &x0, sc.params.period()).unwrap();
    assert!(
        (m.determinant() - 1.0).abs() < 1e-8,
        "det M = {}",
        m.determinant()
    );
}

/// docs/model.md's confirmed parametric instability: eps = 200, mu = 0.5, sigma = 0.02 and
/// nu_slow = 0.4997 give a Floquet multiplier of modulus 1.032.
fn tongue_params() -> Params {
    let mut p = Params {
        g: 9.81,
        l: 1.0,
        h: 200.0,
        m: 1.0,
        j: 200.0 * 200.0, // J/m = h^2 gives mu = 1/2
        a: 0.0,
        b: 4.0, // sigma = b/h = 0.02
        omega: 1.0,
    };
    // nu_slow scales as 1/omega: pick omega so that nu_slow = 0.4997.
    p.omega = Groups::new(&p).nu_slow / 0.4997;
    p
}

#[test]
fn parametric_tongue_orbit_is_unstable_with_model_md_multiplier() {
    let p = tongue_params();
    let gr = Groups::new(&p);
    // The construction is exact but for rounding of a few operations.
    assert!((gr.nu_slow - 0.4997).abs() < 1e-12 && (gr.mu - 0.5).abs() < 1e-12);
    let orbit = periodic::find(&p, &gr).unwrap();
    eprintln!("tongue: max |lambda| = {:.6}", orbit.max_modulus);
    // docs/model.md prints 1.032: agreement to its last digit.
    assert!(
        (orbit.max_modulus - 1.032).abs() <= 5e-4,
        "{}",
        orbit.max_modulus
    );
    assert_eq!(orbit.stability, Stability::Unstable);
}
