//! MuJoCo's cost per step through solidpend (`mujoco-rk4`, with everything the engine-neutral
//! layer does around each step) and through bare MuJoCo stepping the same model (the same
//! MJCF, the same anchor hook, nothing read back but the final angle), each the best of 7
//! runs of 10 s of moderate.toml at dt = 1 ms. Prints one JSON object:
//! `{"engine":"mujoco","wrapped_us_per_step":..,"bare_us_per_step":..}`.
//!
//! `deploy/mujoco/fetch.sh && cargo run --release --features mujoco --example baseline_mujoco`

use std::hint::black_box;
use std::time::Instant;

use mujoco_rs::mujoco_c::{self as mj, mjData, mjModel};
use mujoco_rs::wrappers::{MjData, MjModel};
use solidpend::analysis;
use solidpend::model::Params;
use solidpend::scenario::Scenario;
use solidpend::solvers;
use solidpend::spec::{EngineConfig, SolverId, SolverSpec};

const DT_S: f64 = 1e-3;
const STEPS: usize = 10_000;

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
    .unwrap();
    let mp = analysis::prepare(moderate, Some(&[])).unwrap();
    let mut problem = mp.problem();
    problem.grid.n_intervals = 200; // 10 s at time.sample = 0.05
    let model = SolverId::MujocoRk4.engine_model().unwrap();
    let spec = SolverSpec::Engine(EngineConfig::new(model, DT_S, 1));
    let wrapped = best(7, || {
        black_box(solvers::run(&spec, &problem).unwrap());
    }) / STEPS as f64;
    // Installed after the wrapped runs, replacing solidpend's hook (the same computation).
    // SAFETY: no other thread uses MuJoCo; the function lives for the whole program.
    unsafe { mj::mjcb_control = Some(anchor_hook) };
    let p = mp.scenario.params;
    let bare = best(7, || {
        black_box(bare_mujoco(&p, STEPS));
    }) / STEPS as f64;
    let report = serde_json::json!({
        "engine": "mujoco",
        "wrapped_us_per_step": wrapped * 1e6,
        "bare_us_per_step": bare * 1e6,
    });
    println!("{report}");
}

/// The same model with MuJoCo's API alone: the slides on the ellipse, the body at rest below
/// O1 at 0.05 rad, RK4 at 1 ms; `steps` steps, the slides reset on the ellipse after each,
/// nothing read back but the final angle.
fn bare_mujoco(p: &Params, steps: usize) -> f64 {
    let xml = format!(
        r#"<mujoco>
  <size nuserdata="3"/>
  <option timestep="{DT_S}" integrator="RK4" gravity="0 0 {g}">
    <flag contact="disable" autoreset="disable"/>
  </option>
  <worldbody>
    <body>
      <joint type="slide" axis="1 0 0" armature="{m}"/>
      <joint type="slide" axis="0 0 1" armature="{m}"/>
      <joint type="hinge" axis="0 -1 0"/>
      <joint type="hinge" axis="0 -1 0" pos="0 0 {nl}"/>
      <inertial pos="0 0 {com}" mass="{m}" diaginertia="{hj} {j} {hj}"/>
    </body>
  </worldbody>
</mujoco>"#,
        g = -p.g,
        m = p.m,
        nl = -p.l,
        com = -(p.l + p.h),
        hj = 0.5 * p.j,
        j = p.j,
    );
    let model = MjModel::from_xml_string(&xml).unwrap();
    let mut data = MjData::new(&model);
    data.userdata_mut().copy_from_slice(&[p.a, p.b, p.omega]);
    let [o, v, _] = ellipse(p.a, p.b, p.omega, 0.0);
    data.qpos_mut().copy_from_slice(&[o[0], o[1], 0.05, 0.0]);
    data.qvel_mut().copy_from_slice(&[v[0], v[1], 0.0, 0.0]);
    for k in 1..=steps {
        data.step();
        let [o, v, _] = ellipse(p.a, p.b, p.omega, k as f64 * DT_S);
        data.qpos_mut()[..2].copy_from_slice(&o);
        data.qvel_mut()[..2].copy_from_slice(&v);
    }
    data.qpos()[2] + data.qpos()[3]
}

/// O1 = (a sin wt, -b cos wt) in MuJoCo's (X, Z): position, velocity, acceleration.
fn ellipse(a: f64, b: f64, w: f64, t: f64) -> [[f64; 2]; 3] {
    let (s, c) = (w * t).sin_cos();
    [
        [a * s, -b * c],
        [a * w * c, b * w * s],
        [-a * w * w * s, b * w * w * c],
    ]
}

/// The slides' forces that give them the ellipse's acceleration at every stage.
unsafe extern "C" fn anchor_hook(m: *const mjModel, d: *mut mjData) {
    // SAFETY: MuJoCo passes its model and data; this model has nv = 4 and nuserdata = 3.
    unsafe {
        let (m, d) = (&*m, &mut *d);
        let user = std::slice::from_raw_parts(d.userdata, 3);
        let [_, _, acc] = ellipse(user[0], user[1], user[2], d.time);
        let mut mm = [0.0; 16];
        mj::mj_fullM(m, d, mm.as_mut_ptr());
        let bias = std::slice::from_raw_parts(d.qfrc_bias, 4);
        let at = |i: usize, j: usize| mm[4 * i + j];
        let rhs: [f64; 2] =
            std::array::from_fn(|k| -bias[k + 2] - at(k + 2, 0) * acc[0] - at(k + 2, 1) * acc[1]);
        let det = at(2, 2) * at(3, 3) - at(2, 3) * at(3, 2);
        let qr = [
            (at(3, 3) * rhs[0] - at(2, 3) * rhs[1]) / det,
            (at(2, 2) * rhs[1] - at(3, 2) * rhs[0]) / det,
        ];
        let applied = std::slice::from_raw_parts_mut(d.qfrc_applied, 4);
        for s in 0..2 {
            applied[s] = at(s, 0) * acc[0]
                + at(s, 1) * acc[1]
                + at(s, 2) * qr[0]
                + at(s, 3) * qr[1]
                + bias[s];
        }
    }
}
