//! A plain MuJoCo reproduction, using only `mujoco-rs` (nothing of solidpend), of the energy
//! that MuJoCo's semi-implicit `Euler` integrator loses on a conservative planar double
//! pendulum: one body on two hinges about -Y (hinge A at the world origin, hinge B at l = 1 m
//! below it along the body's frame), mass 1 kg and inertia J = 0.1 kg m^2 about its centre of
//! mass, which lies h = 0.5 m beyond hinge B; gravity 9.81 m/s^2, no contacts, no damping, no
//! armature, no actuators, released at rest at theta = 0.3 rad (hinge A) and phi = -0.2 rad
//! (the body's absolute angle, hinge B = phi - theta). It integrates 60 s with `Euler` at dt =
//! 1e-3, 1e-4, 1e-5 s, with `implicitfast` and `implicit` at the same steps, and with `RK4`
//! at 1e-3 and 1e-4, and prints for each run E(30) - E(0) and E(60) - E(0) (J) from
//! MuJoCo's own `mj_energyPos` + `mj_energyVel` (`<flag energy="enable"/>`), the same change
//! from the body's centre-of-mass position and 6D velocity as MuJoCo reports them (a
//! cross-check of the energy function), and the change as a fraction of the oscillation
//! energy E(0) - E_rest.
//! A control model, a single compound pendulum (one hinge, so a constant mass matrix and a
//! separable Hamiltonian, on which semi-implicit Euler is symplectic), runs with `Euler` at
//! the same steps. It ends with a conclusion computed from the numbers: the order in dt of
//! the double pendulum's loss, whether it grows with time, and the control's.
//!
//! `deploy/mujoco/fetch.sh && cargo run --release --features mujoco --example mujoco_euler_energy`

use std::time::Instant;

use mujoco_rs::mujoco_c::{self as mj, _mjtObjBase, mjLogMessage, mjtLogLevel};
use mujoco_rs::wrappers::{MjData, MjModel};

const L: f64 = 1.0;
const H: f64 = 0.5;
const M: f64 = 1.0;
const J: f64 = 0.1;
const G: f64 = 9.81;
const THETA0: f64 = 0.3;
const PHI0: f64 = -0.2;
const T_END: f64 = 60.0;

/// The two models: the double pendulum, and the single-hinge control.
#[derive(Clone, Copy, PartialEq)]
enum Model {
    Double,
    Single,
}

/// The MJCF: the body at rest hangs along -Z; hinges about -Y, so that a positive angle is
/// counter-clockwise in MuJoCo's (X, Z) plane. The inertia (J/2, J, J/2) satisfies MuJoCo's
/// triangle inequality; only J, about Y, enters the planar motion.
fn xml(model: Model, integrator: &str, dt: f64) -> String {
    let hinge_b = match model {
        Model::Double => format!(r#"<joint type="hinge" axis="0 -1 0" pos="0 0 {}"/>"#, -L),
        Model::Single => String::new(),
    };
    format!(
        r#"<mujoco model="planar double pendulum">
  <option timestep="{dt}" integrator="{integrator}" gravity="0 0 {neg_g}">
    <flag contact="disable" energy="enable"/>
  </option>
  <worldbody>
    <body>
      <joint type="hinge" axis="0 -1 0" pos="0 0 0"/>
      {hinge_b}
      <inertial pos="0 0 {com}" mass="{M}" diaginertia="{half} {J} {half}"/>
    </body>
  </worldbody>
</mujoco>"#,
        neg_g = -G,
        com = -(L + H),
        half = 0.5 * J,
    )
}

/// MuJoCo's messages, instead of its default handler (which appends warnings to
/// `MUJOCO_LOG.TXT` in the working folder). Warnings are printed, information (the model's
/// compile time) is not; an error is fatal for MuJoCo and a Rust panic may not unwind
/// through its frames, so it exits.
unsafe extern "C" fn log_handler(message: *const mjLogMessage) {
    // SAFETY: MuJoCo passes a valid message for the duration of the call.
    let message = unsafe { &*message };
    match message.level() {
        mjtLogLevel::mjLOG_ERROR => {
            eprintln!("MuJoCo error: {}", message.subject());
            std::process::exit(1);
        }
        mjtLogLevel::mjLOG_WARNING => eprintln!("MuJoCo warning: {}", message.subject()),
        _ => {}
    }
}

/// The total energy (J) after `mj_forward`: MuJoCo's own (potential + kinetic), and the
/// same from the body's centre of mass (xipos) and its 6D velocity at the centre of mass in
/// world orientation (mj_objectVelocity): m g z + m |v|^2 / 2 + J w_y^2 / 2.
fn energies(data: &mut MjData<Box<MjModel>>) -> (f64, f64) {
    data.forward();
    data.energy_pos();
    data.energy_vel();
    let [pot, kin] = *data.energy();
    let c = data.xipos()[1];
    let v = data.object_velocity(_mjtObjBase::mjOBJ_BODY, 1, false);
    assert!(
        v[0] == 0.0 && v[2] == 0.0 && c[1] == 0.0,
        "the motion is planar"
    );
    let lin2 = v[3] * v[3] + v[4] * v[4] + v[5] * v[5];
    let body = M * G * c[2] + 0.5 * M * lin2 + 0.5 * J * v[1] * v[1];
    (pot + kin, body)
}

/// One run's result: E(30) - E(0) and E(60) - E(0) from MuJoCo and from the body, and the
/// oscillation energy E(0) - E_rest.
struct Run {
    model: Model,
    integrator: &'static str,
    dt: f64,
    de_half: f64,
    de_mj: f64,
    de_body: f64,
    e_osc: f64,
    seconds: f64,
}

fn run(model: Model, integrator: &'static str, dt: f64) -> Run {
    let m = MjModel::from_xml_string(&xml(model, integrator, dt)).expect("MuJoCo loads the model");
    let mut data = MjData::new(Box::new(m));
    match model {
        Model::Double => data.qpos_mut().copy_from_slice(&[THETA0, PHI0 - THETA0]),
        Model::Single => data.qpos_mut()[0] = THETA0,
    }
    let (e0, e0_body) = energies(&mut data);
    // At rest hanging straight down: the centre of mass at -(l + h).
    let e_osc = e0 + M * G * (L + H);
    let steps = (T_END / dt).round() as usize;
    let start = Instant::now();
    let mut e_half = f64::NAN;
    for k in 1..=steps {
        data.step();
        if 2 * k == steps {
            e_half = energies(&mut data).0;
        }
    }
    let seconds = start.elapsed().as_secs_f64();
    let (e1, e1_body) = energies(&mut data);
    assert!(
        e1.is_finite(),
        "{integrator} at dt {dt}: the state is not finite"
    );
    Run {
        model,
        integrator,
        dt,
        de_half: e_half - e0,
        de_mj: e1 - e0,
        de_body: e1_body - e0_body,
        e_osc,
        seconds,
    }
}

/// The double pendulum's 2x2 mass matrix at the initial state, with no armature: its
/// determinant and condition number, to show it is regular.
fn mass_matrix_check() {
    let m = MjModel::from_xml_string(&xml(Model::Double, "Euler", 1e-3)).expect("model");
    let mut data = MjData::new(Box::new(m));
    data.qpos_mut().copy_from_slice(&[THETA0, PHI0 - THETA0]);
    data.forward();
    let mut mm = [0.0; 4];
    // SAFETY: a valid model and its data after mj_forward; nv = 2, so 4 entries.
    unsafe { mj::mj_fullM(data.model().ffi(), data.ffi(), mm.as_mut_ptr()) };
    let det = mm[0] * mm[3] - mm[1] * mm[2];
    let (tr, disc) = (
        mm[0] + mm[3],
        ((mm[0] - mm[3]).powi(2) + 4.0 * mm[1] * mm[2]).sqrt(),
    );
    let cond = (tr + disc) / (tr - disc);
    println!(
        "mass matrix at t = 0 (no armature): [[{:.6}, {:.6}], [{:.6}, {:.6}]] kg m^2, \
         det {det:.6}, condition {cond:.2}: regular",
        mm[0], mm[1], mm[2], mm[3]
    );
}

fn main() {
    // SAFETY: set once before any model is loaded; the function lives for the whole program.
    unsafe { mj::mju_setLogHandler(Some(log_handler)) };
    // SAFETY: mj_versionString returns a static NUL-terminated string.
    let version = unsafe { std::ffi::CStr::from_ptr(mj::mj_versionString()) };
    println!("MuJoCo {}", version.to_string_lossy());
    mass_matrix_check();
    let mut runs = Vec::new();
    for integrator in ["Euler", "implicitfast", "implicit"] {
        for dt in [1e-3, 1e-4, 1e-5] {
            runs.push(run(Model::Double, integrator, dt));
        }
    }
    runs.push(run(Model::Double, "RK4", 1e-3));
    runs.push(run(Model::Double, "RK4", 1e-4));
    for dt in [1e-3, 1e-4, 1e-5] {
        runs.push(run(Model::Single, "Euler", dt));
    }
    println!(
        "{:<7} {:<13} {:>7} {:>13} {:>13} {:>13} {:>11} {:>8} {:>6}",
        "model",
        "integrator",
        "dt (s)",
        "E(30)-E(0)",
        "E(60)-E(0)",
        "(from body)",
        "/ E_osc",
        "E_osc",
        "run s"
    );
    for r in &runs {
        println!(
            "{:<7} {:<13} {:>7.0e} {:>13.4e} {:>13.4e} {:>13.4e} {:>11.3e} {:>8.5} {:>6.2}",
            match r.model {
                Model::Double => "double",
                Model::Single => "single",
            },
            r.integrator,
            r.dt,
            r.de_half,
            r.de_mj,
            r.de_body,
            r.de_mj / r.e_osc,
            r.e_osc,
            r.seconds
        );
    }
    let find = |model: Model, integrator: &str, dt: f64| {
        runs.iter()
            .find(|r| r.model == model && r.integrator == integrator && r.dt == dt)
            .expect("a run")
    };
    let order = |model: Model, integrator: &str, dt_a: f64, dt_b: f64| {
        (find(model, integrator, dt_a).de_mj / find(model, integrator, dt_b).de_mj)
            .abs()
            .log10()
            / (dt_a / dt_b).log10()
    };
    let cross = runs
        .iter()
        .map(|r| (r.de_mj - r.de_body).abs())
        .fold(0.0, f64::max);
    let euler_runs = || {
        runs.iter()
            .filter(|r| r.model == Model::Double && r.integrator == "Euler")
    };
    let loses = if euler_runs().all(|r| r.de_mj < 0.0) {
        "loses energy at every dt"
    } else {
        "does not lose energy at every dt"
    };
    let growth: Vec<String> = euler_runs()
        .map(|r| format!("{:.2}", r.de_mj / r.de_half))
        .collect();
    let fast = euler_runs()
        .map(|r| (find(Model::Double, "implicitfast", r.dt).de_mj / r.de_mj - 1.0).abs())
        .fold(0.0, f64::max);
    let fast = if fast == 0.0 {
        "gives energies bit-identical to Euler's".to_string()
    } else {
        format!("gives Euler's energies to a relative {fast:.1e}")
    };
    let single = find(Model::Single, "Euler", 1e-3);
    let double = find(Model::Double, "Euler", 1e-3);
    let implicit =
        find(Model::Double, "implicit", 1e-5).de_mj / find(Model::Double, "Euler", 1e-5).de_mj;
    println!(
        "conclusion: double pendulum, Euler {loses}, of order {:.2} (dt 1e-3 -> 1e-4) and \
         {:.2} (1e-4 -> 1e-5) in dt, and E(60) - E(0) is {} x E(30) - E(0) at dt 1e-3, \
         1e-4, 1e-5 (2 = a steady drift); implicitfast {fast}; implicit changes the \
         energy by {implicit:.3} x Euler's at dt 1e-5; RK4 at 1e-3: {:.1e} J. Control (one \
         hinge, constant mass matrix), Euler at 1e-3: {:.1e} J over 60 s ({:.1e} J at 30 s), \
         {:.1e} of the double pendulum's change. MuJoCo's energy and the body's agree to \
         {cross:.1e} J.",
        order(Model::Double, "Euler", 1e-3, 1e-4),
        order(Model::Double, "Euler", 1e-4, 1e-5),
        growth.join(", "),
        find(Model::Double, "RK4", 1e-3).de_mj,
        single.de_mj,
        single.de_half,
        (single.de_mj / double.de_mj).abs(),
    );
}
