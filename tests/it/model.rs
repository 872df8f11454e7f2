//! The model against independent forms: the dimensional and dimensionless equations, the
//! tension against the body's moment balance, energy minus work along a trajectory, the
//! groups and mode frequencies against `docs/model.md` and against a linearised eigenproblem,
//! the paper's ODE against its own uncollected printed form, and shapes against closed forms.

use approx::assert_relative_eq;
use nalgebra::Matrix2;

use solidpend::analysis;
use solidpend::model::groups::resonance_distance;
use solidpend::model::{Groups, Params, diagnostics, equations, paper_ode};
use solidpend::scenario::Scenario;

use crate::helpers::{moderate, sample_states, shipped};

/// Pointwise identities in double precision; the forms share no code, so agreement to a few
/// hundred ulps (1e-12 relative) is what rounding allows.
const POINTWISE_TOL: f64 = 1e-12;

#[test]
fn dimensional_and_dimensionless_equations_agree() {
    let p = moderate();
    let gr = Groups::new(&p);
    let w = p.omega;
    for (t, x) in sample_states() {
        let [thdd, phdd] = equations::accelerations(&p, t, &x);
        let xt = [x[0], x[1], x[2] / w, x[3] / w];
        let [thpp, phpp] = equations::accelerations_dimensionless(&gr, w * t, &xt);
        let scale = thdd.abs().max(phdd.abs()).max(1.0);
        assert!(
            (thdd - w * w * thpp).abs() <= POINTWISE_TOL * scale,
            "theta'' at t = {t}"
        );
        assert!(
            (phdd - w * w * phpp).abs() <= POINTWISE_TOL * scale,
            "phi'' at t = {t}"
        );
    }
}

#[test]
fn tension_balances_the_body_moment() {
    // The string force is the only force with a moment about C: J phi'' = T h sin(theta - phi).
    let p = moderate();
    for (t, x) in sample_states() {
        let s = (x[0] - x[1]).sin();
        if s.abs() < 0.1 {
            continue; // the identity divides by s
        }
        let [_, phdd] = equations::accelerations(&p, t, &x);
        let tension = diagnostics::tension(&p, t, &x);
        let moment = p.j * phdd / (p.h * s);
        // The tension sums terms of size m g and m l theta'^2; 1e-11 of them is rounding.
        assert!(
            (tension - moment).abs() <= 1e-11 * (p.m * p.g + tension.abs()),
            "t = {t}: {tension} vs {moment}"
        );
    }
}

#[test]
fn tension_is_m_g_at_rest() {
    let mut p = moderate();
    p.a = 0.0;
    p.b = 0.0;
    assert_relative_eq!(
        diagnostics::tension(&p, 0.3, &[0.0; 4]),
        p.m * p.g,
        max_relative = 1e-15
    );
}

#[test]
fn energy_minus_work_stays_constant_with_a_moving_anchor() {
    // The reference integrates W' = -T u . v_O1 beside the state; E(t) - E(0) - W(t) is zero only
    // if the tension, power and energy formulas are consistent with the equations of motion.
    let prepared = analysis::prepare(shipped("moderate"), Some(&[])).unwrap();
    let kept = analysis::Collect::default();
    analysis::execute(prepared, &|_| {}, &kept).unwrap();
    let reference = &kept.trajectory("reference").unwrap();
    let residual = reference.diagnostics.energy_residual.as_ref().unwrap();
    let p = moderate();
    let energy_scale = p.m * p.g * (p.l + p.h);
    let worst = residual.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    // Also show the anchor really does work, so the balance is not trivially zero.
    let work_done = (0..reference.t.len())
        .map(|k| diagnostics::energy(&p, reference.t[k], &reference.states[k]))
        .fold(0.0_f64, |m, e| {
            m.max((e - diagnostics::energy(&p, 0.0, &reference.states[0])).abs())
        });
    eprintln!("energy-work residual {worst:.3e} J; energy excursion {work_done:.3e} J");
    // Measured 5.8 J against the 59 J scale; 1e-3 of it is far below and far above rounding.
    assert!(work_done > 1e-3 * energy_scale);
    // Measured 3.9e-13 J at rtol 1e-12 against a 59 J energy scale; the bound is 15x that.
    assert!(worst < 1e-13 * energy_scale, "residual {worst:e} J");
}

/// The table of `docs/model.md`: (h, Omega, nu_slow, nu_fast), printed to 4 significant digits.
const MODEL_MD_MODES: [(f64, f64, f64, f64); 3] = [
    (50.0, 0.5477, 0.5446, 8.994),
    (200.0, 0.2738, 0.2735, 8.956),
    (400.0, 0.1936, 0.1935, 8.950),
];

/// Half a unit in the 4th significant digit: the rounding of a 4-digit table entry.
fn four_digit_tol(v: f64) -> f64 {
    0.5 * 10f64.powf(v.abs().log10().floor() - 3.0)
}

#[test]
fn groups_match_model_md() {
    for (h, big_omega, nu_slow, nu_fast) in MODEL_MD_MODES {
        let gr = shipped(&format!("paper-h{h}")).groups;
        assert_relative_eq!(gr.eps, h, max_relative = 1e-15);
        assert_relative_eq!(gr.mu, 0.75, max_relative = 1e-12);
        assert_relative_eq!(gr.gamma, gr.mu / (gr.eps * gr.eps), max_relative = 1e-12);
        // docs/model.md rounds omega_n^2 = 9.81/0.7004^2 = 19.9976 to 20.
        assert!((gr.omega_n2 - 20.0).abs() < 0.005);
        for (ours, printed) in [
            (gr.big_omega(), big_omega),
            (gr.nu_slow, nu_slow),
            (gr.nu_fast, nu_fast),
        ] {
            assert!(
                (ours - printed).abs() <= four_digit_tol(printed),
                "h = {h}: {ours} vs {printed}"
            );
        }
    }
}

#[test]
fn mode_frequencies_are_roots_of_the_resonance_polynomial_and_linear_eigenvalues() {
    for p in [
        moderate(),
        shipped("paper-h50").params,
        shipped("plate-shape").params,
    ] {
        let gr = Groups::new(&p);
        for nu in gr.modes() {
            let d = resonance_distance(gr.omega_n2, gr.big_omega2, gr.mu, nu);
            let scale = gr.omega_n2 * gr.big_omega2 + nu.powi(4);
            assert!(d.abs() <= POINTWISE_TOL * scale, "D(nu = {nu}) = {d}");
        }
        // Independent formulation: M0 x'' = -K x with M0 the mass matrix at rest.
        let k2 = p.j / p.m;
        let m0 = Matrix2::new(p.l * p.l, p.l * p.h, p.l * p.h, p.h * p.h + k2);
        let k = Matrix2::new(p.g * p.l, 0.0, 0.0, p.g * p.h);
        let eig = (m0.try_inverse().unwrap() * k).complex_eigenvalues();
        let mut nus: Vec<f64> = eig.iter().map(|z| z.re.sqrt() / p.omega).collect();
        nus.sort_by(f64::total_cmp);
        assert_relative_eq!(nus[0], gr.nu_slow, max_relative = 1e-10);
        assert_relative_eq!(nus[1], gr.nu_fast, max_relative = 1e-10);
    }
}

#[test]
fn paper_ode_satisfies_its_printed_uncollected_form() {
    // Evaluate both sides of (13)-(14) exactly as docs/series.md prints them, with the solver's
    // Theta'' and Phi'' substituted: the residuals must vanish.
    let p = shipped("paper-h50").params;
    let gr = Groups::new(&p);
    let e = p.l / p.h;
    let w = p.omega;
    for (t, x) in sample_states() {
        let x = x.map(|v| 0.05 * v); // physical angles of a few degrees
        let [thdd, phdd] = paper_ode::accelerations(&p, &gr, t, &x);
        let (th, ph, thp, php) = (e * x[0], e * x[1], e * x[2] / w, e * x[3] / w);
        let (thpp, phpp) = (e * thdd / (w * w), e * phdd / (w * w));
        let tau = w * t;
        let (d, s, g) = (gr.delta, gr.sigma, gr.gamma);
        let lhs1 = thpp + gr.omega_n2 * th;
        let rhs1 = d * tau.sin()
            - e * (thpp + th * s * tau.cos())
            - e * e / 2.0 * th * th * d * tau.sin()
            + e.powi(3)
                * (phpp * th * th / 2.0 + phpp * ph * ph / 2.0 - th * ph * phpp - php * php * th
                    + php * php * ph
                    + th.powi(3) * s * tau.cos() / 6.0);
        let lhs2 = phpp + gr.big_omega2 * ph;
        let rhs2 = e * g * (-thpp + d * tau.sin())
            + e.powi(3)
                * g
                * (thpp * th * th / 2.0 + thpp * ph * ph / 2.0 - thpp * th * ph + thp * thp * th
                    - thp * thp * ph
                    - d / 2.0 * ph * ph * tau.sin()
                    - s * ph * tau.cos());
        let scale = lhs1.abs().max(d).max(1e-300);
        assert!(
            (lhs1 - rhs1).abs() <= POINTWISE_TOL * scale,
            "(13) at t = {t}"
        );
        assert!(
            (lhs2 - rhs2).abs() <= POINTWISE_TOL * lhs2.abs().max(scale),
            "(14) at t = {t}"
        );
    }
}

fn body_of(shape: &str) -> Params {
    let text = format!(
        "[string]\nlength = 1.0\n[body.shape]\n{shape}\n[anchor]\na = 0.0\nb = 0.0\nomega = 1.0\n[time]\nduration = 1.0\nsample = 0.5\n"
    );
    Scenario::parse(&text, "test.toml", Some("test"))
        .unwrap_or_else(|e| panic!("{e}"))
        .params
}

#[test]
fn shapes_get_closed_form_mass_properties() {
    // Cuboid 2hx x 2hy: m = rho 4 hx hy, J = m (4hx^2 + 4hy^2)/12; attach at the top edge: h = hy.
    let p = body_of(
        "kind = \"cuboid\"\nhalf_extents = [0.1, 0.5]\ndensity = 10.0\nattach = [0.0, 0.5]",
    );
    assert_relative_eq!(p.m, 2.0, max_relative = 1e-12);
    assert_relative_eq!(p.j, 2.0 * (0.04 + 1.0) / 12.0, max_relative = 1e-12);
    assert_relative_eq!(p.h, 0.5, max_relative = 1e-12);
    // Ball: m = rho pi r^2, J = m r^2 / 2; attached on its rim: h = r.
    let p = body_of("kind = \"ball\"\nradius = 0.3\ndensity = 2.0\nattach = [0.3, 0.0]");
    let m = 2.0 * std::f64::consts::PI * 0.09;
    assert_relative_eq!(p.m, m, max_relative = 1e-12);
    assert_relative_eq!(p.j, m * 0.09 / 2.0, max_relative = 1e-12);
    assert_relative_eq!(p.h, 0.3, max_relative = 1e-12);
    // Right triangle (0,0), (3,0), (0,3) given clockwise: centroid (1, 1), area 4.5,
    // J about the centroid = m (a^2 + b^2) / 18 for legs a = b = 3; attached at the origin.
    let p = body_of(
        "kind = \"polygon\"\npoints = [[0.0, 0.0], [0.0, 3.0], [3.0, 0.0]]\ndensity = 1.0\nattach = [0.0, 0.0]",
    );
    assert_relative_eq!(p.m, 4.5, max_relative = 1e-12);
    assert_relative_eq!(p.j, 4.5 * 18.0 / 18.0, max_relative = 1e-12);
    assert_relative_eq!(p.h, 2f64.sqrt(), max_relative = 1e-12);
}

#[test]
fn anchor_velocity_and_acceleration_are_derivatives_of_its_position() {
    // Central differences with step 1e-5 s are accurate to O(k^2) ~ 1e-10 relative here.
    let p = moderate();
    let k = 1e-5;
    for t in [0.0, 0.4, 1.7, 3.1] {
        let [x1, y1] = p.anchor_position(t + k);
        let [x0, y0] = p.anchor_position(t - k);
        let [vx, vy] = p.anchor_velocity(t);
        assert!(
            (vx - (x1 - x0) / (2.0 * k)).abs() < 1e-9 && (vy - (y1 - y0) / (2.0 * k)).abs() < 1e-9
        );
        let [v1x, v1y] = p.anchor_velocity(t + k);
        let [v0x, v0y] = p.anchor_velocity(t - k);
        let [ax, ay] = p.anchor_acceleration(t);
        assert!(
            (ax - (v1x - v0x) / (2.0 * k)).abs() < 1e-9
                && (ay - (v1y - v0y) / (2.0 * k)).abs() < 1e-9
        );
    }
    // O1(0) is the ellipse's lowest point (Y down): (0, b).
    assert_eq!(p.anchor_position(0.0), [0.0, p.b]);
}

/// max over sample times of |consistent pair - exact| in the accelerations (rad/s^2) at the
/// state direction `x` scaled by `lambda`.
fn truncation_error(p: &Params, lambda: f64) -> f64 {
    let gr = Groups::new(p);
    let x = [0.3 * lambda, -0.2 * lambda, 0.5 * lambda, -0.4 * lambda];
    (0..16)
        .map(|k| {
            let t = 0.37 * k as f64;
            let exact = equations::accelerations(p, t, &x);
            let cut = paper_ode::consistent_accelerations(p, &gr, p.h / p.l, t, &x);
            (exact[0] - cut[0]).abs().max((exact[1] - cut[1]).abs())
        })
        .fold(0.0, f64::max)
}

#[test]
fn the_consistent_pair_truncates_the_exact_equations_at_e_cubed() {
    // What `paper-ode-consistent` integrates, checked pointwise against the exact equations by
    // the order at which its acceleration error falls when the state is halved (lambda 0.01 ->
    // 0.005 -> 0.0025 along one direction, moderate.toml's parameters):
    // - fixed anchor: sin is kept to third order, so the remainder is O(x^5); measured ratio
    //   31.998, order 5.000;
    // - horizontal forcing only: cos is kept to second order, so forcing times its remainder
    //   is O(x^4); measured ratios 26.3, 23.6 (orders 4.7, 4.6, falling towards 4);
    // - vertical forcing: O(x^3). The pair is complete through e^3 in the paper's bookkeeping,
    //   but the cubic of -mu sigma cos tau sin phi maps to +gamma e^4 sigma Phi^3 cos tau / 6,
    //   one order further, so it is left out; measured ratio 8.108, order 3.02.
    let orders = |p: &Params| {
        let e: Vec<f64> = [0.01, 0.005, 0.0025]
            .iter()
            .map(|&l| truncation_error(p, l))
            .collect();
        eprintln!("a = {}, b = {}: errors {e:?}", p.a, p.b);
        [(e[0] / e[1]).log2(), (e[1] / e[2]).log2()]
    };
    let fixed = orders(&Params {
        a: 0.0,
        b: 0.0,
        ..moderate()
    });
    let horizontal = orders(&Params {
        b: 0.0,
        ..moderate()
    });
    let vertical = orders(&Params {
        a: 0.0,
        ..moderate()
    });
    eprintln!("orders: fixed {fixed:.3?}, horizontal {horizontal:.3?}, vertical {vertical:.3?}");
    // 0.05 on an order is a 3.5% ratio: room for the next term at these small states.
    assert!(fixed.iter().all(|o| (o - 5.0).abs() < 0.05), "{fixed:?}");
    assert!(horizontal.iter().all(|&o| o > 4.0 - 0.05), "{horizontal:?}");
    assert!((vertical[1] - 3.0).abs() < 0.05, "{vertical:?}");
}
