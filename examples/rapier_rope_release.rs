//! A minimal reproduction, for an upstream report, of why rapier 0.36's rope joint lets go
//! early under a moving kinematic anchor when a step has more than one substep. It uses only
//! `rapier2d-f64`, none of solidpend's code.
//!
//! A body hangs on a rope (length 1 m) straight below a kinematic anchor that moves vertically,
//! y(t) = -b cos wt, with b w^2 > g. While the rope is taut the body follows the anchor, so the
//! rope's tension is m (g + b w^2 cos wt), and it first turns negative at
//! t* = acos(-g / (b w^2)) / w: the exact release time.
//!
//! The anchor is moved with `set_next_kinematic_position` once per step, so its velocity is the
//! step's chord, the same in every substep: the change of anchor velocity from one step to the
//! next lands in the step's first substep. Near the release the anchor accelerates downward,
//! and in that first substep the body would need a downward impulse (the rope would have to
//! push) as soon as the anchor's downward acceleration exceeds g / substeps, not g. A rope
//! cannot push, so it goes slack in the first substep and is taut again by the step's end.
//!
//! The run compares 4 and 16 substeps at dt = 1 ms with 1 substep at dt = 1/4 and 1/16 ms: the
//! same substep length, but the anchor updated every substep. If the cause is the per-step
//! anchor velocity, the single-substep runs let go at t* and the substepped ones early.
//!
//! ```sh
//! cargo run --release --example rapier_rope_release
//! ```

use rapier2d_f64::prelude::*;

const G: f64 = 9.81;
const B: f64 = 0.6;
const W: f64 = 5.3;
const L: f64 = 1.0;

fn anchor(t: f64) -> Vector {
    Vector::new(0.0, -B * (W * t).cos())
}

/// (first time the rope's limit impulse reads zero, first time the rope is shorter than
/// L - 1e-9 m), s.
fn release(dt: f64, substeps: usize) -> (f64, f64) {
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::new(0.0, -G);
    world.integration_parameters.dt = dt;
    world.integration_parameters.num_solver_iterations = substeps;
    let top = world.insert_body(
        RigidBodyBuilder::kinematic_position_based()
            .translation(anchor(0.0))
            .can_sleep(false),
    );
    let body = world.insert_body(
        RigidBodyBuilder::dynamic()
            .translation(anchor(0.0) - Vector::new(0.0, L))
            .additional_mass_properties(MassProperties::new(Vector::ZERO, 1.0, 1.0))
            .linear_damping(0.0)
            .angular_damping(0.0)
            .can_sleep(false),
    );
    let rope = world.insert_impulse_joint(
        top,
        body,
        RopeJointBuilder::new(L).contacts_enabled(false).build(),
    );
    let (mut slack_at, mut short_at) = (f64::NAN, f64::NAN);
    let steps = (0.5 / dt).round() as usize;
    for k in 1..=steps {
        let t = k as f64 * dt;
        world.bodies[top].set_next_kinematic_position(Pose::from_translation(anchor(t)));
        world.step();
        let impulse =
            world.impulse_joints.get(rope).unwrap().data.limits[JointAxis::LinX as usize].impulse;
        let length = (world.bodies[body].translation() - anchor(t)).length();
        if slack_at.is_nan() && impulse <= 0.0 {
            slack_at = t;
        }
        if short_at.is_nan() && length < L - 1e-9 {
            short_at = t;
        }
    }
    (slack_at, short_at)
}

fn main() {
    let exact = (-G / (B * W * W)).acos() / W;
    println!(
        "b w^2 = {:.3} m/s^2; the taut rope's tension turns negative at t* = {exact:.5} s",
        B * W * W
    );
    println!(
        "| dt [ms] | substeps | substep [ms] | impulse first zero [s] | early [ms] | rope first short [s] | early [ms] |"
    );
    println!("|---|---|---|---|---|---|---|");
    for (dt, substeps) in [(1e-3, 1), (1e-3, 4), (2.5e-4, 1), (1e-3, 16), (6.25e-5, 1)] {
        let (slack, short) = release(dt, substeps);
        println!(
            "| {} | {substeps} | {} | {slack:.5} | {:.1} | {short:.5} | {:.1} |",
            dt * 1e3,
            dt * 1e3 / substeps as f64,
            (exact - slack) * 1e3,
            (exact - short) * 1e3
        );
    }
}
