//! A minimal reproduction, for an upstream report, of Box2D v3's rope (a distance joint with
//! its spring on at 0 Hz and a `maxLength` limit) letting go early under a moving kinematic
//! body when a step has more than one substep. It uses only `boxdd` (Box2D 3.2.0), none of
//! solidpend's code.
//!
//! A body hangs on a rope (length 1 m) straight below a kinematic anchor that moves vertically,
//! y(t) = -b cos wt, with b w^2 > g. While the rope is taut the body follows the anchor, so the
//! rope's tension is m (g + b w^2 cos wt), and it first turns negative at
//! t* = acos(-g / (b w^2)) / w: the exact release time.
//!
//! The anchor is moved with `b2Body_SetTargetTransform` once per step, which gives it the
//! step's chord velocity in every substep: the change of anchor velocity from one step to the
//! next lands in the step's first substep. Near the release the anchor accelerates downward,
//! and in that first substep the rope would have to push as soon as the anchor's downward
//! acceleration exceeds g / substeps rather than g, so the limit's impulse drops to zero early.
//!
//! The run compares 4 and 16 substeps at dt = 1 ms with 1 substep at dt = 1/4 and 1/16 ms: the
//! same substep length, but the anchor updated every substep. If the cause is the per-step
//! anchor velocity, the single-substep runs let go at t* and the substepped ones early. (The
//! rope must keep its spring on: with `enableSpring = false` Box2D makes the joint rigid and
//! ignores the limit, as `b2DistanceJointDef` documents.)
//!
//! ```sh
//! cargo run --release --example box2d_rope_release
//! ```

// World positions are f64 with `boxdd`'s `double-precision` feature (solidpend's build) and
// f32 without; the casts keep the file right in both.
#![allow(clippy::unnecessary_cast)]

use boxdd::{
    BodyType, ConstraintTuning, Foundation, MassData, Position, Rot, Vec2, WorldScalar,
    WorldTransform,
};

const G: f64 = 9.81;
const B: f64 = 0.6;
const W: f64 = 5.3;
const L: f64 = 1.0;

fn anchor(t: f64) -> Position {
    Position::new(0.0, (-B * (W * t).cos()) as WorldScalar)
}

/// (first time the rope's force reads zero, first time the rope is shorter than
/// L - 1e-6 m), s.
fn release(dt: f64, substeps: i32) -> Result<(f64, f64), boxdd::Error> {
    let foundation = Foundation::initialize_default()?;
    let def = foundation
        .world_builder()
        .gravity(Vec2::new(0.0, -G as f32))
        .enable_sleep(false)
        .enable_continuous(false)
        .build()?;
    let mut world = foundation.create_world(def)?;
    let top = world.create_body(
        world
            .body_builder()
            .body_type(BodyType::Kinematic)
            .position(anchor(0.0))
            .build()?,
    )?;
    let below = Position::new(0.0, anchor(0.0).y - L as WorldScalar);
    let body = world.create_body(
        world
            .body_builder()
            .body_type(BodyType::Dynamic)
            .position(below)
            .enable_sleep(false)
            .build()?,
    )?;
    world
        .body(body)?
        .set_mass_data(MassData::new(1.0, Vec2::ZERO, 1.0)?)?;
    let rope = world
        .distance(top, body)
        .anchors_world(anchor(0.0), below)
        .length(L as f32)
        .spring(0.0, 0.0)
        .limit(0.005, L as f32)
        .build()?;
    // The stiffest constraint Box2D allows (it clamps to a quarter of the substep rate).
    world
        .joint(rope)?
        .set_constraint_tuning(ConstraintTuning::new(1e9, 2.0)?)?;
    let (mut slack_at, mut short_at) = (f64::NAN, f64::NAN);
    let steps = (0.5 / dt).round() as usize;
    for k in 1..=steps {
        let t = k as f64 * dt;
        let target = WorldTransform::new(anchor(t), Rot::IDENTITY)?;
        world
            .body(top)?
            .set_target_transform(target, dt as f32, true)?;
        drop(world.step(dt as f32, substeps)?);
        let force = world.joint(rope)?.constraint_force()?;
        let (p, a) = (world.body(body)?.position()?, world.body(top)?.position()?);
        let length = ((p.x - a.x) as f64).hypot((p.y - a.y) as f64);
        if slack_at.is_nan() && force.x == 0.0 && force.y == 0.0 {
            slack_at = t;
        }
        if short_at.is_nan() && length < L - 1e-6 {
            short_at = t;
        }
    }
    Ok((slack_at, short_at))
}

fn main() -> Result<(), boxdd::Error> {
    Foundation::initialize_default()?;
    let exact = (-G / (B * W * W)).acos() / W;
    println!(
        "Box2D {:?}; b w^2 = {:.3} m/s^2; the taut rope's tension turns negative at t* = {exact:.5} s",
        boxdd::version()?,
        B * W * W
    );
    println!(
        "| dt [ms] | substeps | substep [ms] | force first zero [s] | early [ms] | rope first short [s] | early [ms] |"
    );
    println!("|---|---|---|---|---|---|---|");
    for (dt, substeps) in [(1e-3, 1), (1e-3, 4), (2.5e-4, 1), (1e-3, 16), (6.25e-5, 1)] {
        let (slack, short) = release(dt, substeps)?;
        println!(
            "| {} | {substeps} | {} | {slack:.5} | {:.1} | {short:.5} | {:.1} |",
            dt * 1e3,
            dt * 1e3 / substeps as f64,
            (exact - slack) * 1e3,
            (exact - short) * 1e3
        );
    }
    Ok(())
}
