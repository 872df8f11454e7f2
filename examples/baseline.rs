//! The project's side of `benches/baseline/run.sh` (run it through the script, which builds
//! and runs the baselines beside it): prints, as one JSON object, RK4's cost per step on the
//! exact equations (state only, as the C loop integrates it), the right-hand sides an `rk4`
//! run evaluates per step, the reference's time, evaluations and error at rtol 1e-12 and 1e-6
//! on paper-h200 (against itself at rtol 1e-14, whose trajectory it writes for scipy), and the
//! engine's cost per step through solidpend and through a bare rapier scene of the same bodies.
//!
//! The reference is timed the product's way: through [`ReferenceRun::run`], the function
//! `run` and `sweep` both call, and its time is the `wall_s` that function records (what
//! run.json and a sweep's timing.csv report). As `sweep` runs it (its samples folded, nothing
//! written) and as `run` runs it (each sample also written to reference.csv by the same CSV
//! writer, 64 KiB-buffered, into a file). Each is the best of 7 runs (the product times one
//! run; compare the best of several of its runs).
//!
//! `cargo run --release --example baseline -- OUT_DIR`

use std::hint::black_box;
use std::time::Instant;

use rapier2d_f64::prelude::*;
use solidpend::analysis::{self, ReferenceRun};
use solidpend::model::{Params, equations};
use solidpend::render::csv::Csv;
use solidpend::scenario::Scenario;
use solidpend::solvers::system::OdeSystem;
use solidpend::solvers::{self, rk4};
use solidpend::spec::{EngineConfig, Precision, SolverSpec, StringModel, Tolerances};

/// The exact equations on the state alone (no work integral): what the C loop integrates.
struct State4<'a>(&'a Params);

impl OdeSystem<4> for State4<'_> {
    fn rhs(&self, t: f64, y: &[f64; 4]) -> [f64; 4] {
        let [a, b] = equations::accelerations(self.0, t, y);
        [y[2], y[3], a, b]
    }
}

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

/// The best `wall_s` the product records over `n` runs of the reference, and the last run.
fn recorded(n: usize, mut f: impl FnMut() -> ReferenceRun) -> (f64, ReferenceRun) {
    let mut last = f();
    let mut best = last.run.cost.wall_s;
    for _ in 1..n {
        last = f();
        best = best.min(last.run.cost.wall_s);
    }
    (best, last)
}

fn main() {
    let out = std::path::PathBuf::from(std::env::args().nth(1).expect("usage: baseline OUT_DIR"));
    std::fs::create_dir_all(&out).unwrap();
    let sc = Scenario::embedded_default();
    let p = sc.params;

    // 1. RK4 steps: 90 s at 1 ms, from a fixed state (the C loop uses the same).
    let y0 = [0.01, -0.02, 0.003, -0.001];
    let steps = 90_000;
    let mut y_end = y0;
    let secs = best(5, || {
        let mut y = y0;
        let mut t = 0.0;
        for _ in 0..steps {
            y = rk4::step(&State4(&p), t, &y, 1e-3);
            t += 1e-3;
        }
        y_end = black_box(y);
    });
    let rk4_ns = secs / steps as f64 * 1e9;

    // 2. The right-hand sides an rk4 run takes per step.
    let prepared = analysis::prepare(sc.clone(), None).unwrap();
    let problem = prepared.problem();
    let rk4_run = solvers::run(
        &SolverSpec::FixedStep {
            id: solidpend::spec::SolverId::Rk4,
            dt_s: 1e-3,
        },
        &problem,
    )
    .unwrap();
    let rhs_per_step = rk4_run.cost.rhs_evals.unwrap() as f64 / rk4_run.cost.steps as f64;

    // 3. The reference at two tolerances, against itself at rtol 1e-14.
    let tight = solvers::run(
        &SolverSpec::Reference(Tolerances {
            rtol: 1e-14,
            atol: 1e-16,
        }),
        &problem,
    )
    .unwrap();
    let mut csv = String::from("t,theta,phi,theta_dot,phi_dot\n");
    for (t, x) in tight.t.iter().zip(&tight.states) {
        csv.push_str(&format!(
            "{t:e},{:e},{:e},{:e},{:e}\n",
            x[0], x[1], x[2], x[3]
        ));
    }
    std::fs::write(out.join("tight.csv"), csv).unwrap();
    let mut reference = Vec::new();
    let csv_path = out.join("reference.csv");
    for (rtol, atol) in [(1e-12, 1e-14), (1e-6, 1e-8)] {
        let spec = SolverSpec::Reference(Tolerances { rtol, atol });
        // As `sweep` runs it: folded, no samples kept beyond the reference's states.
        let sweep_path = || ReferenceRun::run(&spec, &problem, None).unwrap();
        // As `run` runs it: the samples also written as reference.csv (the file is opened
        // before and closed after the timed solve, as `run`'s output folder does).
        let run_path = || {
            let file = std::fs::File::create(&csv_path).unwrap();
            let csv = Csv::new(std::io::BufWriter::with_capacity(1 << 16, file));
            ReferenceRun::run(&spec, &problem, Some(Box::new(csv))).unwrap()
        };
        let (sweep_s, run) = recorded(7, sweep_path);
        let (run_s, _) = recorded(7, run_path);
        let error = run
            .states
            .iter()
            .zip(&tight.states)
            .map(|(a, b)| (a[0] - b[0]).abs().max((a[1] - b[1]).abs()))
            .fold(0.0, f64::max);
        reference.push(serde_json::json!({
            "rtol": rtol, "atol": atol,
            "sweep_wall_s": sweep_s, "run_wall_s": run_s,
            "rhs_evals": run.run.cost.rhs_evals, "max_angle_error": error,
        }));
    }
    std::fs::remove_file(&csv_path).ok();

    // 4. The engine: 10 s of moderate.toml at 1 ms, 4 substeps, the rope string.
    let moderate = Scenario::load(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/moderate.toml"
    )))
    .unwrap()
    .with_convergence(None, "baseline")
    .unwrap();
    let mp = analysis::prepare(moderate, Some(&[])).unwrap();
    let mut engine_problem = mp.problem();
    engine_problem.grid.n_intervals = 200; // 10 s at time.sample = 0.05
    let config = EngineConfig::rapier(StringModel::Rope, Precision::F64, 1e-3, 4);
    let engine_steps = 10_000;
    let wrapped = best(3, || {
        black_box(solvers::run(&SolverSpec::Engine(config), &engine_problem).unwrap());
    }) / engine_steps as f64;
    let bare = best(3, || {
        black_box(bare_rapier(&mp.scenario.params, engine_steps));
    }) / engine_steps as f64;

    let report = serde_json::json!({
        "rk4": { "ns_per_step": rk4_ns, "steps": steps, "y_end": y_end, "rhs_per_step": rhs_per_step },
        "reference": reference,
        "reference_initial": problem.initial,
        "params": { "g": p.g, "l": p.l, "h": p.h, "m": p.m, "J": p.j, "a": p.a, "b": p.b, "w": p.omega },
        "time": { "sample": sc.time.sample_s, "n_intervals": sc.time.n_intervals },
        "engine": { "wrapped_us_per_step": wrapped * 1e6, "bare_us_per_step": bare * 1e6 },
    });
    println!("{}", serde_json::to_string_pretty(&report).unwrap());
}

/// The same bodies with rapier's API alone: a kinematic anchor on the ellipse, the solid with
/// the scenario's mass properties at rest below it, a rope joint of length l; `steps` steps,
/// nothing read back but the final angle.
fn bare_rapier(p: &Params, steps: usize) -> f64 {
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::new(0.0, -p.g);
    world.integration_parameters.dt = 1e-3;
    world.integration_parameters.num_solver_iterations = 4;
    world.integration_parameters.max_ccd_substeps = 0;
    world.integration_parameters.normalized_max_linear_velocity = 1e12;
    let o1 = p.anchor_position(0.0);
    let anchor = world.insert_body(
        RigidBodyBuilder::kinematic_position_based()
            .translation(Vector::new(o1[0], -o1[1]))
            .can_sleep(false),
    );
    let body = world.insert_body(
        RigidBodyBuilder::dynamic()
            .pose(Pose::new(Vector::new(o1[0], -o1[1] - p.l), 0.05))
            .can_sleep(false)
            .ccd_enabled(false)
            .additional_mass_properties(MassProperties::new(Vector::new(0.0, -p.h), p.m, p.j)),
    );
    let joint = RopeJointBuilder::new(p.l)
        .local_anchor1(Vector::ZERO)
        .local_anchor2(Vector::ZERO)
        .contacts_enabled(false)
        .build();
    world.insert_impulse_joint(anchor, body, joint);
    for k in 1..=steps {
        let [x, y] = p.anchor_position(k as f64 * 1e-3);
        world.bodies[anchor]
            .set_next_kinematic_position(Pose::from_translation(Vector::new(x, -y)));
        world.step();
    }
    world.bodies[body].rotation().angle()
}
