//! Shared fixtures: scenario loading by name, every shipped scenario analysed once for the
//! whole test run, and small physical parameter sets.

use std::path::PathBuf;
use std::sync::OnceLock;

use solidpend::analysis::{self, Analysis};

use solidpend::model::Params;
use solidpend::scenario::Scenario;

/// The shipped scenario `name` (file stem under `scenarios/`).
pub fn shipped(name: &str) -> Scenario {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join(format!("{name}.toml"));
    Scenario::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// Every `scenarios/*.toml` analysed as `solidpend check scenarios/*.toml` runs it, in file
/// order, as (file stem, analysis). Computed once, by whichever test asks first (the others
/// wait): running every scenario is the slowest thing the suite does, so the tests that need
/// it (the goldens, the shipped bounds) share one run.
pub fn shipped_analyses() -> &'static [(String, Analysis)] {
    static ALL: OnceLock<Vec<(String, Analysis)>> = OnceLock::new();
    ALL.get_or_init(|| {
        let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenarios");
        let mut names: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .filter_map(|e| {
                let path = e.unwrap().path();
                let stem = path.file_stem()?.to_str()?.to_string();
                (path.extension()? == "toml").then_some(stem)
            })
            .collect();
        names.sort();
        names
            .into_iter()
            .map(|name| {
                let prepared = analysis::prepare(shipped(&name), None).unwrap();
                let a = analysis::execute(prepared, &|_| {}, &analysis::Nowhere)
                    .unwrap_or_else(|e| panic!("{name}: {e}"));
                (name, a)
            })
            .collect()
    })
}

/// The analysis of the shipped scenario `name`, from [`shipped_analyses`].
/// Every `scenarios/mujoco/*.toml` analysed, in file order, as (scenario name, analysis);
/// computed once, like [`shipped_analyses`].
#[cfg(feature = "mujoco")]
pub fn mujoco_analyses() -> &'static [(String, Analysis)] {
    static ALL: OnceLock<Vec<(String, Analysis)>> = OnceLock::new();
    ALL.get_or_init(|| {
        let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenarios/mujoco");
        let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|x| x == "toml"))
            .collect();
        files.sort();
        files
            .iter()
            .map(|f| {
                let sc = Scenario::load(f).unwrap_or_else(|e| panic!("{e}"));
                let prepared = solidpend::analysis::prepare(sc, None).unwrap();
                let a =
                    solidpend::analysis::execute(prepared, &|_| {}, &solidpend::analysis::Nowhere)
                        .unwrap();
                (a.scenario.name.clone(), a)
            })
            .collect()
    })
}

pub fn shipped_analysis(name: &str) -> &'static Analysis {
    shipped_analyses()
        .iter()
        .find(|(n, _)| n == name)
        .map(|(_, a)| a)
        .unwrap_or_else(|| panic!("no scenarios/{name}.toml"))
}

/// `moderate.toml`'s parameters: l 1, h 2, a 0.1, b 0.08, w 2, m 2, J 0.5.
pub fn moderate() -> Params {
    Params {
        g: 9.81,
        l: 1.0,
        h: 2.0,
        m: 2.0,
        j: 0.5,
        a: 0.1,
        b: 0.08,
        omega: 2.0,
    }
}

/// A deterministic spread of states well away from equilibrium, for pointwise identities.
pub fn sample_states() -> Vec<(f64, [f64; 4])> {
    (0..25)
        .map(|k| {
            let s = k as f64;
            (
                0.37 * s,
                [
                    0.9 * (1.3 * s).sin(),
                    -0.7 * (0.7 * s + 0.4).cos(),
                    1.5 * (2.1 * s).cos(),
                    -1.1 * (0.9 * s).sin(),
                ],
            )
        })
        .collect()
}

/// Runs `specs` on `scenario` from its own initial state over `seconds`, sampled every
/// `sample` s (a whole multiple of every dt used), each kept whole.
pub fn runs(
    scenario: &Scenario,
    seconds: f64,
    sample: f64,
    specs: &[solidpend::spec::SolverSpec],
) -> Vec<solidpend::solvers::Trajectory> {
    let initial = solidpend::analysis::prepare(scenario.clone(), Some(&[]))
        .unwrap()
        .initial;
    let problem = solidpend::solvers::Problem {
        params: &scenario.params,
        groups: &scenario.groups,
        body: &scenario.body,
        initial,
        grid: solidpend::spec::TimeGrid {
            sample_s: sample,
            n_intervals: (seconds / sample).round() as usize,
        },
    };
    specs
        .iter()
        .map(|s| solidpend::solvers::run(s, &problem).unwrap())
        .collect()
}
