//! The Box2D v3 engine (`box2d-distance`, `box2d-rope`) against the reference: agreement down
//! to its f32 floor, that floor stopping convergence as dt halves, whole turns counted on a
//! whirling string, the rope letting go when the model's tension turns negative, energy with a
//! fixed anchor, Box2D's own mass properties for a shape, and runs on parallel threads equal
//! to sequential ones bit for bit (each run owns its world). Every bound is set from a
//! measured value (stated beside it) by the suite's rule: about 10x the measured error for an
//! agreement, below the quantity's amplitude; a band around a measured ratio.

use solidpend::solvers::Trajectory;
use solidpend::spec::{
    EngineConfig, EngineModel, EngineName, Integrator, Precision, SolverSpec, StringModel,
    Tolerances,
};

use crate::helpers::{runs, shipped};

const REFERENCE: SolverSpec = SolverSpec::Reference(Tolerances {
    rtol: 1e-12,
    atol: 1e-14,
});

const STRINGS: [StringModel; 2] = [StringModel::Distance, StringModel::Rope];

fn box2d(string: StringModel, dt_s: f64, substeps: usize) -> SolverSpec {
    let model = EngineModel {
        engine: EngineName::Box2d,
        string,
        precision: Precision::F32,
        integrator: Integrator::Euler,
    };
    SolverSpec::Engine(EngineConfig::new(model, dt_s, substeps))
}

/// max over samples of |theta| and |phi| errors, rad.
fn errors(reference: &Trajectory, other: &Trajectory) -> [f64; 2] {
    std::array::from_fn(|q| {
        reference
            .states
            .iter()
            .zip(&other.states)
            .fold(0.0_f64, |m, (a, b)| m.max((a[q] - b[q]).abs()))
    })
}

#[test]
fn box2d_agrees_with_the_reference_down_to_its_f32_floor() {
    // dt 1e-3 s, 4 substeps, sampled every 0.05 s. Measured max |error| (theta, phi), rad:
    // moderate distance 1.94e-5, 1.69e-5, rope 1.77e-5, 1.60e-5 (60 s); paper-h200 distance
    // 9.05e-6, 5.34e-8, rope 5.11e-6, 5.37e-8 (90 s). Bounds 10x the larger string's, below the amplitudes
    // (moderate 0.32 and 0.34 rad; paper-h200 4.8e-3 and 2.1e-3 rad).
    for (name, seconds, bound) in [
        ("moderate", 60.0, [2e-4, 2e-4]),
        ("paper-h200", 90.0, [1e-4, 6e-7]),
    ] {
        let sc = shipped(name);
        let specs = [
            REFERENCE,
            box2d(StringModel::Distance, 1e-3, 4),
            box2d(StringModel::Rope, 1e-3, 4),
        ];
        let t = runs(&sc, seconds, 0.05, &specs);
        for (string, run) in STRINGS.iter().zip(&t[1..]) {
            let e = errors(&t[0], run);
            eprintln!(
                "{name} box2d-{string}: theta {:.3e}, phi {:.3e} rad",
                e[0], e[1]
            );
            assert!(e[0] < bound[0] && e[1] < bound[1], "{name} {string}: {e:?}");
        }
    }
}

#[test]
fn the_f32_floor_stops_convergence_below_a_millisecond() {
    // moderate.toml, distance joint, 60 s at dt = 1e-3, 5e-4, 2.5e-4 (4 substeps). A
    // first-order method would halve its error with dt (ratio 2 per halving, 4 over both);
    // Box2D's f32 velocities and rotations stop it: measured theta errors 1.94e-5, 1.38e-5,
    // 2.70e-5 rad, ratios 1.41 and 0.51 (0.72 over both). The value is deterministic (one
    // thread, the same bits every run); the bands fail if it starts converging (a ratio near
    // 2) or the floor rises steeply.
    let sc = shipped("moderate");
    let specs: Vec<_> = std::iter::once(REFERENCE)
        .chain([1e-3, 5e-4, 2.5e-4].map(|dt| box2d(StringModel::Distance, dt, 4)))
        .collect();
    let t = runs(&sc, 60.0, 0.05, &specs);
    let theta: Vec<f64> = t[1..].iter().map(|x| errors(&t[0], x)[0]).collect();
    let ratios: Vec<f64> = theta.windows(2).map(|w| w[0] / w[1]).collect();
    eprintln!("theta errors {theta:?}, ratios {ratios:.3?}");
    assert!((1.1..1.8).contains(&ratios[0]), "{ratios:?}");
    assert!((0.3..0.8).contains(&ratios[1]), "{ratios:?}");
    let overall = theta[0] / theta[2];
    assert!((0.4..1.2).contains(&overall), "{overall}");
}

#[test]
fn box2d_angles_count_whole_turns_of_a_whirling_string() {
    // whirling-string.toml (dt 1e-4 s, 4 substeps) turns the string 12.7 times in 2 s.
    // Measured max errors: distance 1.19e-3 (theta), 5.97e-4 (phi); rope 1.27e-3, 6.74e-4 rad.
    // The bound is 10x those, far below the 2 pi a miscounted turn would add; and no sample
    // jumps by more than pi from the one before (measured largest step 0.762 rad, both).
    let sc = shipped("whirling-string");
    let specs = [
        REFERENCE,
        box2d(StringModel::Distance, 1e-4, 4),
        box2d(StringModel::Rope, 1e-4, 4),
    ];
    let t = runs(&sc, 2.0, 0.01, &specs);
    let turns = t[0].states.iter().map(|x| x[0].abs()).fold(0.0, f64::max) / std::f64::consts::TAU;
    assert!(turns > 12.0, "the string whirls {turns} turns");
    for (string, run) in STRINGS.iter().zip(&t[1..]) {
        let e = errors(&t[0], run);
        let jump = run
            .states
            .windows(2)
            .map(|w| (w[1][0] - w[0][0]).abs().max((w[1][1] - w[0][1]).abs()))
            .fold(0.0, f64::max);
        eprintln!("whirling box2d-{string}: errors {e:?}, largest sample step {jump:.3} rad");
        assert!(e[0] < 1.3e-2 && e[1] < 1.3e-2, "{string}: {e:?}");
        assert!(jump < std::f64::consts::PI, "{string}: {jump}");
    }
}

/// The first sample time at which the rope carried no force.
fn first_slack(t: &Trajectory) -> Option<f64> {
    let slack = t.diagnostics.slack.as_ref()?;
    slack.iter().position(|&s| s).map(|k| t.t[k])
}

#[test]
fn the_rope_goes_slack_when_the_model_tension_turns_negative() {
    // slack-string.toml at one substep (its own setting, docs/engine.md: with more, a rope
    // under a chord-velocity anchor lets go early). The model's tension first turns negative
    // at 0.172 s; Box2D's rope first reads no force at 0.173 s (measured), one engine step
    // later, as rapier's. While the string is taut distance and rope follow the same motion
    // (measured 6.6e-12 rad apart: the limit acts as the rigid constraint); after it the
    // rope's motion is another (measured 0.846 rad). Bounds: 1e-9 rad, and 100x the taut gap.
    let sc = shipped("slack-string");
    let dt = 1e-3;
    let specs = [
        REFERENCE,
        box2d(StringModel::Distance, dt, 1),
        box2d(StringModel::Rope, dt, 1),
    ];
    let t = runs(&sc, 2.0, 1e-3, &specs);
    let tension = t[0]
        .diagnostics
        .tension
        .as_ref()
        .expect("the model's tension");
    let t_model = t[0].t[tension
        .iter()
        .position(|&v| v < 0.0)
        .expect("the model predicts slack")];
    let t_rope = first_slack(&t[2]).expect("the rope slackens");
    eprintln!("model tension < 0 first at {t_model} s, box2d rope slack first at {t_rope} s");
    assert!(
        (t_rope - t_model).abs() <= 3.0 * dt + 1e-12,
        "{t_rope} vs {t_model}"
    );
    assert!(
        first_slack(&t[1]).is_none(),
        "a distance joint reports no slack"
    );
    let gap = |from: f64, to: f64| {
        t[1].t
            .iter()
            .zip(t[1].states.iter().zip(&t[2].states))
            .filter(|(s, _)| (from..to).contains(*s))
            .map(|(_, (a, b))| (a[0] - b[0]).abs())
            .fold(0.0, f64::max)
    };
    let (taut, after) = (gap(0.0, t_model), gap(t_model, 2.0));
    eprintln!("|theta_rope - theta_distance|: {taut:.3e} while taut, {after:.3e} after");
    assert!(taut < 1e-9, "{taut}");
    assert!(after > 0.1, "{after}");
}

/// max |E(t) - E(0) - W(t)| over the samples, J.
fn worst_energy(t: &Trajectory) -> f64 {
    let residual = t
        .diagnostics
        .energy_residual
        .as_ref()
        .expect("the engine's energy");
    residual.iter().fold(0.0_f64, |m, v| m.max(v.abs()))
}

#[test]
fn box2d_holds_the_energy_with_a_fixed_anchor() {
    // fixed-anchor.toml (a = b = 0, E(0) = -12.9 J), 60 s at dt 1e-3, 4 substeps. Measured
    // max |E(t) - E(0)| (sampled every 0.05 s): 5.12e-4 J (distance), 5.14e-4 J (rope), 4e-5
    // of |E(0)|; not the 3e-8 relative the prototype notes claimed. rapier's f64 rope on the
    // same run loses 7.9e-2 J, 150x more: Box2D's limit is solved as a rigid velocity
    // constraint with position correction, rapier's rope drifts. Bounds: 10x Box2D's, and
    // Box2D's rope below a tenth of rapier's, measured in the same test.
    let sc = shipped("fixed-anchor");
    let rapier_rope = SolverSpec::Engine(EngineConfig::rapier(
        StringModel::Rope,
        Precision::F64,
        1e-3,
        4,
    ));
    let t = runs(
        &sc,
        60.0,
        0.05,
        &[
            box2d(StringModel::Distance, 1e-3, 4),
            box2d(StringModel::Rope, 1e-3, 4),
            rapier_rope,
        ],
    );
    let [distance, rope, rapier] = [0, 1, 2].map(|i| worst_energy(&t[i]));
    eprintln!(
        "energy error: box2d distance {distance:.3e}, rope {rope:.3e}, rapier rope {rapier:.3e} J"
    );
    assert!(distance < 5e-3 && rope < 5e-3, "{distance} {rope}");
    assert!(rope < 0.1 * rapier, "{rope} vs rapier {rapier}");
}

#[test]
fn a_shape_body_moves_like_its_mass_properties() {
    // plate-shape.toml's plate is a sensor shape whose mass, centre and inertia Box2D computes
    // itself (in f32); the same run with parry2d's m, J and h given directly must agree to
    // f32 rounding of those properties. Measured difference 2.3e-7 (theta), 2.8e-7 rad (phi)
    // over 10 s; the bound is 10x. A misplaced or missing shape gives O(1) differences.
    let shape = shipped("plate-shape");
    let mut direct = shape.clone();
    direct.body = solidpend::spec::Body::MassProperties;
    let spec = [box2d(StringModel::Distance, 1e-3, 4)];
    let a = &runs(&shape, 10.0, 0.05, &spec)[0];
    let b = &runs(&direct, 10.0, 0.05, &spec)[0];
    let diff = errors(a, b);
    eprintln!("shape vs mass properties: {diff:?} rad");
    assert!(diff[0] < SHAPE_TOL && diff[1] < SHAPE_TOL, "{diff:?}");
}

/// Box2D's f32 mass computation against parry2d's f64 one, rad: 10x the measured 2.8e-7.
const SHAPE_TOL: f64 = 3e-6;

#[test]
fn runs_on_parallel_threads_equal_sequential_runs_bit_for_bit() {
    // Each run builds its own Box2D world (only the length scale is process-wide, and it is
    // set once to the default), so two runs at once must give exactly what each gives alone.
    let sc = shipped("moderate");
    let specs = [
        box2d(StringModel::Distance, 1e-3, 4),
        box2d(StringModel::Rope, 1e-3, 4),
    ];
    let alone: Vec<Trajectory> = specs
        .iter()
        .map(|s| runs(&sc, 10.0, 0.05, std::slice::from_ref(s)).remove(0))
        .collect();
    let together: Vec<Trajectory> = std::thread::scope(|scope| {
        let handles: Vec<_> = specs
            .iter()
            .map(|s| scope.spawn(|| runs(&sc, 10.0, 0.05, std::slice::from_ref(s)).remove(0)))
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for (a, b) in alone.iter().zip(&together) {
        assert_eq!(a.states, b.states);
        assert_eq!(a.diagnostics.slack, b.diagnostics.slack);
    }
}
