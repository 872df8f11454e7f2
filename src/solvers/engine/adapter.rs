//! The rapier adapter, written once and compiled twice: `f64.rs` and `f32.rs` each bind
//! `rapier` to one precision's crate and include this file. It builds the world (a kinematic
//! anchor or, for the multibody, a fixed root in the anchor's frame; a dynamic body with the
//! scenario's mass, J about C and offset h, or with the scenario's shape as a collider so that
//! rapier computes the mass properties itself), steps it, and reads the state back in the
//! paper's convention.
//!
//! Engine coordinates are Y up: (X, Y_up) = (x, -y_paper). The body's frame has its origin at
//! O2 and C at (0, -h) when its rotation is 0, so its rotation angle is phi.

// `x as Real` is a real conversion in the f32 build and a no-op in the f64 one.
#![allow(clippy::unnecessary_cast)]

use super::rapier::prelude::*;

use crate::error::SolveError;
use crate::model::{Params, State};
use crate::solvers::{Cost, Diagnostics, Problem, Trajectory};
use crate::spec::{Body, EngineConfig, ShapeKind, SolverSpec, StringModel};

/// The distance formulation's motor stiffness: docs/engine.md measured 1e6 drifting 1.7e-5 m
/// and >= 1e9 holding the length; 1e12 is far into the rigid range.
const DISTANCE_STIFFNESS: f64 = 1e12;

fn r(x: f64) -> Real {
    x as Real
}

fn v(x: f64, y: f64) -> Vector {
    Vector::new(r(x), r(y))
}

/// O1(t) in engine coordinates (Y up).
fn anchor_at(p: &Params, t: f64) -> [f64; 2] {
    let [x, y] = p.anchor_position(t);
    [x, -y]
}

fn anchor_velocity(p: &Params, t: f64) -> [f64; 2] {
    let [x, y] = p.anchor_velocity(t);
    [x, -y]
}

/// The centre-of-mass velocity (Y up) of state `x` when the anchor moves at `v_o1` (Y up).
fn com_velocity(p: &Params, x: &State, v_o1: [f64; 2]) -> [f64; 2] {
    let [theta, phi, theta_dot, phi_dot] = *x;
    // Paper coordinates (Y down), then flip y.
    let vx = p.l * theta_dot * theta.cos() + p.h * phi_dot * phi.cos();
    let vy = -p.l * theta_dot * theta.sin() - p.h * phi_dot * phi.sin();
    [v_o1[0] + vx, v_o1[1] - vy]
}

/// A built world and the handles the loop needs.
struct Rig {
    world: PhysicsWorld,
    /// The kinematic anchor (impulse formulations), or the multibody's root.
    anchor: RigidBodyHandle,
    body: RigidBodyHandle,
    joint: Option<ImpulseJointHandle>,
    string: StringModel,
    /// The multibody runs in the anchor's frame: world = frame + O1(t).
    anchor_frame: bool,
}

fn world(p: &Params, dt: f64, substeps: usize) -> PhysicsWorld {
    let mut world = PhysicsWorld::new();
    world.gravity = v(0.0, -p.g);
    let ip = &mut world.integration_parameters;
    ip.dt = r(dt);
    ip.num_solver_iterations = substeps;
    ip.max_ccd_substeps = 0;
    // The default clamps at 400 m/s; nothing here should ever be clamped.
    ip.normalized_max_linear_velocity = r(1e12);
    world
}

/// The pendulum body at state `x` with its origin at O2 = `o2` (engine coordinates) moving with
/// centre-of-mass velocity `v_c`.
fn body_builder(
    p: &Params,
    body: &Body,
    x: &State,
    o2: [f64; 2],
    v_c: [f64; 2],
) -> RigidBodyBuilder {
    let builder = RigidBodyBuilder::dynamic()
        .pose(Pose::new(v(o2[0], o2[1]), r(x[1])))
        .linvel(v(v_c[0], v_c[1]))
        .angvel(r(x[3]))
        .linear_damping(0.0)
        .angular_damping(0.0)
        .can_sleep(false)
        .ccd_enabled(false)
        .allow_fast_rotation(true);
    match body {
        // A shape brings its own mass properties through its collider.
        Body::Shape(_) => builder,
        Body::MassProperties => {
            builder.additional_mass_properties(MassProperties::new(v(0.0, -p.h), r(p.m), r(p.j)))
        }
    }
}

/// The scenario's shape as a collider in the body frame: attach -> origin, C -> (0, -h).
fn shape_collider(body: &Body) -> Option<Collider> {
    let Body::Shape(shape) = body else {
        return None;
    };
    let (ax, ay) = (shape.attach[0], shape.attach[1]);
    let (cx, cy) = (shape.com[0] - ax, shape.com[1] - ay);
    // Rotate the shape frame by beta so that C - attach points along -Y.
    let beta = (-cx).atan2(-cy);
    let (s, c) = beta.sin_cos();
    let offset = v(-(c * ax - s * ay), -(s * ax + c * ay));
    let builder = match &shape.kind {
        ShapeKind::Ball { radius } => ColliderBuilder::ball(r(*radius)),
        ShapeKind::Cuboid { half_extents } => {
            ColliderBuilder::cuboid(r(half_extents[0]), r(half_extents[1]))
        }
        ShapeKind::Polygon { points } => {
            ColliderBuilder::convex_polyline(points.iter().map(|q| v(q[0], q[1])).collect())
                .expect("validated convex polygon")
        }
    };
    Some(
        builder
            .density(r(shape.density))
            .position(Pose::new(offset, r(beta)))
            .sensor(true)
            .build(),
    )
}

fn build(problem: &Problem, config: &EngineConfig) -> Rig {
    let p = problem.params;
    let x0 = problem.initial;
    let (st, ct) = x0[0].sin_cos();
    match config.string {
        StringModel::Distance | StringModel::Rope => {
            let mut world = world(p, config.dt_s, config.substeps);
            let o1 = anchor_at(p, 0.0);
            let o2 = [o1[0] + p.l * st, o1[1] - p.l * ct];
            let anchor = world.insert_body(
                RigidBodyBuilder::kinematic_position_based()
                    .translation(v(o1[0], o1[1]))
                    .can_sleep(false),
            );
            let v_c = com_velocity(p, &x0, anchor_velocity(p, 0.0));
            let body = world.insert_body(body_builder(p, problem.body, &x0, o2, v_c));
            if let Some(collider) = shape_collider(problem.body) {
                world.insert_collider(collider, Some(body));
            }
            let joint: GenericJoint = match config.string {
                StringModel::Distance => GenericJointBuilder::new(JointAxesMask::empty())
                    .coupled_axes(JointAxesMask::LIN_AXES)
                    .motor_model(JointAxis::LinX, MotorModel::AccelerationBased)
                    .motor_position(JointAxis::LinX, r(p.l), r(DISTANCE_STIFFNESS), 0.0)
                    .local_anchor1(Vector::ZERO)
                    .local_anchor2(Vector::ZERO)
                    .contacts_enabled(false)
                    .build(),
                _ => RopeJointBuilder::new(r(p.l))
                    .local_anchor1(Vector::ZERO)
                    .local_anchor2(Vector::ZERO)
                    .contacts_enabled(false)
                    .build()
                    .into(),
            };
            let joint = world.insert_impulse_joint(anchor, body, joint);
            Rig {
                world,
                anchor,
                body,
                joint: Some(joint),
                string: config.string,
                anchor_frame: false,
            }
        }
        StringModel::Multibody => multibody(problem, config, false),
    }
}

/// root -> revolute -> massless string link -> revolute at O2 -> body. With `kinematic_root`
/// false (what the solver uses) the root is fixed at the origin of the anchor's frame; with it
/// true the root is a kinematic body at O1 (the defect the tests document).
fn multibody(problem: &Problem, config: &EngineConfig, kinematic_root: bool) -> Rig {
    let p = problem.params;
    let x0 = problem.initial;
    let (st, ct) = x0[0].sin_cos();
    let mut world = world(p, config.dt_s, config.substeps);
    let o1 = if kinematic_root {
        anchor_at(p, 0.0)
    } else {
        [0.0, 0.0]
    };
    let root = world.insert_body(if kinematic_root {
        RigidBodyBuilder::kinematic_position_based().translation(v(o1[0], o1[1]))
    } else {
        RigidBodyBuilder::fixed()
    });
    // The string link carries no mass properties at all: any link mass biases the result
    // (docs/engine.md: 1e-3 kg gives a 6e-3 rad plateau), and none keeps the reduced mass
    // matrix invertible.
    let link = world.insert_body(
        RigidBodyBuilder::dynamic()
            .pose(Pose::new(v(o1[0], o1[1]), r(x0[0])))
            .can_sleep(false)
            .linear_damping(0.0)
            .angular_damping(0.0)
            .allow_fast_rotation(true),
    );
    let o2 = [o1[0] + p.l * st, o1[1] - p.l * ct];
    // Relative to the anchor the body moves with the relative velocity.
    let v_c = com_velocity(p, &x0, [0.0, 0.0]);
    let body = world.insert_body(body_builder(p, problem.body, &x0, o2, v_c));
    if let Some(collider) = shape_collider(problem.body) {
        world.insert_collider(collider, Some(body));
    }
    // Joint frames chosen so that zero joint coordinates are the initial configuration.
    let j1 = GenericJointBuilder::new(JointAxesMask::LOCKED_REVOLUTE_AXES)
        .local_frame1(Pose::new(Vector::ZERO, r(x0[0])))
        .local_frame2(Pose::new(Vector::ZERO, 0.0))
        .contacts_enabled(false)
        .build();
    let j2 = GenericJointBuilder::new(JointAxesMask::LOCKED_REVOLUTE_AXES)
        .local_frame1(Pose::new(v(0.0, -p.l), r(x0[1] - x0[0])))
        .local_frame2(Pose::new(Vector::ZERO, 0.0))
        .contacts_enabled(false)
        .build();
    let h1 = world
        .insert_multibody_joint(root, link, j1)
        .expect("a two-joint chain is valid");
    world
        .insert_multibody_joint(link, body, j2)
        .expect("a two-joint chain is valid");
    // Multibody joints default to damping 0.1 per degree of freedom.
    // The root's type settles on the first step, so step once with dt = 0 before setting the
    // generalized velocities (the joint rates theta_dot and phi_dot - theta_dot).
    let dt = world.integration_parameters.dt;
    world.integration_parameters.dt = 0.0;
    world.step();
    world.integration_parameters.dt = dt;
    let (mb, _) = world.multibody_joints.get_mut(h1).expect("just inserted");
    mb.damping_mut().fill(0.0);
    let mut gv = mb.generalized_velocity_mut();
    let n = gv.len();
    gv[n - 2] = r(x0[2]);
    gv[n - 1] = r(x0[3] - x0[2]);
    Rig {
        world,
        anchor: root,
        body,
        joint: None,
        string: StringModel::Multibody,
        anchor_frame: !kinematic_root,
    }
}

/// How the engine's rates are read at a sample. rapier integrates each substep
/// semi-implicitly (velocity first, then the position with the new velocity), so the
/// velocities it leaves behind are the last substep's chord velocities, centred half a substep
/// before the sample; read as they are, the rates lag the angles.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
// Raw and HalfStep are kept for the measurement that chose Central (`rates.rs`).
#[cfg_attr(not(test), allow(dead_code))]
pub(super) enum Rates {
    /// The velocities as rapier left them (the lag included).
    Raw,
    /// The raw rates moved forward half a substep with their step-to-step change.
    HalfStep,
    /// The central difference of the step-unwrapped angles over the steps either side of the
    /// sample: the rate of the engine's own trajectory at the sample instant, second order in
    /// dt. What the solver reports (`adapter::tests` measures all three).
    Central,
}

/// What one engine step leaves behind, read at its end.
#[derive(Clone, Copy, Debug)]
struct Obs {
    /// theta and phi, rad, continued from the previous step by the rotation since then, so
    /// that whole turns are counted.
    angles: [f64; 2],
    /// theta_dot and phi_dot as read from the velocities (the `Raw` rates), rad/s.
    rates: [f64; 2],
    /// |O1 O2| - l, m.
    drift: f64,
    /// Whether the rope carried no force in the step's last substep.
    slack: bool,
    /// The unit vector O1 -> O2 (engine coordinates).
    along: [f64; 2],
    /// The body's centre-of-mass velocity, m/s (engine coordinates).
    v_com: [f64; 2],
}

/// The engine's state at time `t`, its angles continued from `last` (rad).
fn observe(rig: &Rig, p: &Params, t: f64, last: [f64; 2]) -> Obs {
    let rb = &rig.world.bodies[rig.body];
    let (o1, v_o1) = if rig.anchor_frame {
        ([0.0, 0.0], [0.0, 0.0])
    } else {
        // The prescribed motion's own velocity at t, not the kinematic body's chord velocity
        // (which lags half a step and reads 0 before the first step): measured 2.5-3x more
        // accurate in the raw theta_dot on moderate and paper-h200.
        (anchor_at(p, t), anchor_velocity(p, t))
    };
    let o2 = rb.translation();
    let (o2x, o2y) = (o2.x as f64, o2.y as f64);
    let (rx, ry) = (o2x - o1[0], o2y - o1[1]);
    let theta = last[0] + wrap(rx.atan2(-ry) - last[0]);
    let phi_raw = rb.rotation().angle() as f64;
    let phi = last[1] + wrap(phi_raw - last[1]);
    let w = rb.angvel() as f64;
    let lv = rb.linvel();
    // v_O2 = v_C + w x (O2 - C). C sits at (0, -h) in the body frame by construction; rapier's
    // own `center_of_mass()` is not updated until the first step, so it cannot be used at t = 0.
    let (sp, cp) = phi_raw.sin_cos();
    let (dx, dy) = (-p.h * sp, p.h * cp);
    let (vx, vy) = (lv.x as f64 - w * dy, lv.y as f64 + w * dx);
    let (wx, wy) = (vx - v_o1[0], vy - v_o1[1]);
    let len2 = rx * rx + ry * ry;
    // The rope's only constraint is its max-distance limit on the coupled linear axes.
    let slack = rig.string == StringModel::Rope
        && rig
            .joint
            .and_then(|h| rig.world.impulse_joints.get(h))
            .is_some_and(|j| j.data.limits[JointAxis::LinX as usize].impulse <= 0.0);
    let len = len2.sqrt();
    Obs {
        angles: [theta, phi],
        rates: [(rx * wy - ry * wx) / len2, w],
        drift: len - p.l,
        slack,
        along: [rx / len, ry / len],
        v_com: [lv.x as f64, lv.y as f64],
    }
}

/// The string's tension (N) between two observations `dt_s` apart: the joint's impulse over
/// that interval, from the body's momentum balance (only gravity and the joint act on it; a
/// shape's collider is a sensor), projected on the string at `mid`. rapier writes back only
/// the last substep's impulse, which misses the anchor's acceleration: the kinematic anchor
/// moves at its step's chord velocity, so the joint takes up each step's change of anchor
/// velocity in the first substep (measured on paper-h200: that impulse reads m g within
/// 0.002 N while the tension swings by m b w^2 = 1.96 N).
fn tension(p: &Params, from: &Obs, to: &Obs, mid: &Obs, dt_s: f64) -> f64 {
    let force: [f64; 2] = std::array::from_fn(|i| {
        let gravity = if i == 1 { -p.g } else { 0.0 };
        p.m * ((to.v_com[i] - from.v_com[i]) / dt_s - gravity)
    });
    // The joint pulls the body towards O1, along -u.
    -(force[0] * mid.along[0] + force[1] * mid.along[1])
}

/// The angle in (-pi, pi] congruent to `a`.
fn wrap(a: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    a - tau * (a / tau).round()
}

/// Runs the engine over the problem's grid.
pub fn simulate(problem: &Problem, config: &EngineConfig) -> Result<Trajectory, SolveError> {
    run(problem, config, Rates::Central)
}

/// Runs the engine over the problem's grid, reading the rates with `rates`. One step more
/// than the grid needs is taken, for the last sample's central difference.
pub(super) fn run(
    problem: &Problem,
    config: &EngineConfig,
    rates: Rates,
) -> Result<Trajectory, SolveError> {
    let p = problem.params;
    let grid = problem.grid;
    let dt = config.dt_s;
    let substep = dt / config.substeps as f64;
    let per_sample = (grid.sample_s / dt).round() as u64;
    let last_step = per_sample * grid.n_intervals as u64 + 1;
    let mut rig = build(problem, config);
    let n = grid.n_intervals + 1;
    let t = grid.times();
    let x0 = problem.initial;
    // At t = 0 the velocities are the initial state's, set exactly: no lag to correct.
    let first = observe(&rig, p, 0.0, [x0[0], x0[1]]);
    let has_joint = config.string != StringModel::Multibody;
    let mut states = Vec::with_capacity(n);
    let mut drift = Vec::with_capacity(n);
    let mut slack = Vec::with_capacity(n);
    let mut tension = Vec::with_capacity(n);
    let mut record = |obs: &Obs, rate: [f64; 2], force: f64| {
        states.push([obs.angles[0], obs.angles[1], rate[0], rate[1]]);
        drift.push(obs.drift);
        slack.push(obs.slack);
        tension.push(force);
    };
    let (mut before, mut at) = (first, first);
    for k in 1..=last_step {
        step(&mut rig, p, (k - 1) as f64 * dt, k as f64 * dt);
        let next = observe(&rig, p, k as f64 * dt, at.angles);
        if k == 2 {
            // At t = 0 no step has acted yet: the rope is not slack, and the force is read
            // over the second step, because in the first the kinematic anchor starts from
            // rest to its chord velocity (0.98 N off on paper-h200 over the first step, 5e-5 N
            // over the second).
            let t0 = Obs {
                slack: false,
                ..first
            };
            record(&t0, first.rates, self::tension(p, &at, &next, &at, dt));
        }
        // The step before this one ended on a sample (k - 1 > 0): finish that sample.
        if k >= 2 && (k - 1) % per_sample == 0 {
            let rate: [f64; 2] = std::array::from_fn(|j| match rates {
                Rates::Raw => at.rates[j],
                Rates::HalfStep => {
                    at.rates[j] + 0.5 * substep * (at.rates[j] - before.rates[j]) / dt
                }
                Rates::Central => (next.angles[j] - before.angles[j]) / (2.0 * dt),
            });
            // Over the two steps around the sample; the velocities are each centred half a
            // substep before their step's end, so this is the force at half a substep before
            // the sample, a lag of O(substep) against the string's own O(dt) error. The first
            // step is never part of an interval: over it the body's velocity goes from the
            // exact initial one to rapier's half-substep-centred one (4.0 N off on
            // slack-string), so a sample on step 1 takes the step after it.
            let force = if k == 2 {
                self::tension(p, &at, &next, &at, dt)
            } else {
                self::tension(p, &before, &next, &at, 2.0 * dt)
            };
            let i = ((k - 1) / per_sample) as usize;
            if at.angles.iter().chain(&rate).any(|v| !v.is_finite()) {
                return Err(SolveError::Failed {
                    solver: SolverSpec::Engine(*config).id().to_string(),
                    t_s: t[i],
                    message: "the engine's state is no longer finite".into(),
                });
            }
            record(&at, rate, force);
        }
        before = at;
        at = next;
    }
    let diagnostics = Diagnostics {
        tension: has_joint.then_some(tension),
        drift: Some(drift),
        slack: (config.string == StringModel::Rope).then_some(slack),
        ..Diagnostics::default()
    };
    Ok(Trajectory {
        t,
        states,
        diagnostics,
        cost: Cost {
            wall_s: 0.0,
            steps: last_step,
            rhs_evals: None,
        },
    })
}

/// One engine step from `t` to `t_next`.
fn step(rig: &mut Rig, p: &Params, t: f64, t_next: f64) {
    if rig.anchor_frame {
        // In the anchor's frame the anchor's acceleration acts as extra gravity; mid-step is
        // 2.5-4x more accurate than either end (docs/engine.md).
        let [ax, ay] = p.anchor_acceleration(0.5 * (t + t_next));
        // Paper (Y down) -> engine (Y up): a_up = (ax, -ay).
        rig.world.gravity = v(-ax, -p.g + ay);
    } else {
        let [x, y] = anchor_at(p, t_next);
        rig.world.bodies[rig.anchor].set_next_kinematic_position(Pose::from_translation(v(x, y)));
    }
    rig.world.step();
}

// Compiled with the adapter, once per precision, like it.
#[cfg(test)]
#[allow(clippy::duplicate_mod)]
#[path = "defects.rs"]
mod defects;

#[cfg(test)]
#[allow(clippy::duplicate_mod)]
#[path = "rates.rs"]
mod rates;
