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

/// The `[solvers.formula.<name>]` table (with its `.let`) of `scenarios/your-model.toml`.
fn shipped_formula(name: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/your-model.toml");
    let text = std::fs::read_to_string(path).unwrap();
    let table: toml::Table = text.parse().unwrap();
    let f = &table["solvers"]["formula"][name];
    let mut out = toml::Table::new();
    let mut formula = toml::Table::new();
    formula.insert(name.into(), f.clone());
    let mut solvers = toml::Table::new();
    solvers.insert("formula".into(), formula.into());
    out.insert("solvers".into(), solvers.into());
    toml::to_string(&out).unwrap()
}

/// `scenarios/<stem>.toml` with the formula tables `tables` added.
fn shipped_with(stem: &str, tables: &str) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("scenarios/{stem}.toml"));
    let mut table: toml::Table = std::fs::read_to_string(&path).unwrap().parse().unwrap();
    let extra: toml::Table = tables.parse().unwrap();
    let solvers = table["solvers"].as_table_mut().unwrap();
    solvers.insert("formula".into(), extra["solvers"]["formula"].clone());
    Scenario::parse(&toml::to_string(&table).unwrap(), stem, Some(stem))
        .unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn the_printed_series_typed_in_as_a_formula_is_series_printed_rates_included() {
    for stem in ["paper-h200", "paper-h50"] {
        let sc = shipped_with(stem, &shipped_formula("printed"));
        let prepared = analysis::prepare(sc.clone(), Some(&[])).unwrap();
        let problem = prepared.problem();
        let run = |id| solidpend::solvers::run(sc.find_solver(id).unwrap(), &problem).unwrap();
        let (typed, built_in) = (
            run(SolverId::formula("printed")),
            run(SolverId::SeriesPrinted),
        );
        assert_eq!(typed.states.len(), sc.time.n_samples());
        let mut worst = [0.0_f64; 4];
        for (x, y) in typed.states.iter().zip(&built_in.states) {
            for q in 0..4 {
                worst[q] = worst[q].max((x[q] - y[q]).abs());
            }
        }
        eprintln!("{stem}: formula-printed vs series-printed, max |difference| {worst:?}");
        // Two implementations of the same trigonometric polynomial, summed in different
        // orders: the angles (of 5e-3 rad at most) agree to rounding, 1e-13 rad is the issue's
        // bound; the rates, 1e-13 rad/s.
        for (q, w) in worst.iter().enumerate() {
            assert!(*w <= 1e-13, "{stem}: quantity {q} differs by {w:e}");
        }
    }
}

#[test]
fn initial_from_a_formula_starts_the_integrators_on_its_state_at_zero() {
    let dir = tempfile::tempdir().unwrap();
    let text = rod(0.05, &shipped_formula("first-harmonic"))
        .replace("from = \"periodic\"", "from = \"formula-first-harmonic\"");
    let sc = parse(&text, dir.path());
    let prepared = analysis::prepare(sc.clone(), None).unwrap();
    // theta = Ts sin(tau), phi = Ps sin(tau): at t = 0 the angles vanish and the rates are
    // w Ts and w Ps, with Ts, Ps as docs/your-model.md derives them.
    let g = &sc.groups;
    let w = sc.params.omega;
    let d1 = g.resonance[0];
    let ts = g.eps * g.delta * (g.big_omega2 - 1.0 + g.mu) / d1;
    let ps = g.mu * g.delta * g.omega_n2 / d1;
    let x = prepared.initial;
    assert_eq!(x[..2], [0.0, 0.0]);
    assert!((x[2] - w * ts).abs() <= 1e-15 * (w * ts).abs(), "{x:?}");
    assert!((x[3] - w * ps).abs() <= 1e-15 * (w * ps).abs(), "{x:?}");
}

#[test]
fn a_formula_that_is_not_finite_fails_alone_naming_the_time_quantity_and_value() {
    let dir = tempfile::tempdir().unwrap();
    let text = rod(
        0.05,
        "[solvers.formula.pole]\ntheta = \"1 / (t - 0.5)\"\nphi = \"0\"\n",
    );
    let a = analyse(parse(&text, dir.path()));
    let f = &a.failed[0];
    assert_eq!(f.solver.to_string(), "formula-pole");
    assert_eq!(f.t_s, 0.5);
    assert!(
        f.message.contains("theta") && f.message.contains("inf"),
        "{}",
        f.message
    );
    assert!(a.find(SolverId::Rk4).is_some(), "rk4 is still reported");
}

#[test]
fn a_sweep_with_a_formula_gives_at_each_point_what_a_run_of_that_point_gives() {
    use solidpend::sweep::{self, Status, rows};
    let dir = tempfile::tempdir().unwrap();
    // The first harmonic over eps, and a formula with a pole at eps = 50: that point's row of
    // `pole` is `failed`, the others are measured.
    let base = rod(
        0.05,
        &format!(
            "{}[solvers.formula.pole]\ntheta = \"delta / (eps - 50) * sin(tau)\"\nphi = \"0\"\n",
            shipped_formula("first-harmonic")
        ),
    )
    .replace("duration = 90.0", "duration = 9.0");
    std::fs::write(dir.path().join("base.toml"), base).unwrap();
    let file = dir.path().join("eps.toml");
    std::fs::write(
        &file,
        "name = \"eps\"\nbase = \"base.toml\"\n\
         solvers = [\"formula-first-harmonic\", \"formula-pole\"]\n\
         [[axis]]\nkey = \"eps\"\nvalues = [50.0, 200.0, 400.0]\n",
    )
    .unwrap();
    let out = dir.path().join("out");
    assert_cmd::Command::cargo_bin("solidpend")
        .unwrap()
        .args([
            "sweep",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .assert()
        .success();
    let plan = sweep::plan(sweep::read(&file).unwrap()).unwrap();
    let bytes = std::fs::read(out.join("eps/points.csv")).unwrap();
    let got = rows::decode(&plan.sweep, &bytes, "points.csv").unwrap();
    let row = |p: usize, id: SolverId| {
        got.iter()
            .find(|r| r.point == p && r.solver == id)
            .unwrap_or_else(|| panic!("no row for {id} at point {p}"))
    };
    let (harmonic, pole) = (
        SolverId::formula("first-harmonic"),
        SolverId::formula("pole"),
    );
    let failed = row(1, pole);
    assert_eq!(failed.status, Status::Failed);
    assert!(failed.message.contains("theta"), "{}", failed.message);
    for p in 1..=3 {
        let a = analyse(plan.point(p).scenario);
        for id in [harmonic, pole] {
            let r = row(p, id);
            let Some(c) = a.find(id) else {
                assert_eq!((p, id, r.status), (1, pole, Status::Failed));
                continue;
            };
            assert_eq!(r.status, Status::Ok, "{id} at {p}");
            let e = r.errors.as_ref().unwrap();
            for q in Quantity::ALL {
                // points.csv holds the shortest text of each double: the same bits.
                assert_eq!(
                    e.max_abs[q.index()].to_bits(),
                    c.error.get(q).max_abs.to_bits(),
                    "{id} at {p}, {q}"
                );
            }
        }
    }
}

#[test]
fn a_fifo_and_a_file_over_the_size_limit_are_refused_before_reading_them() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("pipe.csv");
    let c = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
    // SAFETY: mkfifo reads a NUL-terminated path and touches nothing else.
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
    // A sparse file one byte past the limit: its listed size is what is refused.
    let big = dir.path().join("big.csv");
    std::fs::File::create(&big)
        .unwrap()
        .set_len(solidpend::import::MAX_BYTES + 1)
        .unwrap();
    for (file, expect) in [
        ("pipe.csv", "pipe.csv: not a regular file".to_string()),
        (
            "big.csv",
            format!("at most {}", solidpend::import::MAX_BYTES),
        ),
    ] {
        let scenario = dir.path().join(format!("{file}.toml"));
        std::fs::write(&scenario, rod(0.05, &imported_table("x", file))).unwrap();
        let out = dir.path().join("out");
        // A FIFO opened for reading would block until a writer came: a hang fails the test by
        // its timeout, not by an assertion.
        let assert = assert_cmd::Command::cargo_bin("solidpend")
            .unwrap()
            .args([
                "run",
                scenario.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
            ])
            .timeout(std::time::Duration::from_secs(60))
            .assert()
            .code(2);
        let err = String::from_utf8_lossy(&assert.get_output().stderr).into_owned();
        assert!(err.contains(&expect), "{file}: {err}");
        assert!(!out.exists(), "{file}: something was written");
    }
}

#[test]
fn summary_json_carries_the_formula_text_and_the_files_hash() {
    let a = crate::helpers::shipped_analysis("your-model");
    let v = solidpend::render::summary::value(a);
    let solvers = v["solvers"].as_array().unwrap();
    let of = |id: &str| {
        solvers
            .iter()
            .find(|s| s["id"] == id)
            .unwrap_or_else(|| panic!("no {id} in summary.json"))
    };
    let f = &of("formula-first-harmonic")["config"];
    assert_eq!(f["kind"], "formula");
    assert_eq!(f["theta"], "Ts * sin(tau)");
    assert_eq!(f["lets"][0]["name"], "Ts");
    assert_eq!(
        f["lets"][0]["expression"],
        "eps * delta * (Omega^2 - 1 + mu) / D1"
    );
    let i = &of("imported-rk4-every-second")["config"];
    assert_eq!(i["kind"], "imported");
    assert_eq!(i["file"], "your-model/rk4-every-second.csv");
    assert_eq!(i["interpolation"], "hermite");
    // The hash of the committed file, computed here independently of the importer.
    use sha2::Digest as _;
    let bytes = std::fs::read(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/your-model/rk4-every-second.csv"),
    )
    .unwrap();
    let hex: String = sha2::Sha256::digest(&bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    assert_eq!(i["sha256"], hex);
}

#[test]
fn solvers_selects_a_formula_and_a_sweep_refuses_an_imported_base() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let scenario = root.join("scenarios/your-model.toml");
    assert_cmd::Command::cargo_bin("solidpend")
        .unwrap()
        .args([
            "run",
            scenario.to_str().unwrap(),
            "--solvers",
            "formula-first-harmonic",
        ])
        .args(["--out", out.to_str().unwrap()])
        .assert()
        .success();
    let folder = out.join("your-model");
    assert!(folder.join("formula-first-harmonic.csv").is_file());
    assert!(!folder.join("formula-printed.csv").exists());
    let sweep = dir.path().join("s.toml");
    std::fs::write(
        &sweep,
        format!(
            "name = \"s\"\nbase = {:?}\nsolvers = [\"rk4\"]\n[[axis]]\nkey = \"eps\"\nvalues = [100.0, 200.0]\n",
            scenario.display().to_string()
        ),
    )
    .unwrap();
    let assert = assert_cmd::Command::cargo_bin("solidpend")
        .unwrap()
        .args([
            "sweep",
            sweep.to_str().unwrap(),
            "--out",
            dir.path().join("sw").to_str().unwrap(),
        ])
        .assert()
        .code(2);
    let err = String::from_utf8_lossy(&assert.get_output().stderr).into_owned();
    assert!(
        err.contains("solvers.imported.rk4-every-second")
            && err.contains("a sweep cannot use an imported trajectory"),
        "{err}"
    );
    assert!(!dir.path().join("sw").exists());
}

#[test]
fn the_deepest_tree_allowed_compiles_and_runs_on_a_small_stack_with_its_exact_rate() {
    // A sum of 64 terms is 64 deep, the most allowed; with its rate derived it overflowed a
    // 2 MiB rayon worker's stack (23 terms did) before formulas were compiled on a thread of
    // their own. sin nested 60 deep is the other deep shape.
    let dir = tempfile::tempdir().unwrap();
    let sum = vec!["tau"; 64].join("+");
    let nested = format!("{}tau{}", "sin(".repeat(60), ")".repeat(60));
    let text = rod(
        0.05,
        &format!("[solvers.formula.deep]\ntheta = \"{sum}\"\nphi = \"{nested}\"\n"),
    );
    let sc = parse(&text, dir.path());
    let w = sc.params.omega;
    let prepared = analysis::prepare(sc.clone(), Some(&[])).unwrap();
    let spec = sc.find_solver(SolverId::formula("deep")).unwrap();
    let problem = prepared.problem();
    let tr = std::thread::scope(|s| {
        std::thread::Builder::new()
            .stack_size(2 << 20)
            .spawn_scoped(s, || solidpend::solvers::run(spec, &problem).unwrap())
            .unwrap()
            .join()
            .unwrap()
    });
    for (t, x) in tr.t.iter().zip(&tr.states) {
        let tau = w * t;
        // d/dt of sin^60(tau) by the chain rule, one level at a time.
        let (mut v, mut d) = (tau, w);
        for _ in 0..60 {
            (v, d) = (v.sin(), v.cos() * d);
        }
        assert!(
            (x[0] - 64.0 * tau).abs() <= 1e-12 * (64.0 * tau).abs().max(1.0),
            "t = {t}"
        );
        assert!(
            (x[2] - 64.0 * w).abs() <= 1e-12 * 64.0 * w,
            "t = {t}: {}",
            x[2]
        );
        assert!((x[1] - v).abs() <= 1e-14, "t = {t}");
        assert!((x[3] - d).abs() <= 1e-13, "t = {t}: {} vs {d}", x[3]);
    }
}
