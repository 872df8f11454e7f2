//! Box2D's cost per step through solidpend against a bare Box2D loop of the same bodies,
//! printed as one JSON object `{"engine":"box2d","wrapped_us_per_step":..,"bare_us_per_step":..}`:
//! 10 s of `moderate.toml` at dt 1e-3 s with 4 substeps and the rope string (`box2d-rope`),
//! against `boxdd` alone moving a kinematic anchor on the ellipse and stepping a body on the
//! same rope joint, nothing read back but the final angle. Each is the best of 5 timings, as
//! the rapier part of `examples/baseline.rs`.
//!
//! `cargo run --release --example baseline_box2d`

use std::hint::black_box;
use std::time::Instant;

use boxdd::{
    BodyType, ConstraintTuning, Foundation, MassData, Position, Rot, Vec2, WorldScalar,
    WorldTransform,
};
use solidpend::analysis;
use solidpend::model::Params;
use solidpend::scenario::Scenario;
use solidpend::solvers;
use solidpend::spec::{
    EngineConfig, EngineModel, EngineName, Integrator, Precision, SolverSpec, StringModel,
};

/// The best of `n` timings of `f`, s.
fn best(n: usize, mut f: impl FnMut()) -> f64 {
    (0..n)
        .map(|_| {
            let start = Instant::now();
            f();
            start.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

fn main() {
    let moderate = Scenario::load(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/moderate.toml"
    )))
    .unwrap()
    .with_convergence(None, "baseline")
    .unwrap();
    let prepared = analysis::prepare(moderate, Some(&[])).unwrap();
    let mut problem = prepared.problem();
    problem.grid.n_intervals = 200; // 10 s at time.sample = 0.05
    let model = EngineModel {
        engine: EngineName::Box2d,
        string: StringModel::Rope,
        precision: Precision::F32,
        integrator: Integrator::Euler,
    };
    let config = EngineConfig::new(model, 1e-3, 4);
    let steps = 10_000;
    let wrapped = best(5, || {
        black_box(solvers::run(&SolverSpec::Engine(config), &problem).unwrap());
    }) / steps as f64;
    let bare = best(5, || {
        black_box(bare_box2d(&prepared.scenario.params, steps).unwrap());
    }) / steps as f64;
    let report = serde_json::json!({
        "engine": "box2d",
        "wrapped_us_per_step": wrapped * 1e6,
        "bare_us_per_step": bare * 1e6,
    });
    println!("{report}");
}

/// The same bodies with `boxdd` alone: a kinematic anchor on the ellipse, the solid with the
/// scenario's mass properties at rest below it, a rope of length l (distance joint, spring on
/// at 0 Hz, limit [5 mm, l], stiffest tuning); `steps` steps; the final angle.
fn bare_box2d(p: &Params, steps: usize) -> boxdd::Result<f32> {
    let anchor_at = |t: f64| {
        let [x, y] = p.anchor_position(t);
        Position::new(x as WorldScalar, -y as WorldScalar)
    };
    let foundation = Foundation::initialize_default()?;
    let def = foundation
        .world_builder()
        .gravity(Vec2::new(0.0, -p.g as f32))
        .enable_sleep(false)
        .enable_continuous(false)
        .maximum_linear_speed(1e12)
        .build()?;
    let mut world = foundation.create_world(def)?;
    let o1 = anchor_at(0.0);
    let anchor = world.create_body(
        world
            .body_builder()
            .body_type(BodyType::Kinematic)
            .position(o1)
            .build()?,
    )?;
    let o2 = Position::new(o1.x, o1.y - p.l as WorldScalar);
    let body = world.create_body(
        world
            .body_builder()
            .body_type(BodyType::Dynamic)
            .position(o2)
            .angle(0.05)
            .enable_sleep(false)
            .allow_fast_rotation(true)
            .build()?,
    )?;
    world.body(body)?.set_mass_data(MassData::new(
        p.m as f32,
        Vec2::new(0.0, -p.h as f32),
        p.j as f32,
    )?)?;
    let rope = world
        .distance(anchor, body)
        .anchors_world(o1, o2)
        .length(p.l as f32)
        .spring(0.0, 0.0)
        .limit(0.005, p.l as f32)
        .build()?;
    world
        .joint(rope)?
        .set_constraint_tuning(ConstraintTuning::new(1e9, 2.0)?)?;
    for k in 1..=steps {
        let target = WorldTransform::new(anchor_at(k as f64 * 1e-3), Rot::IDENTITY)?;
        world
            .body(anchor)?
            .set_target_transform(target, 1e-3, true)?;
        drop(world.step(1e-3, 4)?);
    }
    let q = world.body(body)?.rotation()?;
    Ok(q.sine().atan2(q.cosine()))
}
