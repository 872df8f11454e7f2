//! Prints the engine accuracy table of the rapier issue: for `moderate.toml` and
//! `paper-h50.toml` (over each scenario's own duration, sampled every 0.05 s), the max theta and
//! phi errors of every string formulation and precision against the reference at
//! dt = 1/60, 1/240, 1/1000, 1/4000 s (4 substeps), and the wall time per engine step.
//!
//! Run with `cargo run --release --example engine_accuracy`.

use std::path::Path;

use solidpend::analysis::{self, metrics};
use solidpend::scenario::Scenario;
use solidpend::solvers;
use solidpend::spec::{EngineConfig, Precision, SolverSpec, StringModel};

fn main() {
    let dts = [1.0 / 60.0, 1.0 / 240.0, 1.0 / 1000.0, 1.0 / 4000.0];
    println!(
        "| scenario | string | precision | dt | max theta error (rad) | max phi error (rad) | us/step |"
    );
    println!("|---|---|---|---|---|---|---|");
    for name in ["moderate", "paper-h50"] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("scenarios/{name}.toml"));
        let scenario = Scenario::load(&path).unwrap();
        let prepared = analysis::prepare(scenario, Some(&[])).unwrap();
        let problem = prepared.problem();
        let reference = solvers::run(&prepared.scenario.solvers[0], &problem).unwrap();
        for string in [
            StringModel::Distance,
            StringModel::Rope,
            StringModel::Multibody,
        ] {
            for precision in [Precision::F64, Precision::F32] {
                for dt in dts {
                    let spec = SolverSpec::Engine(EngineConfig::rapier(string, precision, dt, 4));
                    let t = solvers::run(&spec, &problem).unwrap();
                    let amplitudes = metrics::amplitudes(&reference.states);
                    let e = metrics::against(&reference.states, &t.states, &amplitudes);
                    println!(
                        "| {name} | {string:?} | {precision:?} | 1/{:.0} | {:.2e} | {:.2e} | {:.2} |",
                        1.0 / dt,
                        e.0[0].max_abs,
                        e.0[1].max_abs,
                        1e6 * t.cost.wall_s / t.cost.steps as f64
                    );
                }
            }
        }
    }
}
