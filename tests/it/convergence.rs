//! RK4 on the exact equations against the reference: its observed order of convergence on a
//! forced, non-resonant case, and its energy drift with a fixed anchor. Then the convergence
//! study inside the analysis: each finding on the cases that show it, and the extrapolation
//! removing the engine's discretisation error.

use solidpend::analysis::convergence::{self, Convergence, Finding};
use solidpend::analysis::{self, metrics};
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
    let kept = analysis::Collect::default();
    analysis::execute(prepared, &|_| {}, &kept).unwrap();
    let rk4 = kept.trajectory("rk4").unwrap();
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

/// The shipped scenario `name` analysed with a convergence study of `levels` levels.
fn studied(name: &str, levels: u32) -> analysis::Analysis {
    let sc = shipped(name)
        .with_convergence(Some(i64::from(levels)), "test")
        .unwrap();
    analysis::execute(
        analysis::prepare(sc, None).unwrap(),
        &|_| {},
        &analysis::Nowhere,
    )
    .unwrap()
}

fn finding(a: &analysis::Analysis, id: SolverId) -> &Convergence {
    a.find(id)
        .and_then(|c| c.convergence.as_ref())
        .unwrap_or_else(|| panic!("{id} has no convergence study"))
}

#[test]
fn extrapolation_removes_the_engines_discretisation_error_on_the_fast_mode() {
    // fast-mode.toml excites the fast mode: rapier-distance at dt 1e-3 s (4 substeps) is
    // 1.51e-3 rad off, 100 times its error on moderate. Its levels converge at order 0.98 and
    // the extrapolation is 4.86e-6 rad off: 311x smaller. The bar is 10x.
    let a = studied("fast-mode", 3);
    let c = finding(&a, SolverId::RapierDistance);
    let base = c.levels[0].error;
    let extrapolated = c.extrapolated.as_ref().unwrap().error;
    eprintln!("fast-mode rapier-distance: base {base:.3e}, extrapolated {extrapolated:.3e}");
    assert!(extrapolated * 10.0 <= base, "{base:e} vs {extrapolated:e}");
    assert!(matches!(c.finding, Finding::ToExact { order } if (order - 1.0).abs() < 0.1));
    // The rope there is pre-asymptotic at these levels (orders 0.27, 0.76; with five levels
    // 0.88 and 0.95, and the extrapolation then takes its error from 0.031 to 0.006 rad).
    assert_eq!(
        finding(&a, SolverId::RapierRope).finding,
        Finding::PreAsymptotic
    );
}

#[test]
fn slow_the_findings_name_what_each_solver_converges_to() {
    // paper-h200 with dt, dt/2, dt/4, measured:
    // - rk4 1.54e-15 to 3.91e-16 rad at every level, within the reference's resolution
    //   (4.8e-14: its self-difference at 100x tighter tolerances, times 2);
    // - paper-ode 2.64e-2 rad at every level while its levels agree to 6.4e-14: settled in dt,
    //   on something else (the paper's ODE);
    // - rapier-distance order 2.00, extrapolated 1.14e-12 rad; rapier-multibody order 1.00,
    //   extrapolated 3.46e-10 rad: both converge to the exact equations.
    let a = studied("paper-h200", 3);
    assert_eq!(
        finding(&a, SolverId::Rk4).finding,
        Finding::WithinResolution
    );
    assert_eq!(
        finding(&a, SolverId::PaperOde).finding,
        Finding::ToSomethingElse { order: None }
    );
    for (id, expected) in [
        (SolverId::RapierDistance, 2.0),
        (SolverId::RapierMultibody, 1.0),
    ] {
        let c = finding(&a, id);
        assert!(
            matches!(c.finding, Finding::ToExact { order } if (order - expected).abs() < 0.1),
            "{id}: {:?}",
            c.finding
        );
    }
    // f32 beside f64 (paper-h50): the f32 levels' differences do not shrink (3.43e-5, 4.60e-5
    // for the distance joint), the precision floor of a 100 m rod.
    let a = studied("paper-h50", 3);
    for id in [
        SolverId::RapierDistanceF32,
        SolverId::RapierRopeF32,
        SolverId::RapierMultibodyF32,
    ] {
        assert_eq!(finding(&a, id).finding, Finding::NoConvergence, "{id}");
    }
    // The rope once slack (slack-string.toml, one substep): it converges at order 0.99, to the
    // slack string's motion, 5.8 rad from the taut-string model.
    let a = studied("slack-string", 3);
    let rope = finding(&a, SolverId::RapierRope);
    assert!(
        matches!(rope.finding, Finding::ToSomethingElse { order: Some(p) } if (p - 1.0).abs() < 0.1),
        "{:?}",
        rope.finding
    );
}

#[test]
fn an_engine_with_the_wrong_body_is_found_to_converge_to_something_else() {
    // A test-only disagreement: the engine is given moderate.toml's body with J 10% larger
    // than the reference's. Its levels converge, but to the other body's motion: measured
    // 1.0870e-2, 1.0870e-2, 1.0869e-2 rad at dt 1e-3 to 2.5e-4 s, while the levels differ from
    // each other by 7e-7 and 4e-7 rad: settled in dt, far from the exact equations.
    let sc = shipped("moderate");
    let grid = TimeGrid {
        sample_s: 0.05,
        n_intervals: 400,
    };
    fn problem<'a>(
        p: &'a solidpend::model::Params,
        g: &'a solidpend::model::Groups,
        sc: &'a solidpend::scenario::Scenario,
        grid: TimeGrid,
    ) -> Problem<'a> {
        Problem {
            params: p,
            groups: g,
            body: &sc.body,
            initial: [0.05, 0.05, 0.0, 0.0],
            grid,
        }
    }
    let right = problem(&sc.params, &sc.groups, &sc, grid);
    let reference = solvers::run(&sc.solvers[0], &right).unwrap();
    let amplitudes = metrics::amplitudes(&reference.states);
    let wrong_params = solidpend::model::Params {
        j: 1.1 * sc.params.j,
        ..sc.params
    };
    let wrong_groups = solidpend::model::Groups::new(&wrong_params);
    let wrong = problem(&wrong_params, &wrong_groups, &sc, grid);
    let spec = sc.find_solver(SolverId::RapierDistance).unwrap().clone();
    let yardstick = convergence::yardstick(&right, &sc.solvers[0], &reference.states).unwrap();
    let c = convergence::study_levels(&wrong, &reference.states, &amplitudes, yardstick, &spec, 3)
        .unwrap();
    eprintln!(
        "wrong body: levels {:?}, differences {:?}, finding {:?}",
        c.levels.iter().map(|l| l.error).collect::<Vec<_>>(),
        c.differences,
        c.finding
    );
    assert!(
        matches!(c.finding, Finding::ToSomethingElse { .. }),
        "{:?}",
        c.finding
    );
    // The same engine with the right body converges to the exact equations.
    let c = convergence::study_levels(&right, &reference.states, &amplitudes, yardstick, &spec, 3)
        .unwrap();
    assert!(
        matches!(c.finding, Finding::ToExact { .. }),
        "{:?}",
        c.finding
    );
}
