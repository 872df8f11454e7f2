//! The rapier adapter, written once and compiled twice: `f64.rs` and `f32.rs` each bind
//! `rapier` to one precision's crate and include this file. It builds the world (a kinematic
//! anchor or, for the multibody, a fixed root in the anchor's frame; a dynamic body with the
//! scenario's mass, J about C and offset h, or with the scenario's shape as a collider so that
//! rapier computes the mass properties itself) and steps it; `sampling.rs` reads the state
//! back in the paper's convention.
//!
//! Engine coordinates are Y up: (X, Y_up) = (x, -y_paper). The body's frame has its origin at
//! O2 and C at (0, -h) when its rotation is 0, so its rotation angle is phi.

// `x as Real` is a real conversion in the f32 build and a no-op in the f64 one.
#![allow(clippy::unnecessary_cast)]

use super::rapier::prelude::*;

use crate::error::SolveError;
use crate::model::{Params, State};
use crate::solvers::engine::neutral::{
    self, Frame, Reading, Stepping, anchor_at, anchor_velocity, com_velocity, o2_position,
};
use crate::solvers::{Cost, Problem, Samples};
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
    /// a = b = 0: the anchor's frame is the world's.
    fixed_anchor: bool,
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
    match config.string {
        StringModel::Distance | StringModel::Rope => {
            let mut world = world(p, config.dt_s, config.substeps);
            let o1 = anchor_at(p, 0.0);
            let o2 = o2_position(p, &x0, o1);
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
                fixed_anchor: p.a == 0.0 && p.b == 0.0,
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
    let o2 = o2_position(p, &x0, o1);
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
        fixed_anchor: p.a == 0.0 && p.b == 0.0,
    }
}

impl neutral::World for Rig {
    fn step(&mut self, p: &Params, t: f64, t_next: f64) {
        step(self, p, t, t_next);
    }

    fn read(&self) -> Reading {
        let rb = &self.world.bodies[self.body];
        let o2 = rb.translation();
        let lv = rb.linvel();
        // The rope's only constraint is its max-distance limit on the coupled linear axes.
        let slack = (self.string == StringModel::Rope).then(|| {
            self.joint
                .and_then(|h| self.world.impulse_joints.get(h))
                .is_some_and(|j| j.data.limits[JointAxis::LinX as usize].impulse <= 0.0)
        });
        // C sits at (0, -h) in the body frame by construction; rapier's own
        // `center_of_mass()` is not updated until the first step, so it is not used.
        Reading {
            o2: [o2.x as f64, o2.y as f64],
            angle: rb.rotation().angle() as f64,
            v_com: [lv.x as f64, lv.y as f64],
            omega: rb.angvel() as f64,
            slack,
        }
    }

    fn frame(&self) -> Frame {
        // On a fixed anchor the anchor's frame is the world's (O1 at the origin, no extra
        // gravity), so the multibody's tension and energy can be read too.
        if self.anchor_frame && !self.fixed_anchor {
            Frame::Anchor
        } else {
            Frame::World
        }
    }
}

/// Runs the engine over the problem's grid.
pub fn simulate(
    problem: &Problem,
    config: &EngineConfig,
    out: &mut dyn Samples,
) -> Result<Cost, SolveError> {
    run(problem, config, Rates::Central, out)
}

/// Runs the engine over the problem's grid, reading the rates with `rates`.
pub(super) fn run(
    problem: &Problem,
    config: &EngineConfig,
    rates: Rates,
    out: &mut dyn Samples,
) -> Result<Cost, SolveError> {
    let mut rig = build(problem, config);
    let solver = SolverSpec::Engine(*config).id();
    let how = Stepping {
        solver: solver.as_str(),
        dt_s: config.dt_s,
        substeps: config.substeps,
        rates,
    };
    neutral::run(&mut rig, problem, how, out)
}

use neutral::Rates;
#[cfg(test)]
use neutral::observe;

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
