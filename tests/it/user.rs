//! The solvers a user brings, end to end: an imported copy of solidpend's own rk4 output gives
//! rk4's errors exactly on the same grid, and within the stated interpolation estimate at every
//! second sample and on a grid its times do not share; a formula typed in from
//! `docs/series.md` is `series-printed` to 1e-13 rad, rates included; a sweep point with a
//! formula is what a run of that point gives; `initial.from = "formula-<name>"` starts the
//! integrators on the formula's state.

use std::fmt::Write as _;
use std::path::Path;

use solidpend::analysis::{self, Analysis};
use solidpend::scenario::Scenario;
use solidpend::solvers::Trajectory;
use solidpend::spec::{Interpolation, Quantity, SolverId, SolverSpec};

/// The paper's rod at h = 200 m (`scenarios/paper-h200.toml`'s physics, 90 s, samples every
/// `sample` s) with rk4 only, and `extra` appended.
fn rod(sample: f64, extra: &str) -> String {
    format!(
        "name = \"rod\"\n[string]\nlength = 1.0\n[body]\nmass = 10.0\ninertia = 133333.33333333334\n\
         com_distance = 200.0\n[anchor]\na = 0.5\nb = 0.4\nomega = 0.7004\n[initial]\n\
         from = \"periodic\"\n[time]\nduration = 90.0\nsample = {sample}\n[solvers]\n\
         rk4 = {{ dt = 1e-3 }}\n{extra}"
    )
}

fn parse(text: &str, dir: &Path) -> Scenario {
    let file = dir.join("rod.toml");
    std::fs::write(&file, text).unwrap();
    Scenario::load(&file).unwrap_or_else(|e| panic!("{e}"))
}

fn analyse(sc: Scenario) -> Analysis {
    let prepared = analysis::prepare(sc, None).unwrap();
    analysis::execute(prepared, &|_| {}, &analysis::Nowhere).unwrap()
}

/// rk4's trajectory of `sc`.
fn rk4_of(sc: &Scenario) -> Trajectory {
    let prepared = analysis::prepare(sc.clone(), Some(&[SolverId::Rk4])).unwrap();
    let spec = sc.find_solver(SolverId::Rk4).unwrap();
    solidpend::solvers::run(spec, &prepared.problem()).unwrap()
}

/// Rows `keep` of `tr` as a CSV (`{:?}` prints the shortest text that reads back to the same
/// double), with or without the rates.
fn csv(tr: &Trajectory, keep: impl Fn(usize) -> bool, rates: bool) -> String {
    let mut s = String::from(if rates {
        "t,theta,phi,theta_dot,phi_dot\n"
    } else {
        "t,theta,phi\n"
    });
    for (k, (t, x)) in tr.t.iter().zip(&tr.states).enumerate() {
        if keep(k) {
            if rates {
                writeln!(s, "{t:?},{:?},{:?},{:?},{:?}", x[0], x[1], x[2], x[3]).unwrap();
            } else {
                writeln!(s, "{t:?},{:?},{:?}", x[0], x[1]).unwrap();
            }
        }
    }
    s
}

fn imported_table(name: &str, file: &str) -> String {
    format!("[solvers.imported.{name}]\ncsv = \"{file}\"\n")
}

#[test]
fn an_imported_copy_of_rk4_on_the_same_grid_has_rk4s_errors_exactly() {
    let dir = tempfile::tempdir().unwrap();
    let base = parse(&rod(0.05, ""), dir.path());
    std::fs::write(
        dir.path().join("rk4.csv"),
        csv(&rk4_of(&base), |_| true, true),
    )
    .unwrap();
    let a = analyse(parse(
        &rod(0.05, &imported_table("copy", "rk4.csv")),
        dir.path(),
    ));
    let id = SolverId::imported("copy");
    let SolverSpec::Imported(spec) = a.scenario.find_solver(id).unwrap() else {
        panic!("not an import");
    };
    assert_eq!(spec.interpolation, Interpolation::Exact);
    assert_eq!(spec.estimate[..2], [0.0, 0.0]);
    let (mine, theirs) = (a.find(SolverId::Rk4).unwrap(), a.find(id).unwrap());
    for q in Quantity::ALL {
        assert_eq!(
            mine.error.get(q).max_abs.to_bits(),
            theirs.error.get(q).max_abs.to_bits(),
            "{q}"
        );
        assert_eq!(
            mine.error.get(q).rms.to_bits(),
            theirs.error.get(q).rms.to_bits(),
            "{q}"
        );
    }
    // The file as written is what the report names: its SHA-256 over its bytes.
    assert_eq!(spec.sha256.len(), 64);
    assert_eq!(spec.rows, 1801);
}

/// The largest |imported - truth| per quantity, and the estimate the import states.
fn added_and_estimate(a: &Analysis, id: SolverId, truth: &[[f64; 4]]) -> ([f64; 4], [f64; 4]) {
    let SolverSpec::Imported(spec) = a.scenario.find_solver(id).unwrap() else {
        panic!("not an import");
    };
    let mut added = [0.0_f64; 4];
    for (x, y) in spec.states.iter().zip(truth) {
        for q in 0..4 {
            added[q] = added[q].max((x[q] - y[q]).abs());
        }
    }
    (added, spec.estimate)
}

#[test]
fn every_second_sample_interpolated_adds_no_more_than_the_stated_estimate() {
    let dir = tempfile::tempdir().unwrap();
    let base = parse(&rod(0.05, ""), dir.path());
    let rk4 = rk4_of(&base);
    for (rates, method) in [
        (true, Interpolation::Hermite),
        (false, Interpolation::Spline),
    ] {
        let file = format!("every-second-{rates}.csv");
        std::fs::write(dir.path().join(&file), csv(&rk4, |k| k % 2 == 0, rates)).unwrap();
        let a = analyse(parse(
            &rod(0.05, &imported_table("half", &file)),
            dir.path(),
        ));
        let id = SolverId::imported("half");
        let SolverSpec::Imported(spec) = a.scenario.find_solver(id).unwrap() else {
            panic!()
        };
        assert_eq!(spec.interpolation, method);
        let (added, estimate) = added_and_estimate(&a, id, &rk4.states);
        eprintln!("every second, {method}: added {added:?}, estimate {estimate:?}");
        for q in 0..4 {
            assert!(
                added[q] <= estimate[q],
                "{method} q{q}: added {:e} > estimate {:e}",
                added[q],
                estimate[q]
            );
            // Not vacuous: the estimate is within 10^3 of what interpolating costs.
            assert!(
                added[q] > estimate[q] * 1e-3,
                "{method} q{q}: {added:?} {estimate:?}"
            );
        }
    }
}

#[test]
fn a_file_on_a_grid_the_samples_do_not_share_is_interpolated_within_the_estimate() {
    // The truth at 0.01 s; the file keeps every third sample (0.03 s apart), the scenario
    // samples every 0.05 s: only every third sample time is one of the file's.
    let dir = tempfile::tempdir().unwrap();
    let fine = rk4_of(&parse(&rod(0.01, ""), dir.path()));
    std::fs::write(
        dir.path().join("thirds.csv"),
        csv(&fine, |k| k % 3 == 0, true),
    )
    .unwrap();
    let a = analyse(parse(
        &rod(0.05, &imported_table("thirds", "thirds.csv")),
        dir.path(),
    ));
    let truth: Vec<[f64; 4]> = fine.states.iter().step_by(5).copied().collect();
    let (added, estimate) = added_and_estimate(&a, SolverId::imported("thirds"), &truth);
    eprintln!("thirds, hermite: added {added:?}, estimate {estimate:?}");
    for q in 0..4 {
        assert!(added[q] <= estimate[q], "q{q}: {added:?} > {estimate:?}");
    }
}
