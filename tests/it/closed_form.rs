//! The integrators against a closed form: a forced harmonic oscillator
//! x'' + w0^2 x = F cos(W t), whose exact solution is
//! x = A cos w0 t + B sin w0 t + F/(w0^2 - W^2) cos W t. It is time dependent, so it catches
//! wrong stage nodes (the defect that disqualified `ode_solvers`' DOP853), and it is where the
//! reference earns its role as the yardstick.

use differential_equations::prelude::{ExplicitRungeKutta, IVP, ODE};

use solidpend::solvers::system::OdeSystem;
use solidpend::solvers::{dop853, rk4};
use solidpend::spec::{TimeGrid, Tolerances};

struct Forced {
    w0: f64,
    f: f64,
    w: f64,
}

impl OdeSystem<2> for Forced {
    fn rhs(&self, t: f64, y: &[f64; 2]) -> [f64; 2] {
        [
            y[1],
            -self.w0 * self.w0 * y[0] + self.f * (self.w * t).cos(),
        ]
    }
}

impl Forced {
    fn exact(&self, t: f64, x0: f64, v0: f64) -> [f64; 2] {
        let c = self.f / (self.w0 * self.w0 - self.w * self.w);
        let a = x0 - c;
        let b = v0 / self.w0;
        let (s0, c0) = (self.w0 * t).sin_cos();
        let (s, cw) = (self.w * t).sin_cos();
        [
            a * c0 + b * s0 + c * cw,
            self.w0 * (-a * s0 + b * c0) - c * self.w * s,
        ]
    }
}

const SYSTEM: Forced = Forced {
    w0: 2.0,
    f: 1.5,
    w: 0.7,
};

/// The brief's bar for trusting the reference as the yardstick.
const REFERENCE_TOL: f64 = 1e-10;

#[test]
fn dop853_reaches_1e_10_on_the_forced_oscillator() {
    let t_eval: Vec<f64> = (0..=400).map(|k| k as f64 * 0.1).collect();
    let tol = Tolerances {
        rtol: 1e-12,
        atol: 1e-14,
    };
    let out = dop853::solve(&SYSTEM, 0.0, [0.3, -0.2], &t_eval, tol, 100_000).unwrap();
    // The largest deviation from the closed form over the samples.
    let worst_of = |states: &[[f64; 2]]| {
        t_eval
            .iter()
            .zip(states)
            .map(|(&t, y)| {
                let e = SYSTEM.exact(t, 0.3, -0.2);
                (y[0] - e[0]).abs().max((y[1] - e[1]).abs())
            })
            .fold(0.0, f64::max)
    };
    let worst = worst_of(&out.states);
    eprintln!("DOP853 max error over 40 s (at 401 samples): {worst:.3e}");
    assert!(
        worst < REFERENCE_TOL,
        "DOP853 error {worst:e} >= {REFERENCE_TOL:e}"
    );
    // A meaningful test must also be able to fail: looser tolerances must show a larger error.
    let loose = dop853::solve(
        &SYSTEM,
        0.0,
        [0.3, -0.2],
        &t_eval,
        Tolerances {
            rtol: 1e-5,
            atol: 1e-7,
        },
        100_000,
    )
    .unwrap();
    let loose_worst = worst_of(&loose.states);
    eprintln!("DOP853 at rtol 1e-5: max error {loose_worst:.3e}");
    assert!(loose_worst > worst, "{loose_worst:e} <= {worst:e}");
}

#[test]
fn rk4_has_observed_order_four_on_the_forced_oscillator() {
    // Errors at t = 20 s for dt = 0.04, 0.02, 0.01: ratios of 16 mean order 4.
    let errors: Vec<f64> = [0.04, 0.02, 0.01]
        .iter()
        .map(|&dt| {
            let grid = TimeGrid {
                sample_s: 20.0,
                n_intervals: 1,
            };
            let (ys, _) = rk4::integrate(&SYSTEM, [0.3, -0.2], grid, dt);
            (ys[1][0] - SYSTEM.exact(20.0, 0.3, -0.2)[0]).abs()
        })
        .collect();
    for pair in errors.windows(2) {
        let order = (pair[0] / pair[1]).log2();
        eprintln!(
            "RK4 forced oscillator: {:.3e} -> {:.3e}, order {order:.3}",
            pair[0], pair[1]
        );
        // Order 4 up to the O(dt) correction of the leading error term at these step sizes.
        assert!((order - 4.0).abs() < 0.1, "observed order {order}");
    }
}

impl ODE<f64, [f64; 2]> for Forced {
    fn diff(&self, t: f64, y: &[f64; 2], dydt: &mut [f64; 2]) {
        *dydt = self.rhs(t, y);
    }
}

/// Regression guard on a defect of `differential-equations` 0.7.0: its DOP853 dense output
/// nests the 7th-order `conpar` terms with s and 1 - s swapped, so interpolated values are
/// about 5th order (8e-9 at rtol 1e-12) while the step ends are good to 1e-12. solidpend
/// therefore never interpolates (`solvers::dop853::solve` steps to every sample). This test
/// documents the current behaviour: when an upgrade fixes the interpolant it fails, and the
/// workaround can go.
#[test]
fn differential_equations_0_7_dense_output_is_degraded() {
    let method = || ExplicitRungeKutta::dop853().rtol(1e-12).atol(1e-14);
    let t_eval: Vec<f64> = (0..=400).map(|k| k as f64 * 0.1).collect();
    let error_at = |t: &[f64], y: &[[f64; 2]]| {
        t.iter()
            .zip(y)
            .map(|(&t, y)| (y[0] - SYSTEM.exact(t, 0.3, -0.2)[0]).abs())
            .fold(0.0, f64::max)
    };
    let dense = IVP::ode(&SYSTEM, 0.0, 40.0, [0.3, -0.2])
        .t_eval(&t_eval)
        .method(method())
        .solve()
        .unwrap();
    let steps = IVP::ode(&SYSTEM, 0.0, 40.0, [0.3, -0.2])
        .method(method())
        .solve()
        .unwrap();
    let (dense_err, step_err) = (error_at(&dense.t, &dense.y), error_at(&steps.t, &steps.y));
    eprintln!("DOP853 0.7.0: interpolated error {dense_err:.2e}, step-end error {step_err:.2e}");
    assert!(step_err < REFERENCE_TOL);
    assert!(
        dense_err > 1e3 * step_err,
        "the dense output now matches the steps: drop the workaround"
    );
}

/// The reference is one integration across the sample grid, not a restart per sample: on
/// paper-h200 (1801 samples) at rtol 1e-6 it takes 27,018 right-hand sides (measured), where
/// restarting cost 55,802 at every rtol; the bound leaves 10% for a platform's rounding of
/// step sizes. At rtol 1e-12 it stays as accurate against rtol 1e-14 as before (measured
/// 2.4e-15 rad; the restarting version 1.2e-15), far inside the 1e-12 the reports rely on.
#[test]
fn the_reference_integrates_across_samples_without_restarting() {
    use solidpend::spec::SolverSpec;
    let sc = solidpend::scenario::Scenario::embedded_default();
    let prepared = solidpend::analysis::prepare(sc, Some(&[])).unwrap();
    let problem = prepared.problem();
    let run = |rtol: f64, atol: f64| {
        solidpend::solvers::run(&SolverSpec::Reference(Tolerances { rtol, atol }), &problem)
            .unwrap()
    };
    let loose = run(1e-6, 1e-8);
    let evals = loose.cost.rhs_evals.unwrap();
    assert!(evals < 30_000, "{evals} right-hand sides at rtol 1e-6");
    let (fine, tight) = (run(1e-12, 1e-14), run(1e-14, 1e-16));
    let worst = fine
        .states
        .iter()
        .zip(&tight.states)
        .map(|(a, b)| (a[0] - b[0]).abs().max((a[1] - b[1]).abs()))
        .fold(0.0, f64::max);
    assert!(worst < 1e-13, "{worst:e} rad");
}
