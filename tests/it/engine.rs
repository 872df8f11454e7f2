//! The rapier2d engine against the reference: first-order convergence of each string
//! formulation, the f32 error floor, the distance joint's second-order drift and the
//! multibody's exact length, energy with a fixed anchor, the rope going slack when the exact
//! model's tension turns negative, rapier's own mass properties for a shape, rates read at the
//! same instant as the angles, the engine's own tension, and whole turns counted.

use solidpend::analysis;
use solidpend::analysis::metrics;
use solidpend::model::diagnostics;
use solidpend::scenario::Scenario;
use solidpend::solvers::Trajectory;
use solidpend::spec::{
    EngineConfig, Precision, Quantity, SolverId, SolverSpec, StringModel, Tolerances,
};

use crate::helpers::{runs, shipped};

const REFERENCE: SolverSpec = SolverSpec::Reference(Tolerances {
    rtol: 1e-12,
    atol: 1e-14,
});

fn engine(dt_s: f64, string: StringModel, precision: Precision) -> SolverSpec {
    SolverSpec::Engine(EngineConfig::rapier(string, precision, dt_s, 4))
}

/// max over samples of the larger of |theta| and |phi| errors.
fn angle_error(reference: &Trajectory, other: &Trajectory) -> f64 {
    metrics::against(
        &reference.states,
        &other.states,
        &metrics::amplitudes(&reference.states),
    )
    .angle_error()
}

fn max_abs_drift(t: &Trajectory) -> f64 {
    let drift = t
        .diagnostics
        .drift
        .as_ref()
        .expect("the engine reports its drift");
    drift.iter().fold(0.0_f64, |m, v| m.max(v.abs()))
}

const STRINGS: [StringModel; 3] = [
    StringModel::Distance,
    StringModel::Rope,
    StringModel::Multibody,
];

fn sci(v: &[f64]) -> String {
    v.iter()
        .map(|x| format!("{x:.3e}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Observed orders between successive halvings of dt.
fn orders(errors: &[f64]) -> Vec<f64> {
    errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

#[test]
fn slow_every_formulation_converges_at_first_order() {
    // moderate.toml over 60 s at dt = 4e-3, 2e-3, 1e-3 with 4 substeps (sampled every 0.04 s,
    // a multiple of each dt). Measured orders: distance 1.14, 1.07; rope 0.99, 1.00;
    // multibody 1.01, 1.01 (docs/engine.md: order 1).
    let sc = shipped("moderate");
    for string in STRINGS {
        let specs: Vec<_> = std::iter::once(REFERENCE)
            .chain([4e-3, 2e-3, 1e-3].map(|dt| engine(dt, string, Precision::F64)))
            .collect();
        let t = runs(&sc, 60.0, 0.04, &specs);
        let errors: Vec<f64> = t[1..].iter().map(|x| angle_error(&t[0], x)).collect();
        eprintln!(
            "{string:?}: max angle errors {}, orders {:.3?}",
            sci(&errors),
            orders(&errors)
        );
        for order in orders(&errors) {
            assert!(
                (0.85..1.25).contains(&order),
                "{string:?}: observed order {order}"
            );
        }
        // At dt = 1e-3 the measured errors are 1.52e-5 (distance; docs/engine.md: 1.5e-5),
        // 1.73e-4 (rope), 8.0e-5 (multibody) rad; the bounds are 2x those.
        let bound = match string {
            StringModel::Distance => 3e-5,
            StringModel::Rope => 3.5e-4,
            StringModel::Multibody => 1.6e-4,
        };
        assert!(
            errors[2] < bound,
            "{string:?} at dt = 1e-3: {} rad",
            errors[2]
        );
    }
}

#[test]
fn slow_distance_drift_is_second_order_and_multibody_drift_is_zero() {
    let sc = shipped("moderate");
    let dts = [4e-3, 2e-3, 1e-3];
    let distance = runs(
        &sc,
        60.0,
        0.04,
        &dts.map(|dt| engine(dt, StringModel::Distance, Precision::F64)),
    );
    let drift: Vec<f64> = distance.iter().map(max_abs_drift).collect();
    eprintln!(
        "distance drift {}, orders {:.3?}",
        sci(&drift),
        orders(&drift)
    );
    // Measured 5.85e-7, 1.46e-7, 3.66e-8 m: orders 2.00 and 2.00.
    for order in orders(&drift) {
        assert!((order - 2.0).abs() < 0.1, "drift order {order}");
    }
    let multibody = runs(
        &sc,
        60.0,
        0.04,
        &[engine(1e-3, StringModel::Multibody, Precision::F64)],
    );
    // Reduced coordinates hold the length by construction; what is left is rounding of l.
    assert!(max_abs_drift(&multibody[0]) < 1e-14);
}

#[test]
fn slow_f32_stops_improving_below_a_millisecond() {
    // Distance joint on moderate.toml: f64 keeps halving its error with dt, while f32 reaches
    // its floor near dt = 1e-3 and then gets worse (measured: f32 3.5e-5, 1.9e-5, 3.6e-5,
    // 6.5e-5 rad at dt = 2e-3 .. 2.5e-4; f64 3.2e-5, 1.5e-5, 7.4e-6, 3.7e-6).
    let sc = shipped("moderate");
    let dts = [2e-3, 1e-3, 5e-4, 2.5e-4];
    let specs: Vec<_> = std::iter::once(REFERENCE)
        .chain(dts.iter().flat_map(|&dt| {
            [Precision::F32, Precision::F64].map(|p| engine(dt, StringModel::Distance, p))
        }))
        .collect();
    let t = runs(&sc, 60.0, 0.04, &specs);
    let e: Vec<f64> = t[1..].iter().map(|x| angle_error(&t[0], x)).collect();
    let (f32e, f64e): (Vec<f64>, Vec<f64>) = (
        e.iter().step_by(2).copied().collect(),
        e.iter().skip(1).step_by(2).copied().collect(),
    );
    eprintln!("f32 {}\nf64 {}", sci(&f32e), sci(&f64e));
    for w in f64e.windows(2) {
        assert!(w[0] / w[1] > 1.7, "f64 stopped improving: {f64e:?}");
    }
    // Above 1e-3 both precisions improve alike; below it f32 does not improve at all.
    assert!(f32e[0] / f32e[1] > 1.5, "{f32e:?}");
    assert!(
        f32e[2] >= f32e[1] && f32e[3] >= f32e[1],
        "f32 kept improving below 1e-3: {f32e:?}"
    );
    // The floor sits well above what f64 reaches at the same step.
    assert!(f32e[3] > 10.0 * f64e[3]);
}

#[test]
fn slow_energy_with_a_fixed_anchor_converges_at_each_formulations_order() {
    // With a = b = 0 the energy is conserved; the engine's energy error must shrink in
    // proportion to dt. Measured relative drifts over 60 s at dt = 2e-3, 1e-3, 5e-4: distance
    // 8.4e-5, 4.2e-5, 2.1e-5; rope 9.7e-3, 5.6e-3, 3.0e-3; multibody 7.8e-4, 3.9e-4, 2.0e-4.
    let sc = shipped("fixed-anchor");
    let p = sc.params;
    for string in STRINGS {
        let t = runs(
            &sc,
            60.0,
            0.04,
            &[2e-3, 1e-3, 5e-4].map(|dt| engine(dt, string, Precision::F64)),
        );
        let drifts: Vec<f64> = t
            .iter()
            .map(|tr| {
                let e0 = diagnostics::energy(&p, 0.0, &tr.states[0]);
                tr.t.iter()
                    .zip(&tr.states)
                    .map(|(&tt, x)| (diagnostics::energy(&p, tt, x) - e0).abs())
                    .fold(0.0, f64::max)
                    / e0.abs()
            })
            .collect();
        eprintln!(
            "{string:?}: relative energy drift {}, orders {:.3?}",
            sci(&drifts),
            orders(&drifts)
        );
        // Measured: the distance joint's energy error is second order (5.68e-6, 1.38e-6,
        // 3.41e-7: orders 2.04, 2.02) now that its rates are read at the sample instant (read
        // from the lagging velocities it looked first order, 8.4e-5 to 2.1e-5); the multibody
        // (0.98, 0.99) and the rope (0.78, 0.88) are first order.
        let expected = match string {
            StringModel::Distance => 1.8..2.3,
            _ => 0.7..1.2,
        };
        for order in orders(&drifts) {
            assert!(
                expected.contains(&order),
                "{string:?}: energy error order {order}"
            );
        }
    }
}

/// The first sample time at which the rope carried no force.
fn first_slack(t: &Trajectory) -> Option<f64> {
    let slack = t.diagnostics.slack.as_ref()?;
    slack.iter().position(|&s| s).map(|k| t.t[k])
}

#[test]
fn the_rope_goes_slack_when_the_model_tension_turns_negative() {
    // slack-string.toml: b w^2 = 16.9 m/s^2 > g, so near the top of the anchor's path the
    // exact model's tension goes negative; rapier's rope (1 substep, see the scenario) must
    // slacken at the same time, while distance and rope agree as long as the string is taut.
    let prepared = analysis::prepare(shipped("slack-string"), None).unwrap();
    let kept = analysis::Collect::default();
    let outcome = analysis::execute(prepared, &|_| {}, &kept).unwrap();
    let by_id = |id: SolverId| kept.trajectory(id.as_str()).unwrap();
    let (distance, rope) = (by_id(SolverId::RapierDistance), by_id(SolverId::RapierRope));
    let t_model = outcome
        .reference
        .diagnostics
        .first_slack_s
        .expect("the model predicts slack");
    let t_rope = first_slack(&rope).expect("the rope slackens");
    let dt = 1e-3;
    eprintln!("model tension < 0 first at {t_model} s, rope slack first at {t_rope} s");
    // Measured: 0.172 s and 0.173 s, one engine step apart.
    assert!((t_rope - t_model).abs() <= 3.0 * dt + 1e-12);

    let gap = |from: f64, to: f64| {
        distance
            .t
            .iter()
            .zip(distance.states.iter().zip(&rope.states))
            .filter(|(t, _)| (from..to).contains(*t))
            .map(|(_, (a, b))| (a[0] - b[0]).abs())
            .fold(0.0, f64::max)
    };
    let taut = gap(0.0, t_model);
    let after = gap(t_model, 2.0);
    eprintln!("max |theta_rope - theta_distance|: {taut:.3e} while taut, {after:.3e} after");
    // While taut they differ by their own first-order errors (measured 3.6e-5 rad at one
    // substep); once the string slackens the rope's motion is another one (measured 0.84 rad).
    assert!(taut < 1e-4, "{taut}");
    assert!(after > 100.0 * taut, "{after}");
}

#[test]
fn a_shape_body_moves_like_its_mass_properties() {
    // plate-shape.toml's plate is a collider whose mass properties rapier computes itself; the
    // same run with parry2d's m, J and h given directly must agree to rounding, so rapier's mass
    // computation and the model's agree.
    // A triangle hung from a vertex is also checked: its collider must be rotated and offset so
    // that C lies straight below O2 at phi = 0.
    let triangle = Scenario::parse(
        &std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/scenarios/plate-shape.toml"
        ))
        .unwrap()
        .replace("kind = \"cuboid\"", "kind = \"polygon\"")
        .replace(
            "half_extents = [0.1, 0.5]   # m",
            "points = [[0.0, 0.0], [0.6, 0.1], [0.2, 0.5]]",
        )
        .replace("attach = [0.0, 0.5]", "attach = [0.6, 0.1]"),
        "triangle.toml",
        Some("triangle"),
    )
    .unwrap();
    for shape in [shipped("plate-shape"), triangle] {
        let mut direct = shape.clone();
        direct.body = solidpend::spec::Body::MassProperties;
        let spec = [engine(1e-3, StringModel::Distance, Precision::F64)];
        let a = &runs(&shape, 10.0, 0.05, &spec)[0];
        let b = &runs(&direct, 10.0, 0.05, &spec)[0];
        let diff = angle_error(a, b);
        eprintln!(
            "{}: shape collider vs mass properties: {diff:.3e} rad",
            shape.name
        );
        // Measured 0 (plate) and below 1e-12 rad (triangle): the same numbers, summed in
        // another order. A misplaced or missing collider gives O(1) differences.
        assert!(diff < 1e-9, "{diff}");
    }
}

#[test]
fn the_engine_reads_back_its_initial_state() {
    // The first sample is read before any step, when rapier has not yet computed the body's
    // mass properties: the state must still come back as given, rates included (paper-h200's
    // orbit has phi_dot = -1.4e-3 rad/s and h = 200 m, so a wrong C shows as 0.29 rad/s).
    let sc = shipped("paper-h200");
    for string in STRINGS {
        for precision in [Precision::F64, Precision::F32] {
            let t = &runs(&sc, 1.0, 0.05, &[engine(1e-3, string, precision)])[0];
            let x0 = solidpend::periodic::find(&sc.params, &sc.groups)
                .unwrap()
                .initial;
            let tol = match precision {
                // Rounding of 200 m positions and rates: 1e-12 in f64, 1e-4 relative in f32.
                Precision::F64 => 1e-12,
                Precision::F32 => 1e-6,
            };
            for i in 0..4 {
                assert!(
                    (t.states[0][i] - x0[i]).abs() < tol,
                    "{string:?} {precision:?}: {:?} vs {x0:?}",
                    t.states[0]
                );
            }
        }
    }
}

/// The shipped scenario `name` analysed with every solver it configures, without its
/// convergence study (these tests look at single runs; `convergence.rs` tests the studies).
fn analysed(name: &str) -> analysis::Analysis {
    let sc = shipped(name).with_convergence(None, "test").unwrap();
    analysis::execute(
        analysis::prepare(sc, None).unwrap(),
        &|_| {},
        &analysis::Nowhere,
    )
    .unwrap()
}

fn engine_ids() -> impl Iterator<Item = SolverId> {
    SolverId::all().filter(|id| matches!(id.kind(), solidpend::spec::SolverKind::Engine(_)))
}

#[test]
fn engine_rates_are_read_at_the_same_instant_as_its_angles() {
    // The rates are the central difference of the step-unwrapped angles around each sample, so
    // their error follows the angles' error at the fastest mode's frequency: rate error
    // <= angle error x omega_fast. Measured ratios (max over theta/phi of each): paper-h200
    // 0.216 (distance, rope), 0.540 (multibody); moderate 0.288, 0.286, 0.148. Read from the
    // raw velocities the ratio was 227 on paper-h200 (theta_dot 3.10e-5 rad/s).
    for name in ["paper-h200", "moderate"] {
        let a = analysed(name);
        let omega_fast = a.scenario.groups.nu_fast * a.scenario.params.omega;
        // f64 engines only: in an f32-class engine (rapier -f32, Box2D) the angles carry
        // rounding noise, which the central difference divides by 2 dt (docs/box2d.md).
        let f64_engines = engine_ids().filter(|id| {
            id.engine_model()
                .is_some_and(|m| m.precision == Precision::F64)
        });
        for id in f64_engines {
            let Some(c) = a.find(id) else { continue };
            let e = &c.error;
            let angle = e
                .get(Quantity::Theta)
                .max_abs
                .max(e.get(Quantity::Phi).max_abs);
            let rate = e
                .get(Quantity::ThetaDot)
                .max_abs
                .max(e.get(Quantity::PhiDot).max_abs);
            eprintln!(
                "{name} {id}: angle error {angle:.3e} rad, rate error {rate:.3e} rad/s, \
                 angle x omega_fast {:.3e}",
                angle * omega_fast
            );
            assert!(rate <= angle * omega_fast, "{name} {id}");
        }
    }
    // The bound at the default settings (measured 2.96e-8 rad/s).
    let a = analysed("paper-h200");
    let e = a.find(SolverId::RapierDistance).unwrap().error;
    assert!(e.get(Quantity::ThetaDot).max_abs <= 1e-6);
}

#[test]
fn the_engine_tension_is_the_models_while_the_string_is_taut() {
    // The engine's own tension, from its joint's impulse over the steps around each sample,
    // against the exact model's tension at the reference's state. Measured max |difference|:
    // paper-h200 6.9e-4 N of a 100 N tension (distance and rope), moderate 1.5e-3 N (distance)
    // and 2.5e-3 N (rope) of 22.6 N. The bounds are 3x those. rapier's own written-back
    // impulse (the last substep's) missed the anchor's acceleration: 1.96 N off on paper-h200.
    for (name, bound) in [("paper-h200", 2e-3), ("moderate", 8e-3)] {
        let sc = shipped(name).with_convergence(None, "test").unwrap();
        let kept = analysis::Collect::default();
        analysis::execute(analysis::prepare(sc, None).unwrap(), &|_| {}, &kept).unwrap();
        let reference = kept.trajectory("reference").unwrap();
        let model = reference.diagnostics.tension.as_ref().unwrap();
        for id in [SolverId::RapierDistance, SolverId::RapierRope] {
            let t = &kept.trajectory(id.as_str()).unwrap();
            let engine = t
                .diagnostics
                .tension
                .as_ref()
                .expect("the engine writes its tension");
            let worst = engine
                .iter()
                .zip(model)
                .fold(0.0_f64, |m, (e, r)| m.max((e - r).abs()));
            eprintln!("{name} {id}: max |T_engine - T_model| = {worst:.3e} N");
            assert!(worst <= bound, "{name} {id}: {worst:e}");
        }
        // The multibody has no joint impulse to read.
        let mb = kept.trajectory("rapier-multibody").unwrap();
        assert!(mb.diagnostics.tension.is_none());
    }
}

#[test]
fn the_engine_tension_at_rest_is_m_g() {
    // A fixed anchor and a body at rest: T = m g exactly, at any number of substeps (the
    // momentum balance over a step cannot depend on how the step is divided).
    let mut sc = shipped("fixed-anchor");
    sc.initial = solidpend::scenario::Initial::State { state: [0.0; 4] };
    for substeps in [1, 4, 16] {
        for string in [StringModel::Distance, StringModel::Rope] {
            let spec =
                SolverSpec::Engine(EngineConfig::rapier(string, Precision::F64, 1e-3, substeps));
            let t = &runs(&sc, 1.0, 0.05, &[spec])[0];
            let mg = sc.params.m * sc.params.g;
            for v in t.diagnostics.tension.as_ref().unwrap() {
                // Measured: m g to 1e-15 relative at every sample but one start-up sample of
                // the distance joint at one substep, 1.0e-6 relative (its stiff motor settling
                // in the first steps).
                assert!(
                    (v - mg).abs() <= 2e-6 * mg,
                    "{string} x{substeps}: {v} vs {mg}"
                );
            }
        }
    }
}

#[test]
fn engine_angles_count_whole_turns_of_a_whirling_string() {
    // whirling-string.toml turns the string 12.7 times in 2 s. Unwrapped step by step, the
    // engine's angles stay with the reference's through every turn: measured max errors
    // 1.85e-3 (distance), 2.45e-2 (rope), 1.14e-3 rad (multibody); the bound is a tenth of a
    // radian, where a counting error would be 2 pi.
    let a = analysed("whirling-string");
    let turns = a.amplitudes[0] / std::f64::consts::TAU;
    assert!(turns > 12.0, "the string whirls {turns} turns");
    for id in [
        SolverId::RapierDistance,
        SolverId::RapierRope,
        SolverId::RapierMultibody,
    ] {
        let e = a.find(id).unwrap().error;
        let angle = e
            .get(Quantity::Theta)
            .max_abs
            .max(e.get(Quantity::Phi).max_abs);
        eprintln!("whirling-string {id}: max angle error {angle:.3e} rad over {turns:.1} turns");
        assert!(angle < 0.1, "{id}: {angle}");
    }
}

#[test]
fn a_rope_with_substeps_near_zero_tension_is_warned_about() {
    // slack-string.toml runs one substep, so its rope lets go on time and no warning is due;
    // at 4 substeps the rope lets go 11 ms early (docs/engine.md) and the report must say so.
    // paper-h200's rope runs 4 substeps, but its tension never falls below 96 N of m g = 98 N.
    let codes =
        |a: &analysis::Analysis| -> Vec<&str> { a.warnings.iter().map(|w| w.code).collect() };
    let one = analysed("slack-string");
    assert!(!codes(&one).contains(&"rope-substeps"));
    let mut sc = shipped("slack-string");
    for s in &mut sc.solvers {
        if let SolverSpec::Engine(c) = s {
            c.substeps = 4;
        }
    }
    let four = analysis::execute(
        analysis::prepare(sc, None).unwrap(),
        &|_| {},
        &analysis::Nowhere,
    )
    .unwrap();
    assert!(
        codes(&four).contains(&"rope-substeps"),
        "{:?}",
        codes(&four)
    );
    // The model's slack is warned about from the model's tension, not from the engine's.
    assert!(
        four.warnings
            .iter()
            .filter(|w| w.code == "string-slack")
            .all(|w| !w.message.starts_with("rapier"))
    );
    assert!(!codes(&analysed("paper-h200")).contains(&"rope-substeps"));
}
