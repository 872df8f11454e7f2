//! Regression tests documenting rapier 0.36.1's kinematic-multibody-root defect, run for both
//! precisions. The defect (`docs/engine.md`, confirmed here): a multibody whose root is a
//! kinematic body driven with `set_next_kinematic_position` never moves its root, so the
//! anchor's motion never reaches the pendulum; and even with a fixed anchor (a = b = 0) such a
//! chain swings with the wrong free period (2.49 s against 3.52 s, about a factor sqrt 2). The
//! other stock route, prescribed kinematic multibody joints, moves the anchor exactly but the
//! pendulum does not feel its acceleration (0.33 rad off). The tests assert that current
//! behaviour, so that a rapier upgrade that fixes or changes it fails them and the anchor-frame
//! workaround can be revisited.

use super::*;

const DT: f64 = 1e-3;

/// The multibody chain at `initial`, with a fixed root (the solver's) or a kinematic one.
fn chain(p: &Params, initial: State, kinematic_root: bool) -> Rig {
    let config = EngineConfig::rapier(StringModel::Multibody, crate::spec::Precision::F64, DT, 4);
    let gr = crate::model::Groups::new(p);
    let grid = crate::spec::TimeGrid {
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
        let o = observe(&rig, p, t, [last[0], last[1]]);
        let x = [o.angles[0], o.angles[1], o.rates[0], o.rates[1]];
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
    // docs/engine.md measured 2.49 s against 3.51 s (a factor of about sqrt 2).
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
        string: StringModel::Multibody,
        anchor_frame: false,
        fixed_anchor: false,
    };
    let samples = (seconds / 0.05).round() as usize;
    let grid = crate::spec::TimeGrid {
        sample_s: 0.05,
        n_intervals: samples,
    };
    let spec = crate::spec::SolverSpec::Reference(crate::spec::Tolerances {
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
    let (mut stray, mut worst, mut last_angles) = (0.0_f64, 0.0_f64, [x0[0], x0[1]]);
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
            let x = observe(&rig, &p, (k + 1) as f64 * DT, last_angles).angles;
            last_angles = x;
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
    eprintln!("prescribed kinematic anchor: strays {stray:.2e} m, max angle error {worst:.3e} rad");
    assert!(stray < 1e-5, "the anchor left the ellipse by {stray} m");
    assert!(
        worst > 0.05,
        "angle error {worst}: prescribed kinematic joints may work now"
    );
}

/// The 1-D rig of `examples/rapier_rope_release.rs`: a unit mass on a rope of length 1 m
/// straight below a kinematic anchor at y = -b cos wt, with b w^2 = 16.85 > g. Returns the
/// first time the rope's limit impulse reads zero and, over the taut phase from the second step
/// to 0.3 s, the largest |written-back impulse / substep - m (g + b w^2 cos wt)| (N).
fn vertical_rope(dt: f64, substeps: usize) -> (f64, f64) {
    let (g, b, w, l) = (9.81, 0.6, 5.3, 1.0);
    let anchor = |t: f64| v(0.0, -b * (w * t).cos());
    let mut world = world(
        &Params {
            g,
            l,
            h: 1.0,
            m: 1.0,
            j: 1.0,
            a: 0.0,
            b,
            omega: w,
        },
        dt,
        substeps,
    );
    let top = world.insert_body(
        RigidBodyBuilder::kinematic_position_based()
            .translation(anchor(0.0))
            .can_sleep(false),
    );
    let body = world.insert_body(
        RigidBodyBuilder::dynamic()
            .translation(anchor(0.0) - v(0.0, l))
            .additional_mass_properties(MassProperties::new(Vector::ZERO, 1.0, 1.0))
            .can_sleep(false),
    );
    let rope = world.insert_impulse_joint(
        top,
        body,
        RopeJointBuilder::new(r(l)).contacts_enabled(false).build(),
    );
    let (mut released, mut worst) = (f64::NAN, 0.0_f64);
    for k in 1..=(0.5 / dt).round() as usize {
        let t = k as f64 * dt;
        world.bodies[top].set_next_kinematic_position(Pose::from_translation(anchor(t)));
        world.step();
        let impulse = world.impulse_joints.get(rope).unwrap().data.limits[JointAxis::LinX as usize]
            .impulse as f64;
        if released.is_nan() && impulse <= 0.0 {
            released = t;
        }
        // The first step starts the anchor from rest, so its impulse is no tension reading.
        if k > 1 && t < 0.3 {
            let exact = g + b * w * w * (w * t).cos();
            worst = worst.max((impulse * substeps as f64 / dt - exact).abs());
        }
    }
    (released, worst)
}

#[test]
fn a_rope_under_a_kinematic_anchor_lets_go_early_when_a_step_has_substeps() {
    // A kinematic body's velocity is its step's chord, the same in every substep, so the change
    // of anchor velocity lands in a step's first substep; when the anchor accelerates downward
    // the rope would have to push there, and it slackens before its tension is due to turn
    // negative at t* = acos(-g / (b w^2)) / w = 0.41359 s. Measured: 1 substep at dt = 1 ms
    // lets go at 0.41500 (1.4 ms late) and at 0.25 ms at 0.41400; 4 substeps at 1 ms let go
    // at 0.36800, 45.6 ms early (f32: 0.37000). The same substep length with the anchor
    // updated once per substep lets go on time: the cause is the per-step anchor.
    let exact = (-9.81_f64 / (0.6 * 5.3 * 5.3)).acos() / 5.3;
    let (one, _) = vertical_rope(1e-3, 1);
    let (fine, _) = vertical_rope(2.5e-4, 1);
    let (four, _) = vertical_rope(1e-3, 4);
    eprintln!(
        "t* {exact:.5}: 1 substep {one:.5}, 1 substep at dt/4 {fine:.5}, 4 substeps {four:.5}"
    );
    assert!((one - exact).abs() <= 2e-3);
    // In f32 the single substep at dt/4 lets go at 0.39725 s: the impulse near zero is below
    // f32's resolution there, so the on-time release is asserted in f64 only.
    if std::mem::size_of::<Real>() == 8 {
        assert!((fine - exact).abs() <= 1e-3);
    }
    assert!(
        exact - four >= 0.03,
        "4 substeps let go at {four}, t* = {exact}"
    );
}

#[test]
fn the_written_back_joint_impulse_is_the_last_substeps() {
    // rapier writes back each joint's impulse of the last substep only. Over a taut phase with
    // a vertically accelerating kinematic anchor that impulse, over the substep, misses the
    // anchor's acceleration, which the first substep takes up: measured max deviation from
    // m (g + b w^2 cos wt) 16.85 N = m b w^2 at 4 substeps, 0.089 N at 1 substep (f32: 17.8
    // and 0.167 N). This is why
    // the adapter reads the tension from the body's momentum over the step instead.
    let (_, one) = vertical_rope(1e-3, 1);
    let (_, four) = vertical_rope(1e-3, 4);
    eprintln!(
        "last-substep impulse / substep vs the tension: 1 substep {one:.3} N, 4 substeps {four:.3} N"
    );
    assert!(four >= 0.9 * 0.6 * 5.3 * 5.3, "{four}");
    assert!(one <= 0.1 * four, "{one}");
}
