//! The MuJoCo adapter (`mujoco-rk4`, `mujoco-euler`; cargo feature `mujoco`, MuJoCo 3.17.0
//! through `mujoco-rs`). It builds one MJCF model, steps it with MuJoCo's RK4 or semi-implicit
//! Euler, and reads the body back for [`neutral`]. `docs/mujoco.md` gives the measurements
//! behind each choice below.
//!
//! The model is one body with four joints, in order: a slide along X and a slide along Z (the
//! anchor O1), a hinge at O1 (theta: the string, rigid by construction), and a hinge at O2 (the
//! body's rotation relative to the string, phi - theta). MuJoCo is 3D and Z up: the paper's
//! plane is MuJoCo's XZ plane, engine (X, Y_up) = MuJoCo (X, Z), and the hinges turn about -Y
//! so that a positive angle is counter-clockwise in (X, Z), as theta and phi are in (X, Y_up).
//! Four joints move a planar rigid body that has three degrees of freedom (the string is
//! massless), so the mass matrix is singular; `armature` on the two slides makes it regular,
//! and the control hook below compensates the armature exactly.
//!
//! The anchor is prescribed: MuJoCo calls the process-global `mjcb_control` at every stage of
//! its RK4 (and once per Euler step) with that stage's time and state. There [`control`] sets
//! the slides' applied forces so that their accelerations are the ellipse's at that time, from
//! the full mass matrix and the bias and passive forces. The hook is global with no user
//! pointer, so each model carries its own (a, b, w) in `mjData.userdata`; after each step the
//! slides' position and velocity are set back on the ellipse.

use std::ffi::CStr;
use std::sync::Once;

use mujoco_rs::mujoco_c::{self as mj, mjData, mjLogMessage, mjModel, mjtLogLevel, mjtWarning};
use mujoco_rs::wrappers::{MjData, MjModel};

use crate::error::SolveError;
use crate::model::{Params, State};
use crate::solvers::engine::neutral::{
    self, Rates, Reading, Stepping, anchor_at, anchor_velocity, com_velocity,
};
use crate::solvers::{Cost, Problem, Samples};
use crate::spec::{EngineConfig, Integrator, SolverSpec};

/// The MuJoCo release the bindings were generated for; any other is refused at load.
pub const MUJOCO_VERSION: &str = "3.17.0";

/// How the rates are read, per integrator. RK4's step ends on the state it integrates, so
/// its generalized velocities are the rates at the sample instant (`Raw`); semi-implicit
/// Euler's position update uses the new velocity, which is therefore centred half a step
/// early, and the central difference of the angles is the better rate (`Central`). Measured
/// on the first 20 s, max |theta_dot error| against the reference at rtol 1e-14, at dt 1e-3,
/// 5e-4, 2.5e-4:
///
/// | run | Raw | Central |
/// |---|---|---|
/// | rk4, moderate | 3.4e-9, 2.1e-10, 1.3e-11 (order 4.0) | 1.4e-6, 3.6e-7, 8.9e-8 (order 2.0) |
/// | rk4, paper-h200 | 2.5e-13, 2.3e-13, 1.3e-13 (round-off) | 3.1e-10, 7.6e-11, 1.9e-11 |
/// | euler, moderate | 5.7e-4, 2.8e-4, 1.4e-4 | 3.0e-4, 1.3e-4, 6.3e-5 |
/// | euler, paper-h200 | 1.2e-6, 5.9e-7, 2.9e-7 | 7.9e-10, 2.2e-10, 7.0e-11 |
fn rates(integrator: Integrator) -> Rates {
    match integrator {
        Integrator::Rk4 => Rates::Raw,
        Integrator::Euler => Rates::Central,
    }
}

/// The armature (kg) on each slide, as a multiple of the body's mass: it only makes the mass
/// matrix regular (the hook cancels it), and a value of the body's own mass keeps that matrix
/// as well conditioned as the body's.
const ARMATURE_PER_MASS: f64 = 1.0;

/// Runs MuJoCo over the problem's grid.
pub(super) fn simulate(
    problem: &Problem,
    config: &EngineConfig,
    out: &mut dyn Samples,
) -> Result<Cost, SolveError> {
    let solver = SolverSpec::Engine(*config).id().to_string();
    let fail = |t_s: f64, message: String| SolveError::Failed {
        solver: solver.clone(),
        t_s,
        message,
    };
    let mut rig = Rig::new(problem.params, &problem.initial, config).map_err(|m| fail(0.0, m))?;
    let how = Stepping {
        solver: &solver,
        dt_s: config.dt_s,
        substeps: 1,
        rates: rates(config.integrator),
    };
    let result = neutral::run(&mut rig, problem, how, out);
    // A MuJoCo warning (its accelerations, positions or velocities no longer finite) makes
    // every later reading NaN, which the loop reports at the next sample; say MuJoCo's reason.
    match (result, rig.fault) {
        (Err(SolveError::Failed { t_s, .. }), Some((at, warning))) => {
            Err(fail(t_s, format!("MuJoCo warned at t = {at} s: {warning}")))
        }
        (result, _) => result,
    }
}

/// The MJCF model of the pendulum (`integrator` is MuJoCo's name, `RK4` or `Euler`).
pub fn model_xml(p: &Params, dt_s: f64, integrator: &str) -> String {
    // Rust's `{}` for f64 is the shortest text that reads back to the same double, and MuJoCo
    // reads it with strtod: every number reaches MuJoCo exactly.
    let armature = ARMATURE_PER_MASS * p.m;
    let (l, g, m, j) = (p.l, p.g, p.m, p.j);
    let com = -(p.l + p.h);
    let half = 0.5 * p.j;
    format!(
        r#"<mujoco model="solidpend">
  <size nuserdata="3"/>
  <option timestep="{dt_s}" integrator="{integrator}" gravity="0 0 {neg_g}">
    <flag contact="disable" autoreset="disable"/>
  </option>
  <worldbody>
    <body name="pendulum">
      <joint name="x" type="slide" axis="1 0 0" armature="{armature}"/>
      <joint name="z" type="slide" axis="0 0 1" armature="{armature}"/>
      <joint name="theta" type="hinge" axis="0 -1 0" pos="0 0 0"/>
      <joint name="phi_rel" type="hinge" axis="0 -1 0" pos="0 0 {neg_l}"/>
      <inertial pos="0 0 {com}" mass="{m}" diaginertia="{half} {j} {half}"/>
    </body>
  </worldbody>
</mujoco>"#,
        neg_g = -g,
        neg_l = -l,
    )
}

/// Checks the library's version, routes MuJoCo's messages away from the working folder, and
/// installs the control hook: once per process, before any model is loaded.
pub fn init() -> Result<(), String> {
    // SAFETY: mj_versionString returns a static NUL-terminated string.
    let version = unsafe { CStr::from_ptr(mj::mj_versionString()) }
        .to_str()
        .unwrap_or("(not UTF-8)");
    if version != MUJOCO_VERSION {
        return Err(format!(
            "the MuJoCo library loaded is {version}, but mujoco-rs 7.0.0 needs exactly \
             {MUJOCO_VERSION}: run `deploy/mujoco/fetch.sh` and rebuild with `--features mujoco`"
        ));
    }
    static HOOKS: Once = Once::new();
    HOOKS.call_once(|| {
        // SAFETY: both are MuJoCo globals written once, here, before any model of this process
        // is stepped (every caller passes this Once first); the functions are valid for the
        // whole program.
        unsafe {
            mj::mju_setLogHandler(Some(log_handler));
            mj::mjcb_control = Some(control);
        }
    });
    Ok(())
}

/// The anchor's position, velocity and acceleration in MuJoCo's (X, Z) at `t` for the
/// ellipse O1 = (a sin wt, -b cos wt) (engine Y up): what [`anchor_at`] and [`anchor_velocity`]
/// give, with the acceleration the hook needs.
fn ellipse(a: f64, b: f64, w: f64, t: f64) -> [[f64; 2]; 3] {
    let (s, c) = (w * t).sin_cos();
    let w2 = w * w;
    [
        [a * s, -b * c],
        [a * w * c, b * w * s],
        [-a * w2 * s, b * w2 * c],
    ]
}

/// The control hook, for every model of the process: a model of this adapter (four degrees
/// of freedom and three user numbers) gets the slides' forces that make their accelerations
/// the ellipse's at `d.time`; any other model is left alone.
///
/// With M the full mass matrix (armature included), f = qfrc_passive - qfrc_bias, s the slides
/// and r the two hinges: M_rr q''_r = f_r - M_rs a_s gives the hinges' accelerations under the
/// prescribed a_s, and u_s = M_ss a_s + M_sr q''_r - f_s is the force that makes MuJoCo's own
/// solve return a_s for the slides. The armature is in M_ss alone, so it enters u_s only.
unsafe extern "C" fn control(m: *const mjModel, d: *mut mjData) {
    // SAFETY: MuJoCo calls the hook with a valid model and its data, during mj_forward's
    // actuation stage, after the mass matrix, qfrc_bias and qfrc_passive of this stage are
    // computed; the arrays have nv = 4 and nuserdata = 3 entries (checked first).
    unsafe {
        let (m, d) = (&*m, &mut *d);
        if m.nv != 4 || m.nuserdata != 3 {
            return;
        }
        let user = std::slice::from_raw_parts(d.userdata, 3);
        let [_, _, acc] = ellipse(user[0], user[1], user[2], d.time);
        let mut mm = [0.0; 16];
        mj::mj_fullM(m, d, mm.as_mut_ptr());
        let bias = std::slice::from_raw_parts(d.qfrc_bias, 4);
        let passive = std::slice::from_raw_parts(d.qfrc_passive, 4);
        let f: [f64; 4] = std::array::from_fn(|i| passive[i] - bias[i]);
        let at = |i: usize, j: usize| mm[4 * i + j];
        let rhs: [f64; 2] =
            std::array::from_fn(|k| f[k + 2] - at(k + 2, 0) * acc[0] - at(k + 2, 1) * acc[1]);
        let det = at(2, 2) * at(3, 3) - at(2, 3) * at(3, 2);
        let qr = [
            (at(3, 3) * rhs[0] - at(2, 3) * rhs[1]) / det,
            (at(2, 2) * rhs[1] - at(3, 2) * rhs[0]) / det,
        ];
        let applied = std::slice::from_raw_parts_mut(d.qfrc_applied, 4);
        for s in 0..2 {
            applied[s] =
                at(s, 0) * acc[0] + at(s, 1) * acc[1] + at(s, 2) * qr[0] + at(s, 3) * qr[1] - f[s];
        }
        applied[2] = 0.0;
        applied[3] = 0.0;
    }
}

/// MuJoCo's one log handler, replacing its default (which prints and appends to
/// `MUJOCO_LOG.TXT` in the working folder). Warnings are not printed: the adapter reads each
/// data's warning counters after every step and turns them into a [`SolveError`]; a model's
/// load error comes back in mj_loadXML's error buffer. An error is MuJoCo's internal fatal
/// condition (an allocation failure, a corrupt model), after which it must not continue: the
/// handler may not return, and a Rust panic cannot cross this `extern "C"` frame, so it prints
/// the message and exits with code 1, as MuJoCo's own handler does.
unsafe extern "C" fn log_handler(message: *const mjLogMessage) {
    // SAFETY: MuJoCo passes a valid message for the duration of the call.
    let message = unsafe { &*message };
    if message.level() == mjtLogLevel::mjLOG_ERROR {
        eprintln!("MuJoCo error: {}", message.subject());
        std::process::exit(1);
    }
}

/// A loaded model and its data, and the anchor's ellipse.
struct Rig {
    data: MjData<Box<MjModel>>,
    /// The scenario's parameters (l and h for the kinematics).
    p: Params,
    /// The first warning MuJoCo raised (time, s, and which), after which readings are NaN.
    fault: Option<(f64, &'static str)>,
}

impl Rig {
    /// The model at the problem's initial state `x0`, anchor on the ellipse at t = 0.
    fn new(p: &Params, x0: &State, config: &EngineConfig) -> Result<Rig, String> {
        init()?;
        let integrator = match config.integrator {
            Integrator::Rk4 => "RK4",
            Integrator::Euler => "Euler",
        };
        let model = MjModel::from_xml_string(&model_xml(p, config.dt_s, integrator))
            .map_err(|e| format!("MuJoCo refused the model: {e}"))?;
        let mut data = MjData::new(Box::new(model));
        data.userdata_mut().copy_from_slice(&[p.a, p.b, p.omega]);
        let (o1, v1) = (anchor_at(p, 0.0), anchor_velocity(p, 0.0));
        let [theta, phi, theta_dot, phi_dot] = *x0;
        data.qpos_mut()
            .copy_from_slice(&[o1[0], o1[1], theta, phi - theta]);
        data.qvel_mut()
            .copy_from_slice(&[v1[0], v1[1], theta_dot, phi_dot - theta_dot]);
        Ok(Rig {
            data,
            p: *p,
            fault: None,
        })
    }
}

/// The warnings that mean the state is no longer finite (MuJoCo would reset it, but the model
/// disables `autoreset`).
const STATE_WARNINGS: [(mjtWarning, &str); 3] = [
    (
        mjtWarning::mjWARN_BADQACC,
        "accelerations not finite or too large",
    ),
    (
        mjtWarning::mjWARN_BADQVEL,
        "velocities not finite or too large",
    ),
    (
        mjtWarning::mjWARN_BADQPOS,
        "positions not finite or too large",
    ),
];

impl neutral::World for Rig {
    fn step(&mut self, p: &Params, t: f64, t_next: f64) {
        // The step starts at exactly t (MuJoCo's own clock would sum dt's rounding).
        self.data.set_time(t);
        self.data.step();
        if self.fault.is_none() {
            let warnings = self.data.warning();
            self.fault = STATE_WARNINGS
                .iter()
                .find(|(w, _)| warnings[*w as usize].number > 0)
                .map(|&(_, what)| (t, what));
        }
        // Back on the ellipse: RK4 integrates the prescribed acceleration to O(dt^5), Euler
        // to O(dt^2) a step; the hinges' dynamics do not depend on the slides' position or
        // velocity (no Coriolis term from a translation), so this only makes O1 exact.
        let (o1, v1) = (anchor_at(p, t_next), anchor_velocity(p, t_next));
        self.data.qpos_mut()[..2].copy_from_slice(&o1);
        self.data.qvel_mut()[..2].copy_from_slice(&v1);
    }

    fn read(&self) -> Reading {
        if self.fault.is_some() {
            return Reading {
                o2: [f64::NAN; 2],
                angle: f64::NAN,
                v_com: [f64::NAN; 2],
                omega: f64::NAN,
                slack: None,
            };
        }
        let (q, v) = (self.data.qpos(), self.data.qvel());
        let (theta, phi) = (q[2], q[2] + q[3]);
        let (theta_dot, phi_dot) = (v[2], v[2] + v[3]);
        // The body's pose and velocity from the generalized coordinates, by the model's own
        // kinematics (the tests check them against MuJoCo's xpos and cvel).
        let (st, ct) = theta.sin_cos();
        let l = self.p.l;
        Reading {
            o2: [q[0] + l * st, q[1] - l * ct],
            angle: phi,
            v_com: com_velocity(&self.p, &[theta, phi, theta_dot, phi_dot], [v[0], v[1]]),
            omega: phi_dot,
            slack: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solvers::engine::neutral::World;
    use crate::spec::SolverId;
    use mujoco_rs::mujoco_c::_mjtObjBase;

    fn rig(p: &Params, x: &State) -> Rig {
        let config = EngineConfig::new(SolverId::MujocoRk4.engine_model().unwrap(), 1e-3, 1);
        Rig::new(p, x, &config).unwrap()
    }

    use crate::solvers::engine::cases::MODERATE;

    #[test]
    fn the_reading_is_mujocos_own_kinematics() {
        // The adapter reads the body from the generalized coordinates by the geometry it put in
        // the model; MuJoCo's own forward kinematics (centre of mass xipos, and the body's 6D
        // velocity at it) must give the same pose and velocity, so the axes' signs, the hinge
        // pivots and the centre of mass are where the adapter thinks they are.
        let x = [0.3, -0.7, 1.1, -0.4];
        let mut rig = rig(&MODERATE, &x);
        rig.data.forward();
        let r = rig.read();
        let c = rig.data.xipos()[1];
        let (sp, cp) = x[1].sin_cos();
        let c_read = [r.o2[0] + MODERATE.h * sp, r.o2[1] - MODERATE.h * cp];
        let v = rig.data.object_velocity(_mjtObjBase::mjOBJ_BODY, 1, false);
        // Rounding of a few operations on O(1) numbers.
        let tol = 1e-13;
        assert!((c[0] - c_read[0]).abs() < tol && (c[2] - c_read[1]).abs() < tol && c[1] == 0.0);
        // MuJoCo's angular velocity about +Y is minus the in-plane one (the hinges turn about -Y).
        assert!((v[1] + r.omega).abs() < tol && v[0] == 0.0 && v[2] == 0.0);
        assert!((v[3] - r.v_com[0]).abs() < tol && (v[5] - r.v_com[1]).abs() < tol);
        // phi = theta + (phi - theta) and its rate, to rounding.
        assert!((r.angle - x[1]).abs() < tol && (r.omega - x[3]).abs() < tol);
    }

    #[test]
    fn the_hook_prescribes_the_anchors_acceleration() {
        // After mj_forward the slides' accelerations are the ellipse's at that time (the hook
        // ran), to the rounding of a 4x4 solve; and the ellipse is the neutral layer's.
        let mut rig = rig(&MODERATE, &[0.3, -0.7, 1.1, -0.4]);
        let t = 0.37;
        rig.data.set_time(t);
        rig.data.forward();
        let [o, v, a] = ellipse(MODERATE.a, MODERATE.b, MODERATE.omega, t);
        let [ax, ay] = MODERATE.anchor_acceleration(t);
        assert_eq!(o, anchor_at(&MODERATE, t));
        assert_eq!(v, anchor_velocity(&MODERATE, t));
        assert!((a[0] - ax).abs() < 1e-15 && (a[1] + ay).abs() < 1e-15);
        let qacc = rig.data.qacc();
        assert!(
            (qacc[0] - a[0]).abs() < 1e-12 && (qacc[1] - a[1]).abs() < 1e-12,
            "{qacc:?}"
        );
    }

    #[test]
    fn mujoco_writes_nothing_into_the_working_folder() {
        // A MuJoCo warning (here: the state made NaN) goes to the adapter's handler, not to
        // MUJOCO_LOG.TXT; the step's warning counter turns it into a fault.
        let mut rig = rig(&MODERATE, &[0.3, -0.7, 1.1, -0.4]);
        rig.data.qvel_mut()[2] = f64::NAN;
        rig.step(&MODERATE, 0.0, 1e-3);
        assert!(rig.fault.is_some());
        assert!(rig.read().angle.is_nan());
        assert!(!std::path::Path::new("MUJOCO_LOG.TXT").exists());
    }
}
