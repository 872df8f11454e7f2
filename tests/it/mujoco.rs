//! MuJoCo (`mujoco-rk4`, `mujoco-euler`; cargo feature `mujoco`) against the reference:
//! fourth- and first-order convergence, agreement on moderate, paper-h200, fixed-anchor and
//! whirling-string, energy conserved to round-off with a fixed anchor, the same trajectory as
//! solidpend's own rk4 at equal dt, and runs on parallel threads independent of each other
//! although MuJoCo's control hook is global to the process. Without the feature, a scenario
//! naming `mujoco` is refused with exit 2 and what to do.

#[cfg(feature = "mujoco")]
mod with_feature {
    use solidpend::model::diagnostics;
    use solidpend::solvers::Trajectory;
    use solidpend::spec::{EngineConfig, SolverId, SolverSpec, Tolerances};

    use crate::helpers::{runs, shipped};

    /// The reference at rtol 1e-14: at the default 1e-12 the reference is itself about 1e-12
    /// off over 20 s of moderate, more than mujoco-rk4's error at dt/4 (notes: 8.6e-13).
    const TIGHT: SolverSpec = SolverSpec::Reference(Tolerances {
        rtol: 1e-14,
        atol: 1e-16,
    });

    fn mujoco(id: SolverId, dt_s: f64) -> SolverSpec {
        let model = id.engine_model().expect("an engine id");
        SolverSpec::Engine(EngineConfig::new(model, dt_s, 1))
    }

    /// max over samples of |a[i] - b[i]| for state component `i` (0 theta, 1 phi, 2
    /// theta_dot, 3 phi_dot).
    fn max_diff(a: &Trajectory, b: &Trajectory, i: usize) -> f64 {
        a.states
            .iter()
            .zip(&b.states)
            .map(|(x, y)| (x[i] - y[i]).abs())
            .fold(0.0, f64::max)
    }

    fn orders(errors: &[f64]) -> Vec<f64> {
        errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
    }

    fn sci(v: &[f64]) -> String {
        v.iter()
            .map(|x| format!("{x:.3e}"))
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// Errors of `id` against the tight reference on `name` at dt, dt/2, dt/4, component `i`.
    fn errors(name: &str, id: SolverId, dt: f64, seconds: f64, i: usize) -> Vec<f64> {
        let sc = shipped(name);
        let specs: Vec<_> = std::iter::once(TIGHT)
            .chain([dt, dt / 2.0, dt / 4.0].map(|d| mujoco(id, d)))
            .collect();
        let t = runs(&sc, seconds, 0.05, &specs);
        t[1..].iter().map(|x| max_diff(&t[0], x, i)).collect()
    }

    /// mujoco-`id` at `dt` on the whole of scenario `name` (sampled as the scenario is), and
    /// the tight reference; (reference, engine).
    fn whole(name: &str, id: SolverId, dt: f64) -> (Trajectory, Trajectory) {
        let sc = shipped(name);
        let mut t = runs(
            &sc,
            sc.time.sample_s * sc.time.n_intervals as f64,
            sc.time.sample_s,
            &[TIGHT, mujoco(id, dt)],
        );
        let engine = t.pop().unwrap();
        (t.pop().unwrap(), engine)
    }

    #[test]
    fn mujoco_rk4_converges_at_fourth_order() {
        // moderate, first 20 s, theta at dt 1e-3, 5e-4, 2.5e-4. Measured 2.240e-10,
        // 1.399e-11, 8.615e-13 rad: orders 4.001, 4.021 (the second pulled up a little by the
        // reference's own ~1e-14 error, 1/60 of the dt/4 error). RK4's order is 4; the band
        // allows 0.2 either way, well inside what an order-2 or order-3 defect would give.
        let e = errors("moderate", SolverId::MujocoRk4, 1e-3, 20.0, 0);
        eprintln!(
            "mujoco-rk4 theta errors {}, orders {:.3?}",
            sci(&e),
            orders(&e)
        );
        for order in orders(&e) {
            assert!((3.8..4.2).contains(&order), "observed order {order}");
        }
        // 10x above the measured error at dt = 1e-3.
        assert!(e[0] < 2.2e-9, "{}", e[0]);
    }

    #[test]
    fn mujoco_euler_converges_at_first_order() {
        // Same runs with MuJoCo's semi-implicit Euler: measured 5.752e-5, 2.786e-5, 1.385e-5
        // rad, orders 1.046, 1.008.
        let e = errors("moderate", SolverId::MujocoEuler, 1e-3, 20.0, 0);
        eprintln!(
            "mujoco-euler theta errors {}, orders {:.3?}",
            sci(&e),
            orders(&e)
        );
        for order in orders(&e) {
            assert!((0.9..1.15).contains(&order), "observed order {order}");
        }
        assert!(e[0] < 5.8e-4, "{}", e[0]);
    }

    /// (scenario, dt, mujoco-rk4's bound on theta, on phi, rad); each bound 10x the max error
    /// measured over the scenario's whole duration.
    /// The last number is the bound on |tension - the exact model's tension at the reference's
    /// state|, N, also 10x the measured: the neutral layer's momentum balance, a central
    /// difference of the centre's velocity over 2 dt, is O(dt^2).
    const AGREEMENT: [(&str, f64, f64, f64, f64); 3] = [
        // Measured 6.497e-10, 3.135e-10 rad (solidpend's rk4 at the same dt: 6.47e-10,
        // 3.12e-10), 1.188e-4 N.
        ("moderate", 1e-3, 6.5e-9, 3.2e-9, 1.2e-3),
        // Measured 2.213e-13, 1.410e-14 rad: round-off on 90 s of a slow orbit; 1.132e-6 N
        // (of m g = 98 N).
        ("paper-h200", 1e-3, 2.3e-12, 1.5e-13, 1.2e-5),
        // Measured 1.169e-9, 2.040e-9 rad, 6.347e-4 N.
        ("fixed-anchor", 1e-3, 1.2e-8, 2.1e-8, 6.4e-3),
    ];

    #[test]
    fn mujoco_rk4_agrees_with_the_reference() {
        for (name, dt, theta_tol, phi_tol, tension_tol) in AGREEMENT {
            let (r, e) = whole(name, SolverId::MujocoRk4, dt);
            let (theta, phi) = (max_diff(&r, &e, 0), max_diff(&r, &e, 1));
            let tension = r
                .diagnostics
                .tension
                .as_ref()
                .unwrap()
                .iter()
                .zip(e.diagnostics.tension.as_ref().unwrap())
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            eprintln!("{name}: theta {theta:.3e}, phi {phi:.3e}, tension {tension:.3e} N");
            assert!(theta < theta_tol && phi < phi_tol, "{name}: {theta}, {phi}");
            assert!(tension < tension_tol, "{name}: tension off by {tension} N");
        }
    }

    /// max |E - E0| / |E0| over `t` by the model's energy of its states, and the same from
    /// the neutral layer's energy residual.
    fn energy_drift(p: &solidpend::model::Params, t: &Trajectory) -> (f64, f64) {
        let e0 = diagnostics::energy(p, 0.0, &t.states[0]);
        let of_states =
            t.t.iter()
                .zip(&t.states)
                .map(|(&tt, x)| (diagnostics::energy(p, tt, x) - e0).abs())
                .fold(0.0, f64::max);
        let residual = t
            .diagnostics
            .energy_residual
            .as_ref()
            .expect("the engine reports its energy residual")
            .iter()
            .fold(0.0_f64, |m, v| m.max(v.abs()));
        (of_states / e0.abs(), residual / e0.abs())
    }

    #[test]
    fn energy_is_conserved_with_a_fixed_anchor_to_rk4s_order() {
        // fixed-anchor (a = b = 0) over 60 s: RK4 is not symplectic, so its energy drifts by
        // its own truncation, at least O(dt^4). Measured relative drifts 1.893e-11 at dt 1e-3
        // and 6.543e-13 at 5e-4 (28.9x: faster than dt^4 over these 60 s, so the test asks
        // only for RK4's 16x); the residual the engine reports (from the body's velocities)
        // is the model's energy of the sampled states to the last bit.
        let sc = shipped("fixed-anchor");
        let t = runs(
            &sc,
            60.0,
            0.05,
            &[
                mujoco(SolverId::MujocoRk4, 1e-3),
                mujoco(SolverId::MujocoRk4, 5e-4),
            ],
        );
        let drifts: Vec<(f64, f64)> = t.iter().map(|x| energy_drift(&sc.params, x)).collect();
        eprintln!("fixed-anchor relative energy drift (states, residual): {drifts:?}");
        assert!(drifts[0].0 > 16.0 * drifts[1].0, "{drifts:?}");
        // 10x the measured drift at dt = 1e-3.
        assert!(drifts[0].0 < 1.9e-10 && drifts[0].1 < 1.9e-10, "{drifts:?}");
        for (states, residual) in drifts {
            assert!(
                (states - residual).abs() < 0.01 * states,
                "{states} vs {residual}"
            );
        }
    }

    #[test]
    fn whirling_string_angles_stay_continuous() {
        let (r, e) = whole("whirling-string", SolverId::MujocoRk4, 1e-4);
        let turns = (e.states.last().unwrap()[0] - e.states[0][0]) / std::f64::consts::TAU;
        let (theta, phi) = (max_diff(&r, &e, 0), max_diff(&r, &e, 1));
        eprintln!("whirling-string: {turns:.2} turns, theta {theta:.3e}, phi {phi:.3e}");
        // The scenario's 12.7 turns in 2 s, counted whole (a wrapped angle would jump by 2 pi
        // and give errors of order 6 rad).
        assert!((12.5..13.0).contains(&turns), "{turns} turns");
        // Measured 8.445e-6, 4.021e-6 rad at dt = 1e-4 (solidpend's rk4 at 1e-5: 8.5e-10);
        // bounds 10x.
        assert!(theta < 8.5e-5 && phi < 4.1e-5, "{theta}, {phi}");
    }

    #[test]
    fn mujoco_rk4_is_solidpends_rk4_at_equal_dt() {
        let sc = shipped("moderate");
        let t = runs(
            &sc,
            20.0,
            0.05,
            &[
                SolverSpec::FixedStep {
                    id: SolverId::Rk4,
                    dt_s: 1e-3,
                },
                mujoco(SolverId::MujocoRk4, 1e-3),
            ],
        );
        let d: Vec<f64> = (0..4).map(|i| max_diff(&t[0], &t[1], i)).collect();
        eprintln!("mujoco-rk4 vs rk4 at dt 1e-3: {}", sci(&d));
        // The same classical RK4 on the same equations, one in reduced coordinates of
        // MuJoCo's making: measured 2.900e-15, 2.394e-15 rad and 2.175e-14, 1.205e-14 rad/s
        // over 20 s, 1e5 times below either's error against the reference; bounds 10x.
        assert!(d[0] < 3e-14 && d[1] < 3e-14, "{d:?}");
        assert!(d[2] < 2.2e-13 && d[3] < 2.2e-13, "{d:?}");
    }

    #[test]
    fn runs_on_parallel_threads_are_independent() {
        let cases = [
            ("moderate", SolverId::MujocoRk4),
            ("fixed-anchor", SolverId::MujocoEuler),
            ("paper-h200", SolverId::MujocoRk4),
        ];
        let run = |(name, id): (&str, SolverId)| {
            runs(&shipped(name), 10.0, 0.05, &[mujoco(id, 1e-3)]).remove(0)
        };
        let sequential: Vec<_> = cases.map(run).into();
        let parallel: Vec<_> = std::thread::scope(|s| {
            let handles = cases.map(|c| s.spawn(move || run(c)));
            handles.map(|h| h.join().unwrap()).into()
        });
        for ((a, b), (name, _)) in sequential.iter().zip(&parallel).zip(cases) {
            assert_eq!(a.states, b.states, "{name}");
        }
    }
}

#[cfg(not(feature = "mujoco"))]
#[test]
fn without_the_feature_a_mujoco_scenario_is_refused_with_what_to_do() {
    // The default build has no MuJoCo: naming it must stop before any work, with exit code 2
    // and the two commands that give a build with it.
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("case.toml");
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/moderate.toml"
    ))
    .unwrap()
    .replace(
        "[solvers]\n",
        "[solvers]\nmujoco = { dt = 1e-3, integrators = [\"rk4\", \"euler\"] }\n",
    );
    std::fs::write(&file, text).unwrap();
    let out = dir.path().join("out");
    let assert = assert_cmd::Command::cargo_bin("solidpend")
        .unwrap()
        .arg("run")
        .arg(&file)
        .arg("--out")
        .arg(&out)
        .assert()
        .code(2);
    let stderr = String::from_utf8_lossy(&assert.get_output().stderr).into_owned();
    for needle in [
        "mujoco",
        "deploy/mujoco/fetch.sh",
        "cargo run --release --features mujoco",
    ] {
        assert!(stderr.contains(needle), "no `{needle}` in:\n{stderr}");
    }
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(!out.exists(), "output written despite the refusal");
}
