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
use crate::scenario::{Body, ShapeKind};
use crate::solvers::engine::{EngineConfig, StringModel};
use crate::solvers::{Column, Cost, Problem, Trajectory};

/// The distance formulation's motor stiffness: notes/rapier.md measured 1e6 drifting 1.7e-5 m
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
    // (notes/rapier.md: 1e-3 kg gives a 6e-3 rad plateau), and none keeps the reduced mass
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
        anchor_frame: !kinematic_root,
    }
}

/// The state (paper convention) and the string-length error |O1 O2| - l, read at time `t`.
fn read(rig: &Rig, p: &Params, t: f64, last_phi: f64) -> (State, f64) {
    let rb = &rig.world.bodies[rig.body];
    let (o1, v_o1) = if rig.anchor_frame {
        ([0.0, 0.0], [0.0, 0.0])
    } else {
        (anchor_at(p, t), anchor_velocity(p, t))
    };
    let o2 = rb.translation();
    let (o2x, o2y) = (o2.x as f64, o2.y as f64);
    let (rx, ry) = (o2x - o1[0], o2y - o1[1]);
    let theta = rx.atan2(-ry);
    let phi_raw = rb.rotation().angle() as f64;
    let phi = last_phi + wrap(phi_raw - last_phi);
    let w = rb.angvel() as f64;
    let com = rb.center_of_mass();
    let lv = rb.linvel();
    // v_O2 = v_C + w x (O2 - C).
    let (dx, dy) = (o2x - com.x as f64, o2y - com.y as f64);
    let (vx, vy) = (lv.x as f64 - w * dy, lv.y as f64 + w * dx);
    let (wx, wy) = (vx - v_o1[0], vy - v_o1[1]);
    let len2 = rx * rx + ry * ry;
    let theta_dot = (rx * wy - ry * wx) / len2;
    ([theta, phi, theta_dot, w], len2.sqrt() - p.l)
}

/// The angle in (-pi, pi] congruent to `a`.
fn wrap(a: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    a - tau * (a / tau).round()
}

/// Runs the engine over the problem's grid.
pub fn simulate(problem: &Problem, config: &EngineConfig) -> Result<Trajectory, SolveError> {
    let p = problem.params;
    let grid = problem.grid;
    let dt = config.dt_s;
    let per_sample = (grid.sample_s / dt).round() as u64;
    let mut rig = build(problem, config);
    let n = grid.n_intervals + 1;
    let mut states = Vec::with_capacity(n);
    let mut drift = Vec::with_capacity(n);
    let mut slack = Vec::with_capacity(n);
    let (x, d) = read(&rig, p, 0.0, problem.initial[1]);
    states.push(x);
    drift.push(d);
    slack.push(0.0);
    let mut k: u64 = 0;
    let t = grid.times();
    for i in 1..n {
        for _ in 0..per_sample {
            let t_next = (k + 1) as f64 * dt;
            step(&mut rig, p, k as f64 * dt, t_next);
            k += 1;
        }
        let (x, d) = read(&rig, p, t[i], states[i - 1][1]);
        if x.iter().any(|v| !v.is_finite()) {
            return Err(SolveError::Failed {
                solver: format!("rapier-{:?}", config.string).to_lowercase(),
                t_s: t[i],
                message: "the engine's state is no longer finite".into(),
            });
        }
        states.push(x);
        drift.push(d);
        slack.push(if is_slack(&rig) { 1.0 } else { 0.0 });
    }
    let mut columns = vec![Column {
        name: "drift",
        unit: "m",
        values: drift,
    }];
    if config.string == StringModel::Rope {
        columns.push(Column {
            name: "slack",
            unit: "1",
            values: slack,
        });
    }
    Ok(Trajectory {
        t,
        states,
        columns,
        cost: Cost {
            wall_s: 0.0,
            steps: k,
            rhs_evals: None,
        },
    })
}

/// One engine step from `t` to `t_next`.
fn step(rig: &mut Rig, p: &Params, t: f64, t_next: f64) {
    if rig.anchor_frame {
        // In the anchor's frame the anchor's acceleration acts as extra gravity; mid-step is
        // 2.5-4x more accurate than either end (notes/rapier.md).
        let [ax, ay] = p.anchor_acceleration(0.5 * (t + t_next));
        // Paper (Y down) -> engine (Y up): a_up = (ax, -ay).
        rig.world.gravity = v(-ax, -p.g + ay);
    } else {
        let [x, y] = anchor_at(p, t_next);
        rig.world.bodies[rig.anchor].set_next_kinematic_position(Pose::from_translation(v(x, y)));
    }
    rig.world.step();
}

/// Whether the rope carried no force in the last step: the impulse of its max-distance limit
/// (the rope joint's only constraint, on the coupled linear axes) is zero.
fn is_slack(rig: &Rig) -> bool {
    rig.joint
        .and_then(|h| rig.world.impulse_joints.get(h))
        .is_some_and(|j| j.data.limits[JointAxis::LinX as usize].impulse <= 0.0)
}

/// Regression tests documenting rapier 0.36.1's kinematic-multibody-root defect, run for both
/// precisions. The defect (`notes/rapier.md`, confirmed here): a multibody whose root is a
/// kinematic body driven with `set_next_kinematic_position` never moves its root, so the
/// anchor's motion never reaches the pendulum; and even with a fixed anchor (a = b = 0) such a
/// chain swings with the wrong free period (2.49 s against 3.52 s, about a factor sqrt 2). The
/// other stock route, prescribed kinematic multibody joints, moves the anchor exactly but the
/// pendulum does not feel its acceleration (0.33 rad off). The tests assert that current
/// behaviour, so that a rapier upgrade that fixes or changes it fails them and the anchor-frame
/// workaround can be revisited.
#[cfg(test)]
mod tests {
    use super::*;

    const DT: f64 = 1e-3;

    /// The multibody chain at `initial`, with a fixed root (the solver's) or a kinematic one.
    fn chain(p: &Params, initial: State, kinematic_root: bool) -> Rig {
        let config = EngineConfig {
            dt_s: DT,
            substeps: 4,
            string: StringModel::Multibody,
            precision: crate::solvers::engine::Precision::F64, // a label only; `Real` decides
        };
        let gr = crate::model::Groups::new(p);
        let grid = crate::solvers::TimeGrid {
            sample_s: DT,
            n_intervals: 1,
        };
        let problem = Problem {
            params: p,
            groups: &gr,
            body: &Body::MassProperties,
            initial,
            grid,
        };
        multibody(&problem, &config, kinematic_root)
    }

    /// How far the kinematic multibody root has moved after `steps` steps while it is driven
    /// along the ellipse (the defect: not at all).
    fn kinematic_root_displacement(p: &Params, steps: usize) -> f64 {
        let mut rig = chain(p, [0.01, 0.01, 0.0, 0.0], true);
        let start = rig.world.bodies[rig.anchor].translation();
        for k in 0..steps {
            step(&mut rig, p, k as f64 * DT, (k + 1) as f64 * DT);
        }
        let end = rig.world.bodies[rig.anchor].translation();
        ((end.x - start.x) as f64).hypot((end.y - start.y) as f64)
    }

    /// The free period (s) of a small swing of the multibody chain with a fixed anchor, from the
    /// mean spacing of theta's upward zero crossings over 20 s.
    fn multibody_free_period(p: &Params, kinematic_root: bool) -> f64 {
        let gr = crate::model::Groups::new(p);
        // Start on the slow mode's shape, so that theta swings at one frequency: (K - w^2 M) u = 0
        // with M the mass matrix at rest and K = diag(g l, g h) gives u = (w^2 l h, g l - w^2 l^2).
        let w2 = (gr.nu_slow * p.omega).powi(2);
        let (u1, u2) = (w2 * p.l * p.h, p.g * p.l - w2 * p.l * p.l);
        let scale = 0.01 / u1.abs().max(u2.abs());
        let initial = [u1 * scale, u2 * scale, 0.0, 0.0];
        let mut rig = chain(p, initial, kinematic_root);
        let mut crossings = Vec::new();
        let mut last = initial;
        for k in 0..20_000 {
            let t = (k + 1) as f64 * DT;
            step(&mut rig, p, t - DT, t);
            let (x, _) = read(&rig, p, t, last[1]);
            if last[0] < 0.0 && x[0] >= 0.0 {
                crossings.push(t);
            }
            last = x;
        }
        (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64
    }

    /// moderate.toml's body with a fixed anchor: its slow mode has period 3.52 s.
    fn moderate() -> Params {
        Params {
            g: 9.81,
            l: 1.0,
            h: 2.0,
            m: 2.0,
            j: 0.5,
            a: 0.0,
            b: 0.0,
            omega: 2.0,
        }
    }

    #[test]
    fn kinematic_multibody_root_never_moves() {
        let mut p = moderate();
        p.a = 0.1;
        p.b = 0.08;
        let moved = kinematic_root_displacement(&p, 500);
        // The anchor should have travelled about a w t = 0.1 m along the ellipse in 0.5 s.
        assert!(
            moved < 1e-12,
            "the kinematic root moved {moved} m: the defect may be fixed"
        );
    }

    #[test]
    fn kinematic_multibody_root_gives_the_wrong_free_period() {
        let p = moderate();
        let gr = crate::model::Groups::new(&p);
        let expected = std::f64::consts::TAU / (gr.nu_slow * p.omega);
        let fixed_root = multibody_free_period(&p, false);
        let kinematic_root = multibody_free_period(&p, true);
        eprintln!(
            "free period: linear theory {expected:.4} s, fixed root {fixed_root:.4} s, kinematic root {kinematic_root:.4} s"
        );
        // The fixed-root chain is right to the amplitude correction of a 0.01 rad swing.
        assert!((fixed_root - expected).abs() < 1e-3 * expected);
        // rapier.md measured 2.49 s against 3.51 s (a factor of about sqrt 2).
        assert!(
            (kinematic_root - expected).abs() > 0.2 * expected,
            "kinematic root period {kinematic_root}: the defect may be fixed"
        );
    }

    /// The other stock way to move a multibody's anchor: a fixed root, then a kinematic joint
    /// with both linear axes free whose generalized velocities are prescribed each step (the
    /// chord of the ellipse), then the revolute - string link - revolute - body chain. Returns
    /// how far the anchor strays from the ellipse and the max angle error against the reference
    /// over `seconds` of moderate.toml at dt = 1e-3.
    fn prescribed_anchor_errors(seconds: f64) -> (f64, f64) {
        let mut p = moderate();
        p.a = 0.1;
        p.b = 0.08;
        let gr = crate::model::Groups::new(&p);
        let x0: State = [0.05, 0.05, 0.0, 0.0];
        let mut world = world(&p, DT, 4);
        let o1 = anchor_at(&p, 0.0);
        let (st, ct) = x0[0].sin_cos();
        let root = world.insert_body(RigidBodyBuilder::fixed());
        let massless = |pose: Pose| RigidBodyBuilder::dynamic().pose(pose).can_sleep(false);
        let anchor = world.insert_body(massless(Pose::new(v(o1[0], o1[1]), 0.0)));
        let link = world.insert_body(massless(Pose::new(v(o1[0], o1[1]), r(x0[0]))));
        let o2 = [o1[0] + p.l * st, o1[1] - p.l * ct];
        let v_c = com_velocity(&p, &x0, anchor_velocity(&p, 0.0));
        let body = world.insert_body(body_builder(&p, &Body::MassProperties, &x0, o2, v_c));
        let slide = GenericJointBuilder::new(JointAxesMask::ANG_AXES)
            .local_frame1(Pose::new(v(o1[0], o1[1]), 0.0))
            .contacts_enabled(false)
            .build();
        let revolute = |frame1: Pose| {
            GenericJointBuilder::new(JointAxesMask::LOCKED_REVOLUTE_AXES)
                .local_frame1(frame1)
                .contacts_enabled(false)
                .build()
        };
        let h = world
            .multibody_joints
            .insert_kinematic(root, anchor, slide, true)
            .unwrap();
        world.insert_multibody_joint(anchor, link, revolute(Pose::new(Vector::ZERO, r(x0[0]))));
        world.insert_multibody_joint(
            link,
            body,
            revolute(Pose::new(v(0.0, -p.l), r(x0[1] - x0[0]))),
        );
        world.integration_parameters.dt = 0.0;
        world.step();
        world.integration_parameters.dt = r(DT);
        let set_rates = |world: &mut PhysicsWorld, rates: [f64; 2], joints: Option<[f64; 2]>| {
            let (mb, _) = world.multibody_joints.get_mut(h).unwrap();
            mb.damping_mut().fill(0.0);
            let mut gv = mb.generalized_velocity_mut();
            gv[0] = r(rates[0]);
            gv[1] = r(rates[1]);
            if let Some([a, b]) = joints {
                gv[2] = r(a);
                gv[3] = r(b);
            }
        };
        set_rates(
            &mut world,
            anchor_velocity(&p, 0.0),
            Some([x0[2], x0[3] - x0[2]]),
        );
        let mut rig = Rig {
            world,
            anchor: root,
            body,
            joint: None,
            anchor_frame: false,
        };
        let samples = (seconds / 0.05).round() as usize;
        let grid = crate::solvers::TimeGrid {
            sample_s: 0.05,
            n_intervals: samples,
        };
        let spec = crate::solvers::SolverSpec::Reference(crate::solvers::Tolerances {
            rtol: 1e-12,
            atol: 1e-14,
        });
        let problem = Problem {
            params: &p,
            groups: &gr,
            body: &Body::MassProperties,
            initial: x0,
            grid,
        };
        let reference = crate::solvers::run(&spec, &problem).unwrap();
        let (mut stray, mut worst, mut last_phi) = (0.0_f64, 0.0_f64, x0[1]);
        for k in 0..samples * 50 {
            let (a, b) = (
                anchor_at(&p, k as f64 * DT),
                anchor_at(&p, (k + 1) as f64 * DT),
            );
            set_rates(
                &mut rig.world,
                [(b[0] - a[0]) / DT, (b[1] - a[1]) / DT],
                None,
            );
            rig.world.step();
            let at = rig.world.bodies[anchor].translation();
            stray = stray.max((at.x as f64 - b[0]).hypot(at.y as f64 - b[1]));
            if (k + 1) % 50 == 0 {
                let (x, _) = read(&rig, &p, (k + 1) as f64 * DT, last_phi);
                last_phi = x[1];
                let r0 = reference.states[(k + 1) / 50];
                worst = worst.max((x[0] - r0[0]).abs()).max((x[1] - r0[1]).abs());
            }
        }
        (stray, worst)
    }

    #[test]
    fn prescribed_kinematic_anchor_joints_move_the_anchor_but_not_the_pendulum() {
        // Measured over 20 s: the anchor stays on the ellipse (1e-15 m in f64) but the angles
        // are off by 0.3 rad, where the anchor-frame multibody is within 8e-5 rad: the
        // prescribed velocity jumps reach the body without the string's reaction.
        let (stray, worst) = prescribed_anchor_errors(20.0);
        eprintln!(
            "prescribed kinematic anchor: strays {stray:.2e} m, max angle error {worst:.3e} rad"
        );
        assert!(stray < 1e-5, "the anchor left the ellipse by {stray} m");
        assert!(
            worst > 0.05,
            "angle error {worst}: prescribed kinematic joints may work now"
        );
    }
}
