//! Box2D v3 (3.2.0, through `boxdd`) as an engine: `box2d-distance` (a rigid distance joint)
//! and `box2d-rope` (a distance joint that only limits the length from above). This adapter
//! builds the world (a kinematic anchor moved onto the ellipse each step, a dynamic body with
//! the scenario's mass, J about C and offset h, or with its shape as a sensor so that Box2D
//! computes the mass properties itself), steps it, and reads the body back for the
//! engine-neutral layer. Everything that could bias a comparison is off or out of reach:
//! sleeping, continuous collision, damping, the 400 m/s speed clamp, the pi/4-per-substep
//! rotation clamp and the joint's default softness. `docs/box2d.md` gives the measurements
//! behind each choice.
//!
//! Engine coordinates are Y up: (X, Y_up) = (x, -y_paper). The body's frame has its origin at
//! O2 and C at (0, -h) when its rotation is 0, so its rotation angle is phi.
//!
//! Box2D is an f32 engine: rotations, velocities, joint arms, impulses, mass and the time step
//! are f32 whatever its `double-precision` feature says (that feature makes only world
//! positions f64), so every number read back carries f32 rounding.

// `x as f64` on a world position is a no-op with `double-precision` (what Cargo.toml enables)
// and a widening without it.
#![allow(clippy::unnecessary_cast)]

use boxdd::{
    BodyId, BodyType, ConstraintTuning, Foundation, JointId, MassData, Position, Rot, ShapeDef,
    Vec2, World, WorldScalar, WorldTransform, shapes,
};

use crate::error::SolveError;
use crate::model::{Params, State};
use crate::solvers::engine::neutral::{
    self, Rates, Reading, Stepping, anchor_at, anchor_velocity, com_velocity, o2_position,
};
use crate::solvers::{Cost, Problem, Samples};
use crate::spec::{Body, EngineConfig, ShapeKind, SolverSpec, StringModel};

/// The joint's constraint stiffness, Hz. Box2D softens every joint's position correction
/// (default 60 Hz, damping ratio 2, an elastic string: 2.2e-4 rad on moderate at dt 1e-3) and
/// clamps the stiffness to a quarter of the substep rate (1000 Hz at dt 1e-3 with 4 substeps),
/// so any value above that clamp is the stiffest Box2D allows; 1e9 stays above it for any step
/// a scenario can ask for. Measured at dt 1e-3, 4 substeps: 1e9 and 1000 Hz give identical
/// errors (moderate theta 2.13e-5 rad distance, 1.76e-5 rope, in f32 positions).
const JOINT_HERTZ: f32 = 1e9;

/// The joint's constraint damping ratio: Box2D's default (2). It scales only the soft position
/// correction; the velocity pass after it (Box2D's relax iterations) is rigid whatever it is.
const JOINT_DAMPING_RATIO: f32 = 2.0;

/// The rope's lower length limit, m: as short as Box2D allows (it clamps to its linear slop,
/// 5 mm), so that the limit never acts. The rope must keep the limit on: with the spring off
/// Box2D treats the joint as rigid and ignores `enableLimit` (see `examples/box2d_rope_limit.rs`).
const ROPE_MIN_LENGTH: f32 = 0.005;

/// Box2D's clamp on every body's speed (default 400 m/s; whirling-string's anchor runs at
/// 2000 m/s): raised out of reach.
const MAX_LINEAR_SPEED: f32 = 1e12;

/// A built world, the handles the loop needs, and the reading of the last step.
struct Rig {
    world: World,
    anchor: BodyId,
    body: BodyId,
    joint: JointId,
    rope: bool,
    dt_s: f32,
    substeps: i32,
    /// Read at the end of each step (Box2D's reads need `&mut World`).
    reading: Reading,
    /// The first error Box2D returned while stepping; the run reports it.
    failed: Option<boxdd::Error>,
}

fn w(x: f64) -> WorldScalar {
    x as WorldScalar
}

fn at(o: [f64; 2]) -> Position {
    Position::new(w(o[0]), w(o[1]))
}

/// The scenario's shape in the body frame (attach -> origin, C -> (0, -h)), with Box2D's own
/// mass computation. The validated params already hold parry2d's m, J and h for the shape;
/// letting Box2D compute them from the outline instead makes the shape run a check of both
/// mass computations (the test `a_shape_body_moves_like_its_mass_properties` compares them).
fn attach_shape(world: &mut World, body: BodyId, shape: &crate::spec::Shape) -> boxdd::Result<()> {
    let (ax, ay) = (shape.attach[0], shape.attach[1]);
    let (cx, cy) = (shape.com[0] - ax, shape.com[1] - ay);
    // Rotate the shape frame by beta so that C - attach points along -Y, as rapier's adapter.
    let beta = (-cx).atan2(-cy);
    let (s, c) = beta.sin_cos();
    let to_body = |q: [f64; 2]| {
        let (x, y) = (q[0] - ax, q[1] - ay);
        Vec2::new((c * x - s * y) as f32, (s * x + c * y) as f32)
    };
    // A sensor: nothing else in the world has a shape, and a sensor is never in a contact,
    // but it still carries its density into the body's mass.
    let def = ShapeDef::builder()
        .density(shape.density as f32)
        .sensor(true)
        .build()?;
    let mut b = world.body(body)?;
    match &shape.kind {
        ShapeKind::Ball { radius } => {
            b.create_circle(&def, &shapes::circle(to_body([0.0, 0.0]), *radius as f32)?)?;
        }
        ShapeKind::Cuboid {
            half_extents: [hx, hy],
        } => {
            let corners = [[-hx, -hy], [*hx, -hy], [*hx, *hy], [-hx, *hy]];
            let points = corners.map(|q| to_body([q[0], q[1]]));
            b.create_polygon(&def, &shapes::polygon_from_points(points, 0.0)?)?;
        }
        ShapeKind::Polygon { points } => {
            let points: Vec<Vec2> = points.iter().map(|q| to_body(*q)).collect();
            b.create_polygon(&def, &shapes::polygon_from_points(points, 0.0)?)?;
        }
    }
    Ok(())
}

fn build(problem: &Problem, config: &EngineConfig) -> boxdd::Result<Rig> {
    let p = problem.params;
    let x0: State = problem.initial;
    // The foundation is Box2D's process-wide length scale (one unit per metre); initialising
    // it again is a no-op. The world below is this call's alone.
    let foundation = Foundation::initialize_default()?;
    let def = foundation
        .world_builder()
        .gravity(Vec2::new(0.0, -p.g as f32))
        .enable_sleep(false)
        .enable_continuous(false)
        .maximum_linear_speed(MAX_LINEAR_SPEED)
        .build()?;
    let mut world = foundation.create_world(def)?;
    let o1 = anchor_at(p, 0.0);
    let anchor = world.create_body(
        world
            .body_builder()
            .body_type(BodyType::Kinematic)
            .position(at(o1))
            .enable_sleep(false)
            .build()?,
    )?;
    let o2 = o2_position(p, &x0, o1);
    let v_c = com_velocity(p, &x0, anchor_velocity(p, 0.0));
    let body = world.create_body(
        world
            .body_builder()
            .body_type(BodyType::Dynamic)
            .position(at(o2))
            .angle(x0[1] as f32)
            .angular_velocity(x0[3] as f32)
            .linear_damping(0.0)
            .angular_damping(0.0)
            .enable_sleep(false)
            .awake(true)
            .bullet(false)
            .allow_fast_rotation(true)
            .build()?,
    )?;
    match problem.body {
        Body::Shape(shape) => attach_shape(&mut world, body, shape)?,
        Body::MassProperties => world.body(body)?.set_mass_data(MassData::new(
            p.m as f32,
            Vec2::new(0.0, -p.h as f32),
            p.j as f32,
        )?)?,
    }
    // Box2D keeps the centre of mass's velocity; a change of mass centre (above) moves it
    // with the body's rotation, so it is set once the centre is final.
    world
        .body(body)?
        .set_linear_velocity(Vec2::new(v_c[0] as f32, v_c[1] as f32))?;
    let l = p.l as f32;
    let rope = config.string == StringModel::Rope;
    let joint = world
        .distance(anchor, body)
        .anchors_world(at(o1), at(o2))
        .length(l);
    let joint = if rope {
        // The spring on at 0 Hz exerts nothing, but it is what makes the joint soft enough for
        // its limit to be solved at all.
        joint.spring(0.0, 0.0).limit(ROPE_MIN_LENGTH, l)
    } else {
        joint
    }
    .build()?;
    world
        .joint(joint)?
        .set_constraint_tuning(ConstraintTuning::new(JOINT_HERTZ, JOINT_DAMPING_RATIO)?)?;
    let mut rig = Rig {
        world,
        anchor,
        body,
        joint,
        rope,
        dt_s: config.dt_s as f32,
        substeps: config.substeps as i32,
        reading: Reading {
            o2: [0.0; 2],
            angle: 0.0,
            v_com: [0.0; 2],
            omega: 0.0,
            slack: None,
        },
        failed: None,
    };
    rig.reading = rig.sense()?;
    Ok(rig)
}

impl Rig {
    /// The body's state now, f32 widened to f64.
    fn sense(&mut self) -> boxdd::Result<Reading> {
        let anchor = self.world.body(self.anchor)?.position()?;
        let (o2, q, v, omega) = {
            let b = self.world.body(self.body)?;
            (
                b.position()?,
                b.rotation()?,
                b.linear_velocity()?,
                b.angular_velocity()?,
            )
        };
        // The rope pulls the body towards the anchor; its reported force (the last substep's
        // limit impulse over the substep, on the body) then points from O2 to O1. The upper
        // limit's impulse is clamped at 0, so a slack rope reports exactly 0.
        let slack = if self.rope {
            let f = self.world.joint(self.joint)?.constraint_force()?;
            let (ax, ay) = ((o2.x - anchor.x) as f64, (o2.y - anchor.y) as f64);
            Some(f.x as f64 * ax + f.y as f64 * ay >= 0.0)
        } else {
            None
        };
        Ok(Reading {
            o2: [o2.x as f64, o2.y as f64],
            // Not `Body::angle` / `b2Rot_GetAngle`: Box2D's `b2Atan2` is a polynomial
            // approximation (about 1e-4 rad off); the f64 atan2 of the stored cosine and sine
            // is exact to their f32 rounding.
            angle: (q.sine() as f64).atan2(q.cosine() as f64),
            v_com: [v.x as f64, v.y as f64],
            omega: omega as f64,
            slack,
        })
    }

    fn advance(&mut self, p: &Params, t_next: f64) -> boxdd::Result<()> {
        // The anchor's velocity is set to reach O1(t_next) in one step (the chord), the same
        // in every substep, as rapier's kinematic anchor.
        let target = WorldTransform::new(at(anchor_at(p, t_next)), Rot::IDENTITY)?;
        self.world
            .body(self.anchor)?
            .set_target_transform(target, self.dt_s, true)?;
        let done = self.world.step(self.dt_s, self.substeps)?;
        if let Some(e) = done.post_step_error() {
            return Err(e);
        }
        drop(done);
        self.reading = self.sense()?;
        Ok(())
    }
}

impl neutral::World for Rig {
    fn step(&mut self, p: &Params, _t: f64, t_next: f64) {
        if self.failed.is_some() {
            return;
        }
        if let Err(e) = self.advance(p, t_next) {
            self.failed = Some(e);
            // The layer stops at the next sample on non-finite angles; the error itself is
            // what `run` reports.
            self.reading.angle = f64::NAN;
        }
    }

    fn read(&self) -> Reading {
        self.reading
    }
}

/// Runs Box2D over the problem's grid.
pub(super) fn simulate(
    problem: &Problem,
    config: &EngineConfig,
    out: &mut dyn Samples,
) -> Result<Cost, SolveError> {
    run(problem, config, Rates::Central, out)
}

/// Runs Box2D over the problem's grid, reading the rates with `rates`. Central, as for rapier:
/// Box2D also integrates each substep semi-implicitly, so its velocities are the last
/// substep's chord velocities, half a substep behind the angles (`rates.rs` measures it).
pub(super) fn run(
    problem: &Problem,
    config: &EngineConfig,
    rates: Rates,
    out: &mut dyn Samples,
) -> Result<Cost, SolveError> {
    let solver = SolverSpec::Engine(*config).id();
    let fail = |t_s: f64, e: &boxdd::Error| SolveError::Failed {
        solver: solver.to_string(),
        t_s,
        message: format!("Box2D: {e}"),
    };
    let mut rig = build(problem, config).map_err(|e| fail(0.0, &e))?;
    let how = Stepping {
        solver: solver.as_str(),
        dt_s: config.dt_s,
        substeps: config.substeps,
        rates,
    };
    let result = neutral::run(&mut rig, problem, how, out);
    match rig.failed {
        Some(e) => Err(fail(f64::NAN, &e)),
        None => result,
    }
}

#[cfg(test)]
mod rates;
