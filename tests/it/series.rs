//! The analytic series against independent truths: the exact periodic orbit (Newton shooting
//! plus the reference integrator), the linearised harmonic balance solved as a matrix problem,
//! numbers worked out independently from the printed formulas, and the paper's own ODEs.

use solidpend::model::{Groups, Params};
use solidpend::periodic;
use solidpend::series::Harmonics;
use solidpend::solvers::{self, Problem};
use solidpend::spec::{Body, SeriesSpec, SeriesVariant};
use solidpend::spec::{SolverSpec, TimeGrid, Tolerances};

/// The exact periodic orbit sampled at `n` points over one period: (times, states).
fn exact_orbit(p: &Params, n: usize) -> (Vec<f64>, Vec<[f64; 4]>) {
    let gr = Groups::new(p);
    let orbit = periodic::find(p, &gr).unwrap();
    let problem = Problem {
        params: p,
        groups: &gr,
        body: &Body::MassProperties,
        initial: orbit.initial,
        grid: TimeGrid {
            sample_s: p.period() / n as f64,
            n_intervals: n,
        },
    };
    let spec = SolverSpec::Reference(Tolerances {
        rtol: 1e-13,
        atol: 1e-16,
    });
    let r = solvers::run(&spec, &problem).unwrap();
    (r.t, r.states)
}

/// The harmonics of `variant` (small-forcing at `order`).
fn harmonics(variant: SeriesVariant, order: u8, p: &Params, gr: &Groups) -> Harmonics {
    solidpend::series::harmonics(SeriesSpec { variant, order }, p, gr)
}

/// max |series - exact| over theta and phi along one period (small-forcing at `order`).
fn series_error(p: &Params, variant: SeriesVariant, order: u8) -> f64 {
    let gr = Groups::new(p);
    let h = harmonics(variant, order, p, &gr);
    let (t, x) = exact_orbit(p, 64);
    t.iter()
        .zip(&x)
        .map(|(&t, x)| {
            let s = h.state(p.omega, t);
            (s[0] - x[0]).abs().max((s[1] - x[1]).abs())
        })
        .fold(0.0, f64::max)
}

fn paper(h: f64) -> Params {
    Params {
        g: 9.81,
        l: 1.0,
        h,
        m: 10.0,
        j: 10.0 * h * h / 3.0,
        a: 0.5,
        b: 0.4,
        omega: 0.7004,
    }
}

use solidpend::model::paper_ode;
use solidpend::solvers::system::OdeSystem;

/// An ODE given by its physical accelerations, for DOP853.
struct Accel<F: Fn(f64, &[f64; 4]) -> [f64; 2]>(F);
impl<F: Fn(f64, &[f64; 4]) -> [f64; 2]> OdeSystem<4> for Accel<F> {
    fn rhs(&self, t: f64, y: &[f64; 4]) -> [f64; 4] {
        let [a, b] = (self.0)(t, y);
        [y[2], y[3], a, b]
    }
}

/// max |series - ODE| over theta and phi for one period, the ODE started on the series' state.
fn against_ode(p: &Params, variant: SeriesVariant, f: impl Fn(f64, &[f64; 4]) -> [f64; 2]) -> f64 {
    let gr = Groups::new(p);
    let h = harmonics(variant, 3, p, &gr);
    let t: Vec<f64> = (1..=64).map(|k| k as f64 * p.period() / 64.0).collect();
    let tol = Tolerances {
        rtol: 1e-12,
        atol: 1e-16,
    };
    let out =
        solvers::dop853::solve(&Accel(f), 0.0, h.state(p.omega, 0.0), &t, tol, 1_000_000).unwrap();
    t.iter()
        .zip(&out.states)
        .map(|(&t, x)| {
            let s = h.state(p.omega, t);
            (s[0] - x[0]).abs().max((s[1] - x[1]).abs())
        })
        .fold(0.0, f64::max)
}

/// docs/series.md's spot value: eps = 200, mu = 0.5, omega_n^2 = 64 (Omega = 0.4), delta = 2e-3,
/// sigma = 1e-3, with l = 1 m, h = 200 m, J/m = h^2 and a, b, w to match.
fn spot() -> Params {
    let g = 9.81;
    Params {
        g,
        l: 1.0,
        h: 200.0,
        m: 1.0,
        j: 200.0 * 200.0,
        a: 2e-3 * 200.0,
        b: 1e-3 * 200.0,
        omega: (g / 64.0_f64).sqrt(),
    }
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs().max(1e-300)
}

#[test]
fn the_spot_value_has_series_md_groups() {
    let gr = Groups::new(&spot());
    assert!(close(gr.eps, 200.0, 1e-15) && close(gr.mu, 0.5, 1e-15));
    assert!(close(gr.omega_n2, 64.0, 1e-14) && close(gr.big_omega(), 0.4, 1e-14));
    assert!(close(gr.delta, 2e-3, 1e-15) && close(gr.sigma, 1e-3, 1e-15));
}

#[test]
fn small_forcing_first_and_second_order_solve_the_linear_harmonic_balance() {
    // Independent evaluation: theta = T sin n tau, phi = P sin n tau in the linearised
    // dimensionless equations gives [[W - n^2, -n^2 eps], [-n^2 mu/eps, O - n^2]] (T, P) = r;
    // solve it as a matrix problem and compare with the closed forms.
    let gr = Groups::new(&spot());
    let c = solidpend::series::small_forcing::coefficients(&gr);
    let solve = |n: f64, r: [f64; 2]| {
        let n2 = n * n;
        let a = nalgebra::Matrix2::new(
            gr.omega_n2 - n2,
            -n2 * gr.eps,
            -n2 * gr.mu / gr.eps,
            gr.big_omega2 - n2,
        );
        a.lu().solve(&nalgebra::Vector2::new(r[0], r[1])).unwrap()
    };
    let x1 = solve(1.0, [gr.eps * gr.delta, gr.mu * gr.delta]);
    let x2 = solve(
        2.0,
        [
            -gr.sigma * gr.eps * x1[0] / 2.0,
            -gr.sigma * gr.mu * x1[1] / 2.0,
        ],
    );
    for (ours, independent) in [(c.t1, x1[0]), (c.p1, x1[1]), (c.t2, x2[0]), (c.p2, x2[1])] {
        assert!(close(ours, independent, 1e-12), "{ours} vs {independent}");
    }
}

/// The sin k tau Fourier coefficients (k = 1..3) of theta and phi of the exact periodic orbit.
fn exact_fourier(p: &Params) -> [[f64; 3]; 2] {
    let n = 256;
    let (t, x) = exact_orbit(p, n);
    let mut out = [[0.0; 3]; 2];
    for (q, row) in out.iter_mut().enumerate() {
        for (k, c) in row.iter_mut().enumerate() {
            let kk = (k + 1) as f64;
            *c = 2.0 / n as f64
                * (0..n)
                    .map(|i| x[i][q] * (kk * p.omega * t[i]).sin())
                    .sum::<f64>();
        }
    }
    out
}

#[test]
fn small_forcing_third_order_matches_the_exact_orbits_fourier_coefficients() {
    // The exact orbit's sin tau coefficient is T1 + T31 + O(lambda^5) and its sin 3 tau one
    // T33 + O(lambda^5); at the spot value lambda ~ 2e-3, so the third-order terms (~lambda^3)
    // must be reproduced to about lambda^2 = 4e-6 of themselves: measured 3e-6 to 4e-6; the
    // bound is 25x that.
    let p = spot();
    let c = solidpend::series::small_forcing::coefficients(&Groups::new(&p));
    let [theta, phi] = exact_fourier(&p);
    eprintln!(
        "T31 = {:.6e} (exact - T1: {:.6e}); T33 = {:.6e} (exact {:.6e})",
        c.t31,
        theta[0] - c.t1,
        c.t33,
        theta[2]
    );
    eprintln!(
        "P31 = {:.6e} (exact - P1: {:.6e}); P33 = {:.6e} (exact {:.6e})",
        c.p31,
        phi[0] - c.p1,
        c.p33,
        phi[2]
    );
    let third = [
        (c.t31, theta[0] - c.t1),
        (c.p31, phi[0] - c.p1),
        (c.t33, theta[2]),
        (c.p33, phi[2]),
    ];
    for (ours, exact) in third {
        assert!(close(ours, exact, 1e-4), "{ours:e} vs {exact:e}");
    }
    assert!(close(c.t2, theta[1], 1e-4) && close(c.p2, phi[1], 1e-4));
}

#[test]
fn small_forcing_error_falls_by_4_8_16_when_the_forcing_halves() {
    // Against the exact periodic orbit, the paper's rods at h = 50 and 200, with a and b scaled
    // by 1, 1/2, 1/4. Measured ratios: order 1 4.03 and 4.01; order 2 8.00 to 8.06; order 3
    // 15.96 to 16.15.
    for h in [50.0, 200.0] {
        for (order, expected) in [(1u8, 4.0), (2, 8.0), (3, 16.0)] {
            let errors: Vec<f64> = [1.0, 0.5, 0.25]
                .iter()
                .map(|&lam| {
                    let mut p = paper(h);
                    p.a *= lam;
                    p.b *= lam;
                    series_error(&p, SeriesVariant::SmallForcing, order)
                })
                .collect();
            for w in errors.windows(2) {
                let ratio = w[0] / w[1];
                eprintln!(
                    "h = {h}, order {order}: {:.3e} -> {:.3e}, ratio {ratio:.3}",
                    w[0], w[1]
                );
                // 10% about the asymptotic ratio: the next term of the expansion.
                assert!(
                    (ratio / expected - 1.0).abs() < 0.1,
                    "h {h} order {order}: ratio {ratio}"
                );
            }
        }
    }
}

/// The least-squares slope of log error against log h.
fn slope(hs: &[f64], errors: &[f64]) -> f64 {
    let xs: Vec<f64> = hs.iter().map(|h| h.ln()).collect();
    let ys: Vec<f64> = errors.iter().map(|e| e.ln()).collect();
    let n = xs.len() as f64;
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let cov: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let var: f64 = xs.iter().map(|x| (x - mx).powi(2)).sum();
    cov / var
}

#[test]
fn printed_series_agrees_with_the_paper_ode_at_slope_minus_one() {
    // The paper's own comparison: its printed series against RK4 of its printed (13)-(14)
    // (here DOP853, one period, started on the series' state). The agreement improves like
    // 1/eps (docs/series.md: slope -1); measured 3.39e-5, 1.69e-5, 8.43e-6, 4.21e-6 rad: -1.00.
    let hs = [50.0, 100.0, 200.0, 400.0];
    let errors: Vec<f64> = hs
        .iter()
        .map(|&h| {
            let p = paper(h);
            let gr = Groups::new(&p);
            against_ode(&p, SeriesVariant::Printed, |t, x| {
                paper_ode::accelerations(&p, &gr, t, x)
            })
        })
        .collect();
    let s = slope(&hs, &errors);
    eprintln!("printed vs paper-ode: {errors:?}, slope {s:.3}");
    assert!((s + 1.0).abs() < 0.05, "slope {s}");
    // ... while the same printed series is O(1) off the physics (docs/series.md: Phi too small by
    // about eps^2): its error against the exact orbit exceeds the whole response.
    let p = paper(200.0);
    assert!(series_error(&p, SeriesVariant::Printed, 3) > 1e-2);
}

#[test]
fn corrected_series_solves_the_consistent_pair_faster_than_eps_cubed() {
    // The corrected hierarchy, read as the paper reads its expansion (e = l/h), is the
    // perturbation solution of the consistent pair (errata fixed, cubics restored) through
    // e^2, so their disagreement falls at least like eps^-3 (docs/series.md: slope -3). Measured
    // 9.0e-14 rad at h = 50 and 7.5e-16 at h = 100 (slope -6.9), after which rounding (1e-16)
    // dominates; so only h = 50 and 100 are compared.
    let errors: Vec<f64> = [50.0, 100.0]
        .iter()
        .map(|&h| {
            let p = paper(h);
            let gr = Groups::new(&p);
            let hm = solidpend::series::corrected::harmonics_with(&p, &gr, p.l / p.h);
            let t: Vec<f64> = (1..=64).map(|k| k as f64 * p.period() / 64.0).collect();
            let tol = Tolerances {
                rtol: 1e-13,
                atol: 1e-18,
            };
            let f = |t: f64, x: &[f64; 4]| {
                paper_ode::consistent_accelerations(&p, &gr, p.l / p.h, t, x)
            };
            let out =
                solvers::dop853::solve(&Accel(f), 0.0, hm.state(p.omega, 0.0), &t, tol, 1_000_000)
                    .unwrap();
            t.iter()
                .zip(&out.states)
                .map(|(&t, x)| {
                    let s = hm.state(p.omega, t);
                    (s[0] - x[0]).abs().max((s[1] - x[1]).abs())
                })
                .fold(0.0, f64::max)
        })
        .collect();
    let s = (errors[1] / errors[0]).log2();
    eprintln!("corrected (e = l/h) vs consistent pair: {errors:?}, slope {s:.2}");
    assert!(errors[0] < 1e-11, "{errors:?}");
    assert!(s <= -3.0, "slope {s}");
    // With e = h/l, the physics, the corrected series is right at leading order only for the
    // rods (mu = 0.75): measured 1.0e-3 rad off the exact orbit at h = 200 (20% of the
    // response), where small-forcing order 3 is within 2e-8.
    let p = paper(200.0);
    let corrected = series_error(&p, SeriesVariant::Corrected, 3);
    assert!(corrected > 1e-4 && corrected < 5e-3, "{corrected}");
}

#[test]
fn printed_variant_reproduces_the_printed_formulas() {
    // Numbers worked out by hand-written Python from docs/series.md's printed (23)/(22) at the spot
    // value (e = l/h, times h/l), independently of this implementation.
    let p = spot();
    let hm = harmonics(SeriesVariant::Printed, 3, &p, &Groups::new(&p));
    let expected = [
        (hm.theta[0][0], 0.00634920634680674),
        (hm.theta[0][1], 1.0498026371042246e-17),
        (hm.theta[1][0], -2.6455026455026456e-10),
        (hm.theta[2][0], 2.290478480954672e-17),
        (hm.theta[2][1], -1.9087320674622264e-19),
        (hm.phi[0][0], -3.023431594860167e-08),
        (hm.phi[1][0], 1.7223324514991184e-17),
    ];
    for (ours, python) in expected {
        assert!(close(ours, python, 1e-12), "{ours:e} vs {python:e}");
    }
    assert_eq!(
        (hm.theta[1][1], hm.phi[0][1], hm.phi[2]),
        (0.0, 0.0, [0.0, 0.0])
    );
    // The corrected variant likewise (sin terms only: a reversible system's periodic orbit).
    let hm = harmonics(SeriesVariant::Corrected, 3, &p, &Groups::new(&p));
    let expected = [
        (hm.theta[0][0], 0.0025098814502238654),
        (hm.theta[1][0], -1.0582010582010582e-05),
        (hm.theta[2][0], 4.34778867633491e-08),
        (hm.phi[0][0], -0.0012093726379440667),
        (hm.phi[1][0], 2.755731922398589e-08),
    ];
    for (ours, python) in expected {
        assert!(close(ours, python, 1e-12), "{ours:e} vs {python:e}");
    }
    assert!(hm.theta.iter().chain(&hm.phi).all(|c| c[1] == 0.0));
}

#[test]
fn harmonics_derivatives_are_analytic_derivatives() {
    // theta_dot from the series against a central difference of theta (step 1e-6 s: error
    // ~1e-12 of the rate).
    let p = spot();
    for v in [
        SeriesVariant::Printed,
        SeriesVariant::Corrected,
        SeriesVariant::SmallForcing,
    ] {
        let hm = harmonics(v, 3, &p, &Groups::new(&p));
        for t in [0.0, 0.7, 2.3] {
            let k = 1e-6;
            let (a, b, x) = (
                hm.state(p.omega, t + k),
                hm.state(p.omega, t - k),
                hm.state(p.omega, t),
            );
            for q in 0..2 {
                let fd = (a[q] - b[q]) / (2.0 * k);
                assert!(
                    (fd - x[q + 2]).abs() <= 1e-8 * x[q + 2].abs().max(1e-9),
                    "{v:?} q {q}: {fd} vs {}",
                    x[q + 2]
                );
            }
        }
    }
}
