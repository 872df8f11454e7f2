//! RK4 on the exact equations against the reference: its observed order of convergence on a
//! forced, non-resonant case, and its energy drift with a fixed anchor.

use solidpend::analysis;
use solidpend::model::diagnostics;
use solidpend::solvers::{self, Problem};
use solidpend::spec::{SolverId, SolverSpec, TimeGrid, Tolerances};

use crate::helpers::shipped;

/// max |theta_rk4 - theta_ref| over the moderate scenario's first 20 s at step `dt`.
fn rk4_theta_error(dt: f64) -> f64 {
    let sc = shipped("moderate");
    let problem = Problem {
        params: &sc.params,
        groups: &sc.groups,
        body: &sc.body,
        initial: [0.05, 0.05, 0.0, 0.0],
        grid: TimeGrid {
            sample_s: 0.1,
            n_intervals: 200,
        },
    };
    // Tighter than the shipped reference so its own error (~1e-13) stays far below RK4's.
    let reference = SolverSpec::Reference(Tolerances {
        rtol: 1e-13,
        atol: 1e-15,
    });
    let r = solvers::run(&reference, &problem).unwrap();
    let k = solvers::run(
        &SolverSpec::FixedStep {
            id: SolverId::Rk4,
            dt_s: dt,
        },
        &problem,
    )
    .unwrap();
    r.states
        .iter()
        .zip(&k.states)
        .map(|(a, b)| (a[0] - b[0]).abs())
        .fold(0.0, f64::max)
}

#[test]
fn rk4_observed_order_is_four_on_the_pendulum() {
    // dt from 0.02 to 0.005 s keeps RK4's error (3e-5 to 1e-7) far above the reference's
    // and in the asymptotic range (fast mode 15.6 rad/s: w_fast dt <= 0.31).
    let errors: Vec<f64> = [0.02, 0.01, 0.005]
        .iter()
        .map(|&dt| rk4_theta_error(dt))
        .collect();
    for pair in errors.windows(2) {
        let order = (pair[0] / pair[1]).log2();
        eprintln!(
            "RK4 pendulum: {:.3e} -> {:.3e}: observed order {order:.3}",
            pair[0], pair[1]
        );
        // 4 up to the next term of the error expansion; measured 4.08 and 4.03.
        assert!((order - 4.0).abs() < 0.15, "observed order {order}");
    }
}

#[test]
fn rk4_conserves_energy_with_a_fixed_anchor() {
    let prepared = analysis::prepare(shipped("fixed-anchor"), Some(&[SolverId::Rk4])).unwrap();
    let p = prepared.scenario.params;
    assert_eq!((p.a, p.b), (0.0, 0.0));
    assert_eq!(
        prepared.specs[1],
        SolverSpec::FixedStep {
            id: SolverId::Rk4,
            dt_s: 1e-3
        }
    );
    let outcome = analysis::execute(prepared, &mut |_| {}).unwrap();
    let rk4 = &outcome.compared[0].run.trajectory;
    assert_eq!(rk4.t.last().copied(), Some(60.0));
    let e0 = diagnostics::energy(&p, 0.0, &rk4.states[0]);
    let drift = rk4
        .t
        .iter()
        .zip(&rk4.states)
        .map(|(&t, x)| (diagnostics::energy(&p, t, x) - e0).abs())
        .fold(0.0, f64::max)
        / e0.abs();
    eprintln!("RK4 dt = 1e-3, fixed anchor: max relative energy drift over 60 s {drift:.3e}");
    // The brief's bound.
    assert!(drift < 1e-9, "drift {drift:e}");
}
