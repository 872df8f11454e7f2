//! `solidpend diff` and `check --baseline`, end to end through the binary, each against a truth
//! the diff does not compute itself: more rapier substeps shrink rapier's splitting error (and
//! touch no other solver), a longer run cannot lower a maximum over a superset of the same
//! samples, a formula's changed coefficient moves that formula's theta and no one's phi, a
//! poisoned term `0 * (1 / (eps - 5))` fails one sweep point and leaves the others' bits alone,
//! a claim's verdict has no better direction, a report equals its own regeneration; then the
//! exit codes (`--strict`), the refusals of bad inputs (exit 2, naming the path, nothing
//! written) and the `--out` folder and `--junit` file. The values are read from `--format
//! json`, whose keys are stable; of the text only its exit code and what it names are asserted.

use std::path::{Path, PathBuf};
use std::time::Instant;

use serde_json::Value;

use crate::folders::solidpend;

pub(crate) fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The committed report (or ledger, or folder of them) `rel` under `reports/`.
pub(crate) fn committed(rel: &str) -> PathBuf {
    root().join("reports").join(rel)
}

pub(crate) fn s(p: &Path) -> &str {
    p.to_str().expect("temporary paths are UTF-8")
}

/// `text` with its one occurrence of `from` replaced by `to`: a shipped file that no longer
/// holds `from` exactly once fails here, not as a vacuous diff.
fn replaced(text: &str, from: &str, to: &str) -> String {
    assert_eq!(
        text.matches(from).count(),
        1,
        "{from:?} is not in the text once"
    );
    text.replacen(from, to, 1)
}

fn shipped_text(rel: &str) -> String {
    std::fs::read_to_string(root().join(rel)).unwrap()
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        let target = to.join(e.file_name());
        if e.file_type().unwrap().is_dir() {
            copy_dir(&e.path(), &target);
        } else {
            std::fs::copy(e.path(), target).unwrap();
        }
    }
}

/// What one command did.
pub(crate) struct Ran {
    pub(crate) code: i32,
    pub(crate) stdout: String,
    pub(crate) stderr: String,
}

fn exec(args: &[&str]) -> Ran {
    let out = solidpend().args(args).output().unwrap();
    Ran {
        code: out.status.code().expect("the command exited, not killed"),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

/// `solidpend run scenario --out out [--solvers ...]`, which must succeed; the report folder
/// `out/<name>`.
fn run(scenario: &Path, out: &Path, name: &str, solvers: Option<&str>) -> PathBuf {
    let mut args = vec!["run", s(scenario), "--out", s(out)];
    if let Some(list) = solvers {
        args.extend(["--solvers", list]);
    }
    let r = exec(&args);
    assert_eq!(r.code, 0, "run {}: {}", scenario.display(), r.stderr);
    let folder = out.join(name);
    assert!(
        folder.join("summary.json").is_file(),
        "{}",
        folder.display()
    );
    folder
}

/// `solidpend diff old new --format json extra...`: the parsed output and the exit code.
fn diff_json(old: &Path, new: &Path, extra: &[&str]) -> (Value, i32) {
    diff_json_by(exec, old, new, extra)
}

/// [`diff_json`] run by `exec` (diff_guards' puts a bound on a hang).
pub(crate) fn diff_json_by(
    exec: fn(&[&str]) -> Ran,
    old: &Path,
    new: &Path,
    extra: &[&str],
) -> (Value, i32) {
    let mut args = vec!["diff", s(old), s(new), "--format", "json"];
    args.extend(extra);
    let r = exec(&args);
    assert!(
        r.code == 0 || r.code == 1,
        "diff {} {}: exit {}: {}",
        old.display(),
        new.display(),
        r.code,
        r.stderr
    );
    let v: Value = serde_json::from_str(&r.stdout)
        .unwrap_or_else(|e| panic!("diff --format json printed no JSON ({e}): {}", r.stdout));
    (v, r.code)
}

/// Every compared value of every document.
pub(crate) fn entries(d: &Value) -> Vec<&Value> {
    d["docs"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|doc| doc["entries"].as_array().unwrap())
        .collect()
}

pub(crate) fn str_of<'a>(e: &'a Value, key: &str) -> &'a str {
    e[key]
        .as_str()
        .unwrap_or_else(|| panic!("no string {key}: {e}"))
}

pub(crate) fn class(e: &Value) -> &str {
    str_of(e, "class")
}

pub(crate) fn subject(e: &Value) -> &str {
    str_of(e, "subject")
}

pub(crate) fn what(e: &Value) -> &str {
    str_of(e, "what")
}

pub(crate) fn moved(e: &Value) -> bool {
    class(e) != "unchanged"
}

/// The one entry of `subject` measuring `what`.
pub(crate) fn entry<'a>(d: &'a Value, subject_: &str, what_: &str) -> &'a Value {
    let found: Vec<&Value> = entries(d)
        .into_iter()
        .filter(|e| subject(e) == subject_ && what(e) == what_)
        .collect();
    assert_eq!(found.len(), 1, "{subject_} / {what_}: {found:?}");
    found[0]
}

/// The exit code the entries call for, without --strict: 1 when any value regressed.
fn code_from_entries(d: &Value) -> i32 {
    i32::from(entries(d).iter().any(|e| class(e) == "regressed"))
}

pub(crate) fn count(d: &Value, key: &str) -> u64 {
    d["counts"][key].as_u64().unwrap()
}

/// The one document's content changes as (key, old, new).
pub(crate) fn content(d: &Value) -> Vec<(String, String, String)> {
    let docs = d["docs"].as_array().unwrap();
    assert_eq!(docs.len(), 1, "one document: {docs:?}");
    docs[0]["content"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            (
                str_of(c, "key").to_string(),
                str_of(c, "old").to_string(),
                str_of(c, "new").to_string(),
            )
        })
        .collect()
}

pub(crate) fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// Reads `path` as JSON, lets `edit` change it, writes it back.
pub(crate) fn edit_json(path: &Path, edit: impl FnOnce(&mut Value)) {
    let mut v: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    edit(&mut v);
    std::fs::write(path, serde_json::to_string_pretty(&v).unwrap()).unwrap();
}

/// The solver `id` of a summary.json's value.
pub(crate) fn solver_mut<'a>(summary: &'a mut Value, id: &str) -> &'a mut Value {
    summary["solvers"]
        .as_array_mut()
        .unwrap()
        .iter_mut()
        .find(|v| v["id"] == id)
        .unwrap_or_else(|| panic!("no solver {id}"))
}

/// `scenarios/moderate.toml` run for `duration` s, with the rapier line's substeps `substeps`.
fn moderate(duration: &str, substeps: u32) -> String {
    let text = replaced(
        &shipped_text("scenarios/moderate.toml"),
        "duration = 60.0",
        &format!("duration = {duration}"),
    );
    replaced(
        &text,
        "substeps = 4, strings = [\"distance\", \"rope\", \"multibody\"]",
        &format!("substeps = {substeps}, strings = [\"distance\", \"rope\", \"multibody\"]"),
    )
}

/// The solvers the rapier line of moderate.toml makes: one per string model it lists.
const RAPIER: [&str; 3] = ["rapier-distance", "rapier-rope", "rapier-multibody"];

/// Does `subject` belong to a rapier solver: the solver itself, or a pair with one in it?
fn involves_rapier(subject: &str) -> bool {
    subject.split(" vs ").any(|part| RAPIER.contains(&part))
}

/// `moderate` written as `dir/<tag>/moderate.toml` (the file stem is the scenario's name, so
/// both sides are named `moderate`) and run into `dir/<tag>-out/`; the report folder.
fn run_moderate(
    dir: &Path,
    tag: &str,
    duration: &str,
    substeps: u32,
    solvers: Option<&str>,
) -> PathBuf {
    let sub = dir.join(tag);
    std::fs::create_dir_all(&sub).unwrap();
    let file = sub.join("moderate.toml");
    std::fs::write(&file, moderate(duration, substeps)).unwrap();
    run(&file, &dir.join(format!("{tag}-out")), "moderate", solvers)
}

#[test]
fn more_rapier_substeps_improve_the_rapier_solvers_and_touch_no_other() {
    let dir = tempfile::tempdir().unwrap();
    // 5 s of moderate, 100 samples: long enough for the errors to be well above round-off
    // (1e-5 rad), short enough for the debug profile.
    let old = run_moderate(dir.path(), "four", "5.0", 4, None);
    let new = run_moderate(dir.path(), "eight", "5.0", 8, None);
    let (d, code) = diff_json(&old, &new, &[]);

    // The inputs differ in the one setting changed, once per solver the rapier line makes.
    let mut expected: Vec<(String, String, String)> = RAPIER
        .iter()
        .map(|id| (format!("solvers[{id}].substeps"), "4".into(), "8".into()))
        .collect();
    let mut found = content(&d);
    expected.sort();
    found.sort();
    assert_eq!(found, expected);

    // The other solvers ran the same inputs in the same deterministic code: every value of
    // theirs is the same (and there are some, so this is not vacuous).
    for id in [
        "reference",
        "rk4",
        "paper-ode",
        "paper-ode-consistent",
        "box2d-distance",
        "box2d-rope",
    ] {
        let theirs: Vec<&Value> = entries(&d)
            .into_iter()
            .filter(|e| subject(e) == id)
            .collect();
        assert!(!theirs.is_empty(), "no entries for {id}");
        for e in theirs {
            assert!(!moved(e), "{id} moved: {e}");
        }
    }
    for e in entries(&d).into_iter().filter(|e| moved(e)) {
        assert!(involves_rapier(subject(e)), "not a rapier subject: {e}");
    }

    // Physics: the engine's integrator is first order in its substep (tests/it/engine.rs,
    // `slow_every_formulation_converges_at_first_order`), so twice the substeps halves the
    // splitting error against the reference: improved, by a relative change of -0.5 to within
    // the higher-order terms (measured -0.499 to -0.501; ±0.1 allowed).
    for id in RAPIER {
        for q in ["theta", "phi"] {
            let e = entry(&d, id, &format!("{q} max-abs error"));
            assert_eq!(class(e), "improved", "{e}");
            let rel = num(&e["relative"]);
            assert!((-0.6..=-0.4).contains(&rel), "{id} {q}: relative {rel}");
        }
    }
    assert_eq!(code, code_from_entries(&d));

    // The text exits the same, and its first paragraph gives the counts.
    let text = exec(&["diff", s(&old), s(&new)]);
    assert_eq!(text.code, code, "{}", text.stderr);
    let first = text.stdout.split("\n\n").next().unwrap();
    let words: Vec<&str> = first
        .split(|c: char| !c.is_ascii_digit())
        .filter(|w| !w.is_empty())
        .collect();
    for key in ["values", "improved", "regressed"] {
        let n = count(&d, key).to_string();
        assert!(words.contains(&n.as_str()), "{key} = {n} not in {first:?}");
    }
    // Something moved, so --strict exits 1 whether or not it regressed.
    assert_eq!(exec(&["diff", s(&old), s(&new), "--strict"]).code, 1);
}

#[test]
fn a_round_off_drift_is_not_a_change() {
    // The multibody string holds its length by construction (reduced coordinates): its drift
    // is the rounding of l = 1 m, below 1e-14 m (tests/it/engine.rs asserts that bound), and
    // any two such values are the same nothing. Measured over 1 s: 1.1e-16 m (half an ulp of
    // 1.0) at 4 substeps, 0 at 8; over 5 s, 2.2e-16 and 1.1e-16 m.
    let dir = tempfile::tempdir().unwrap();
    let old = run_moderate(dir.path(), "four", "1.0", 4, Some("rapier-multibody"));
    let new = run_moderate(dir.path(), "eight", "1.0", 8, Some("rapier-multibody"));
    let (d, _) = diff_json(&old, &new, &[]);
    let e = entry(&d, "rapier-multibody", "max |drift|");
    assert!(num(&e["old"]) < 1e-14 && num(&e["new"]) < 1e-14, "{e}");
    assert_eq!(
        class(e),
        "unchanged",
        "a drift at round-off classed as a change: {e}"
    );
}

#[test]
fn a_longer_run_never_improves_a_max_abs_error() {
    let dir = tempfile::tempdir().unwrap();
    // One of each kind of compared solver, 2.5 s and 5 s.
    let solvers = Some("rk4,paper-ode-consistent,rapier-rope,box2d-rope");
    let old = run_moderate(dir.path(), "short", "2.5", 4, solvers);
    let new = run_moderate(dir.path(), "long", "5.0", 4, solvers);

    // The premise: every solver is deterministic and causal, so the long run's first 2.5 s are
    // the short run's, sample for sample (checked on the CSVs' bytes, not assumed).
    let csvs: Vec<_> = std::fs::read_dir(&old)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "csv"))
        .collect();
    assert_eq!(csvs.len(), 5, "reference and four solvers: {csvs:?}");
    for f in &csvs {
        let short = std::fs::read_to_string(f).unwrap();
        let long = std::fs::read_to_string(new.join(f.file_name().unwrap())).unwrap();
        assert!(long.starts_with(&short), "{} differs", f.display());
        assert!(long.len() > short.len());
    }

    let (d, code) = diff_json(&old, &new, &[]);
    let changes = content(&d);
    assert!(!changes.is_empty());
    for (key, _, _) in &changes {
        assert!(key.starts_with("time."), "not the time: {key}");
    }
    // A max over a superset of the same samples cannot fall: every max-abs error of every
    // solver is unchanged or regressed (4 solvers x 4 quantities of them).
    let max_abs: Vec<&Value> = entries(&d)
        .into_iter()
        .filter(|e| what(e).ends_with("max-abs error"))
        .collect();
    assert_eq!(max_abs.len(), 16, "{max_abs:?}");
    for e in max_abs {
        assert!(
            matches!(class(e), "unchanged" | "regressed"),
            "a max over more samples fell: {e}"
        );
        assert!(num(&e["new"]) >= num(&e["old"]), "{e}");
    }
    // Nothing appears or vanishes but the warnings the two summaries themselves differ by
    // (the run-shorter-than-slow-period warning goes once the run outlasts the slow period).
    let codes = |folder: &Path| -> Vec<String> {
        let v: Value =
            serde_json::from_slice(&std::fs::read(folder.join("summary.json")).unwrap()).unwrap();
        v["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .map(|w| w["code"].as_str().unwrap().to_string())
            .collect()
    };
    let (was, is) = (codes(&old), codes(&new));
    for e in entries(&d) {
        match class(e) {
            "gone" => {
                // `warning <code>`: a warning is keyed by its code (and occurrence).
                let w = what(e).trim_start_matches("warning ").to_string();
                assert!(
                    subject(e) == "warnings" && was.contains(&w) && !is.contains(&w),
                    "{e}"
                );
            }
            "new" => {
                // `warning <code>`: a warning is keyed by its code (and occurrence).
                let w = what(e).trim_start_matches("warning ").to_string();
                assert!(
                    subject(e) == "warnings" && is.contains(&w) && !was.contains(&w),
                    "{e}"
                );
            }
            _ => {}
        }
    }
    let one_sided = was.iter().filter(|w| !is.contains(w)).count()
        + is.iter().filter(|w| !was.contains(w)).count();
    assert_eq!(
        (count(&d, "gone") + count(&d, "new")) as usize,
        one_sided,
        "{was:?} -> {is:?}"
    );
    assert_eq!(code, code_from_entries(&d));
}

/// `scenarios/your-model.toml` with its CSV folder, as `dir/<file>` beside `dir/your-model/`
/// (the import's path is relative to the scenario file), its text passed through `change`.
fn your_model_copy(dir: &Path, file: &str, change: impl FnOnce(String) -> String) -> PathBuf {
    if !dir.join("your-model").exists() {
        copy_dir(
            &root().join("scenarios/your-model"),
            &dir.join("your-model"),
        );
    }
    let path = dir.join(file);
    std::fs::write(&path, change(shipped_text("scenarios/your-model.toml"))).unwrap();
    path
}

/// The first harmonic's Ts as shipped, and with the 1 in (Omega^2 - 1 + mu) made 1.01.
const TS: &str = "eps * delta * (Omega^2 - 1 + mu) / D1";
const TS_CHANGED: &str = "eps * delta * (Omega^2 - 1.01 + mu) / D1";

fn with_ts_changed(text: String) -> String {
    replaced(&text, TS, TS_CHANGED)
}

/// A lower bound on formula-first-harmonic's theta max-abs error once Ts is [`TS_CHANGED`],
/// from the committed report's groups and amplitude and docs/your-model.md's numbers, not the
/// run: the reference's theta is Ts sin tau + T2 sin 2tau + R with |T2| = 6.65e-5 rad and
/// |R| <= 1.05e-6 rad. The changed formula is Ts' sin tau, Ts' = Ts (Omega^2 - 1.01 + mu) /
/// (Omega^2 - 1 + mu); at the sample nearest sin tau = ±1 (tau = w t, samples w 0.05 s apart)
/// its error is at least |Ts' - Ts| cos(w 0.05 / 2) - |T2| sin(w 0.05) - |R|, and |Ts| is at
/// least theta's amplitude less |T2| and |R|.
fn changed_first_harmonic_error_at_least() -> f64 {
    let v: Value =
        serde_json::from_slice(&std::fs::read(committed("your-model/summary.json")).unwrap())
            .unwrap();
    let (t2, r) = (6.66e-5, 1.05e-6); // 6.65e-5 rounded up: a lower bound must not be high
    let g = &v["groups"];
    let factor = num(&g["big_omega2"]) - 1.0 + num(&g["mu"]);
    let ts = num(&v["amplitudes"]["theta"]) - t2 - r;
    // tau between samples: w times the sample interval.
    let step = num(&v["scenario"]["params"]["omega"]) * num(&v["scenario"]["time"]["sample_s"]);
    ts * (0.01 / factor.abs()) * (step / 2.0).cos() - t2 * step.sin() - r
}

#[test]
fn a_changed_formula_coefficient_moves_only_that_formula() {
    let dir = tempfile::tempdir().unwrap();
    let old_file = your_model_copy(dir.path(), "old.toml", |t| t);
    let new_file = your_model_copy(dir.path(), "new.toml", with_ts_changed);
    let old = run(&old_file, &dir.path().join("a"), "your-model", None);
    let new = run(&new_file, &dir.path().join("b"), "your-model", None);
    let (d, code) = diff_json(&old, &new, &[]);

    assert_eq!(
        content(&d),
        [(
            "solvers[formula-first-harmonic].lets[Ts].expression".to_string(),
            TS.to_string(),
            TS_CHANGED.to_string()
        )]
    );
    // Only the formula moves (its checks have it as their subject too)...
    for e in entries(&d).into_iter().filter(|e| moved(e)) {
        assert_eq!(subject(e), "formula-first-harmonic", "{e}");
    }
    // ...every other solver, which never reads that formula, keeps every value...
    for id in [
        "reference",
        "rk4",
        "series-printed",
        "series-small-forcing",
        "formula-printed",
        "imported-rk4-every-second",
    ] {
        let theirs: Vec<&Value> = entries(&d)
            .into_iter()
            .filter(|e| subject(e) == id)
            .collect();
        assert!(!theirs.is_empty(), "no entries for {id}");
        assert!(theirs.iter().all(|e| !moved(e)), "{id}: {theirs:?}");
    }
    // ...and so does the formula's phi, which is Ps sin(tau): Ts is not in it.
    for what_ in [
        "phi max-abs error",
        "phi rms error",
        "phi relative error",
        "phi' max-abs error",
        "phi' rms error",
        "phi' relative error",
    ] {
        let e = entry(&d, "formula-first-harmonic", what_);
        assert_eq!(class(e), "unchanged", "{e}");
    }
    // Its theta error grows past what the first harmonic's mismatch alone forces.
    let e = entry(&d, "formula-first-harmonic", "theta max-abs error");
    assert_eq!(class(e), "regressed", "{e}");
    let bound = changed_first_harmonic_error_at_least();
    assert!(
        num(&e["new"]) >= bound && bound > 7e-5,
        "{e}: bound {bound:e}"
    );
    assert_eq!(code, code_from_entries(&d));
    assert_eq!(code, 1);
}

/// Every value of `d` is unchanged, and there are some.
fn assert_all_unchanged(d: &Value) {
    assert!(count(d, "values") > 0, "{}", d["counts"]);
    assert_eq!(count(d, "unchanged"), count(d, "values"), "{}", d["counts"]);
    for e in entries(d) {
        assert!(!moved(e), "{e}");
    }
}

#[test]
fn a_report_is_unchanged_against_itself_and_against_its_regeneration() {
    let report = committed("your-model");
    let (d, code) = diff_json(&report, &report, &[]);
    assert_eq!(code, 0);
    assert_all_unchanged(&d);
    assert_eq!(exec(&["diff", s(&report), s(&report), "--strict"]).code, 0);

    // The build is deterministic: a fresh run of the committed report's scenario states the
    // same values (paper-h200 takes a minute; your-model under a second in release).
    let dir = tempfile::tempdir().unwrap();
    let fresh = run(
        &root().join("scenarios/your-model.toml"),
        dir.path(),
        "your-model",
        None,
    );
    let (d, code) = diff_json(&report, &fresh, &[]);
    assert_eq!(code, 0);
    assert_all_unchanged(&d);
    assert!(content(&d).is_empty(), "{:?}", content(&d));
}

#[test]
fn the_committed_reports_folder_is_unchanged_against_itself() {
    // Everything under reports/: scenario reports, the mujoco ones, the sweeps and the claims
    // ledgers, each paired with itself.
    let reports = committed("");
    let r = exec(&["diff", s(&reports), s(&reports), "--format", "json"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let d: Value = serde_json::from_str(&r.stdout).unwrap();
    assert_all_unchanged(&d);
    let kinds: Vec<&str> = d["docs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|doc| str_of(doc, "kind"))
        .collect();
    for kind in ["scenario", "sweep", "claims"] {
        assert!(kinds.contains(&kind), "no {kind} in {kinds:?}");
    }
}

#[test]
fn a_committed_sweep_folder_is_read_as_a_sweep() {
    // The committed sweeps hold points.csv and summary.json but not sweep.json, which
    // .gitignore leaves out (it records local paths): still a sweep, with a status per row.
    let dir = tempfile::tempdir().unwrap();
    let sweep = dir.path().join("first-harmonic");
    std::fs::create_dir(&sweep).unwrap();
    // The files a clone has (a working tree may also hold the untracked sweep.json).
    for f in ["summary.json", "points.csv", "report.md"] {
        std::fs::copy(committed("sweeps/first-harmonic").join(f), sweep.join(f)).unwrap();
    }
    let r = exec(&["diff", s(&sweep), s(&sweep), "--format", "json"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let d: Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(d["docs"][0]["kind"], "sweep");
    assert_all_unchanged(&d);
    // One status per row of points.csv.
    let rows = std::fs::read_to_string(sweep.join("points.csv"))
        .unwrap()
        .lines()
        .count()
        - 1;
    let statuses = entries(&d)
        .into_iter()
        .filter(|e| what(e) == "status")
        .count();
    assert_eq!(statuses, rows);
}

/// A three-point sweep of the first harmonic (docs/your-model.md) over eps on paper-h200's rod,
/// 2 s each, written as `dir/<tag>.toml` and run into `dir/<tag>/`; the sweep folder. With
/// `poisoned`, theta gains `0 * (1 / (eps - 5))`: at eps = 5 that is 0 * inf = NaN, so that
/// point's formula is not finite and its row fails; at every other eps it is 0 * (a finite
/// number) = ±0, and x + ±0 = x exactly in IEEE arithmetic, so every other row is the same to
/// the bit.
fn first_harmonic_sweep(dir: &Path, tag: &str, poisoned: bool) -> PathBuf {
    let poison = if poisoned {
        " + 0 * (1 / (eps - 5))"
    } else {
        ""
    };
    let base = root().join("scenarios/paper-h200.toml");
    let text = format!(
        "name = \"poison\"\nbase = {:?}\nsolvers = [\"formula-first-harmonic\"]\n\
         [[axis]]\nkey = \"eps\"\nvalues = [5.0, 50.0, 500.0]\n[set]\n\"time.duration\" = 2.0\n\
         \"solvers.formula.first-harmonic\" = {{ theta = \"Ts * sin(tau){poison}\", \
         phi = \"Ps * sin(tau)\", let = {{ Ts = \"{TS}\", Ps = \"mu * delta * omega_n^2 / D1\" }} }}\n",
        s(&base)
    );
    let file = dir.join(format!("{tag}.toml"));
    std::fs::write(&file, text).unwrap();
    let out = dir.join(tag);
    let r = exec(&["sweep", s(&file), "--out", s(&out)]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    out.join("poison")
}

/// points.csv's rows as (point, solver, status, the whole line).
fn sweep_rows(folder: &Path) -> Vec<(String, String, String, String)> {
    let mut reader = csv::Reader::from_path(folder.join("points.csv")).unwrap();
    let header = reader.headers().unwrap().clone();
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let (point, solver, status) = (col("point"), col("solver"), col("status"));
    reader
        .records()
        .map(|r| {
            let r = r.unwrap();
            (
                r[point].to_string(),
                r[solver].to_string(),
                r[status].to_string(),
                r.iter().collect::<Vec<_>>().join(","),
            )
        })
        .collect()
}

#[test]
fn a_sweep_point_that_starts_failing_is_the_one_status_regressed() {
    let dir = tempfile::tempdir().unwrap();
    let old = first_harmonic_sweep(dir.path(), "plain", false);
    let new = first_harmonic_sweep(dir.path(), "poisoned", true);

    // The rows themselves, read from points.csv: point 1 (eps = 5) of the formula goes from
    // ok to failed, and every other row is the same line (see first_harmonic_sweep).
    let (was, is) = (sweep_rows(&old), sweep_rows(&new));
    assert_eq!(was.len(), 6, "3 points x (reference, formula)");
    assert_eq!(was.len(), is.len());
    for (a, b) in was.iter().zip(&is) {
        if a.0 == "1" && a.1 == "formula-first-harmonic" {
            assert_eq!((a.2.as_str(), b.2.as_str()), ("ok", "failed"));
        } else {
            assert_eq!(a, b);
        }
    }

    let (d, code) = diff_json(&old, &new, &[]);
    let statuses: Vec<&Value> = entries(&d)
        .into_iter()
        .filter(|e| what(e) == "status")
        .collect();
    assert_eq!(statuses.len(), 6);
    for e in &statuses {
        let poisoned =
            subject(e).starts_with("point 1 ") && subject(e).ends_with(" formula-first-harmonic");
        if poisoned {
            // A row that ran and now fails is worse.
            assert_eq!(class(e), "regressed", "{e}");
            assert_eq!((str_of(e, "old"), str_of(e, "new")), ("ok", "failed"));
        } else {
            assert_eq!(class(e), "unchanged", "{e}");
        }
    }
    assert_eq!(statuses.iter().filter(|e| moved(e)).count(), 1);
    // Nothing of another row moves: their lines are the same bytes.
    for e in entries(&d).into_iter().filter(|e| moved(e)) {
        assert!(
            subject(e).starts_with("point 1 ") && subject(e).ends_with(" formula-first-harmonic"),
            "{e}"
        );
    }
    // The sweep's one changed setting is stated, as its summary.json holds the [set] table.
    let changes = content(&d);
    assert_eq!(changes.len(), 1, "{changes:?}");
    assert_eq!(
        changes[0].0, "set.solvers.formula.first-harmonic.theta",
        "{changes:?}"
    );
    assert!(changes[0].2.contains("0 * (1 / (eps - 5))"), "{changes:?}");
    assert!(!changes[0].1.contains("eps - 5"), "{changes:?}");
    assert_eq!(code, 1);
    assert_eq!(code, code_from_entries(&d));
}

/// A copy of the committed paper ledger in `dir/claims-paper` with the first claim's verdict
/// in `world` flipped; its id, and the old holds.
fn flipped_claims(dir: &Path, world: &str) -> (PathBuf, String, bool) {
    let copy = dir.join("claims-paper");
    copy_dir(&committed("claims-paper"), &copy);
    let mut id = String::new();
    let mut was = false;
    edit_json(&copy.join("claims.json"), |v| {
        let claim = &mut v["claims"][0];
        id = claim["id"].as_str().unwrap().to_string();
        let holds = &mut claim["worlds"][world]["holds"];
        was = holds.as_bool().expect("a decided verdict");
        *holds = Value::Bool(!was);
    });
    (copy, id, was)
}

#[test]
fn a_flipped_claim_verdict_is_changed_and_fails_only_strict() {
    let ledger = committed("claims-paper");
    let (d, code) = diff_json(&ledger, &ledger, &[]);
    assert_eq!(code, 0);
    assert_all_unchanged(&d);

    let dir = tempfile::tempdir().unwrap();
    let (copy, id, was) = flipped_claims(dir.path(), "reference");
    let (d, code) = diff_json(&ledger, &copy, &[]);
    let word = |b: bool| if b { "holds" } else { "fails" };
    let e = entry(&d, &id, "verdict in reference");
    // Whether the paper's claim holds is a finding, not a quality: no better direction.
    assert_eq!(class(e), "changed", "{e}");
    assert_eq!(
        (str_of(e, "old"), str_of(e, "new")),
        (word(was), word(!was))
    );
    let moved_: Vec<&Value> = entries(&d).into_iter().filter(|e| moved(e)).collect();
    assert_eq!(moved_.len(), 1, "{moved_:?}");
    // The claims' statements are the same: only a verdict, which is not an input, differs.
    assert!(content(&d).is_empty(), "{:?}", content(&d));
    assert_eq!(code, 0);
    assert_eq!(exec(&["diff", s(&ledger), s(&copy), "--strict"]).code, 1);
}

/// A copy of the committed your-model report at `dir/<tag>/your-model` with its summary.json
/// passed through `edit`.
fn edited_report(dir: &Path, tag: &str, edit: impl FnOnce(&mut Value)) -> PathBuf {
    let copy = dir.join(tag).join("your-model");
    copy_dir(&committed("your-model"), &copy);
    edit_json(&copy.join("summary.json"), edit);
    copy
}

/// Scales formula-first-harmonic's max-abs errors of `quantities` by `factor`.
fn scale_errors(quantities: &'static [&'static str], factor: f64) -> impl FnOnce(&mut Value) {
    move |v| {
        let err = &mut solver_mut(v, "formula-first-harmonic")["error_vs_reference"];
        for q in quantities {
            let x = &mut err[*q]["max_abs"];
            *x = Value::from(num(x) * factor);
        }
    }
}

#[test]
fn strict_exits_1_on_any_change_and_0_on_none() {
    let dir = tempfile::tempdir().unwrap();
    let report = committed("your-model");
    let codes = |new: &Path| {
        (
            exec(&["diff", s(&report), s(new)]).code,
            exec(&["diff", s(&report), s(new), "--strict"]).code,
        )
    };
    // An input that changed with no value moving (the description): stated, and only --strict
    // fails on it.
    let described = edited_report(dir.path(), "described", |v| {
        v["scenario"]["description"] = "another description".into();
    });
    let (d, _) = diff_json(&report, &described, &[]);
    assert_all_unchanged(&d);
    assert_eq!(content(&d).len(), 1);
    assert_eq!(content(&d)[0].0, "description");
    assert_eq!(codes(&described), (0, 1));

    // An error halved: improved, not regressed.
    let better = edited_report(dir.path(), "better", scale_errors(&["theta"], 0.5));
    let (d, _) = diff_json(&report, &better, &[]);
    let e = entry(&d, "formula-first-harmonic", "theta max-abs error");
    assert_eq!(class(e), "improved");
    assert_eq!(count(&d, "regressed"), 0);
    assert_eq!(codes(&better), (0, 1));

    // The same error doubled: regressed, exit 1 either way.
    let worse = edited_report(dir.path(), "worse", scale_errors(&["theta"], 2.0));
    assert_eq!(codes(&worse), (1, 1));

    // A document only in OLD: gone, not nothing.
    let two = dir.path().join("two");
    copy_dir(&report, &two.join("your-model"));
    copy_dir(
        &committed("claims-your-model"),
        &two.join("claims-your-model"),
    );
    let one = dir.path().join("one");
    copy_dir(&report, &one.join("your-model"));
    let strict = exec(&["diff", s(&two), s(&one), "--strict"]).code;
    let (d, code) = diff_json(&two, &one, &[]);
    assert!(count(&d, "gone") > 0, "{}", d["counts"]);
    assert_eq!((code, strict), (0, 1));
}

/// `scenarios/your-model.toml` with Ts changed and the formula's own [check] bound removed,
/// so that every [check] passes and the regression alone is the baseline's to find.
fn regressed_without_its_check(text: String) -> String {
    let text = with_ts_changed(text);
    let line = text
        .lines()
        .find(|l| l.starts_with("formula-first-harmonic = {"))
        .expect("the formula's check")
        .to_string();
    replaced(&text, &format!("{line}\n"), "")
}

#[test]
fn check_baseline_passes_against_the_committed_reports() {
    // The committed report is what this build computes (a_report_is_unchanged_...), so its
    // scenario checked against it is unchanged, whether the baseline is the report's folder
    // or the committed folder of all of them.
    let scenario = root().join("scenarios/your-model.toml");
    for baseline in [committed("your-model"), committed("")] {
        let r = exec(&[
            "check",
            s(&scenario),
            "--baseline",
            s(&baseline),
            "--format",
            "json",
        ]);
        assert_eq!(r.code, 0, "--baseline {}: {}", baseline.display(), r.stderr);
        let v: Value = serde_json::from_str(&r.stdout).unwrap();
        let d = &v["baseline"];
        assert_eq!(d["docs"].as_array().unwrap().len(), 1, "{}", d["docs"]);
        assert_all_unchanged(d);
    }
}

#[test]
fn check_baseline_fails_on_a_regression_naming_the_solver() {
    let dir = tempfile::tempdir().unwrap();
    let copy = your_model_copy(dir.path(), "your-model.toml", regressed_without_its_check);
    // The single committed report as the baseline; the folder of them is
    // check_baseline_passes_against_the_committed_reports's.
    let baseline = committed("your-model");
    let r = exec(&[
        "check",
        s(&copy),
        "--baseline",
        s(&baseline),
        "--format",
        "json",
    ]);
    assert_eq!(r.code, 1, "{}", r.stderr);
    let v: Value = serde_json::from_str(&r.stdout).unwrap();
    // Every [check] left passes: the exit is the regression's.
    let checks = v["checks"].as_array().unwrap();
    assert!(!checks.is_empty());
    for c in checks {
        assert_eq!(c["status"], "pass", "{c}");
    }
    let d = &v["baseline"];
    let regressed: Vec<&Value> = entries(d)
        .into_iter()
        .filter(|e| class(e) == "regressed")
        .collect();
    assert!(!regressed.is_empty());
    for e in &regressed {
        assert_eq!(subject(e), "formula-first-harmonic", "{e}");
    }
    // The theta error the change forces (changed_first_harmonic_error_at_least).
    let e = entry(d, "formula-first-harmonic", "theta max-abs error");
    assert!(num(&e["new"]) >= changed_first_harmonic_error_at_least());

    // The text exits the same (what it prints is the_text_names_the_regressed_subjects's).
    let text = exec(&["check", s(&copy), "--baseline", s(&baseline)]);
    assert_eq!(text.code, 1, "{}", text.stderr);
}

#[test]
fn check_baseline_refuses_a_folder_that_is_not_a_report_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let empty = dir.path().join("empty");
    std::fs::create_dir(&empty).unwrap();
    // Refused before the scenarios are even read: a scenario that does not exist is not what
    // the message names.
    let missing = dir.path().join("no-such-scenario.toml");
    let r = exec(&["check", s(&missing), "--baseline", s(&empty)]);
    assert_eq!(r.code, 2);
    assert!(r.stderr.contains(s(&empty)), "{}", r.stderr);
    assert!(!r.stderr.contains("no-such-scenario"), "{}", r.stderr);
    // With a real scenario, paper-h200, whose solvers take a minute (measured 70 s in release
    // on two busy cores): refused in well under ten seconds, having printed no check.
    let start = Instant::now();
    let r = exec(&[
        "check",
        s(&root().join("scenarios/paper-h200.toml")),
        "--baseline",
        s(&empty),
    ]);
    assert_eq!(r.code, 2);
    assert!(r.stderr.contains(s(&empty)), "{}", r.stderr);
    assert!(r.stdout.is_empty(), "{}", r.stdout);
    assert!(
        start.elapsed().as_secs_f64() < 10.0,
        "{:?}",
        start.elapsed()
    );
}

#[test]
fn bad_inputs_exit_2_naming_the_path_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let good = committed("your-model");
    let mkdir = |name: &str| {
        let p = d.join(name);
        std::fs::create_dir_all(&p).unwrap();
        p
    };
    let empty = mkdir("empty");
    let unrelated = mkdir("unrelated");
    std::fs::write(unrelated.join("notes.txt"), "not a report\n").unwrap();
    // A report whose summary.json was cut in half (an interrupted copy).
    let truncated = mkdir("truncated").join("your-model");
    copy_dir(&good, &truncated);
    let summary = truncated.join("summary.json");
    let bytes = std::fs::read(&summary).unwrap();
    std::fs::write(&summary, &bytes[..bytes.len() / 2]).unwrap();
    // Valid JSON, another tool's.
    let foreign = mkdir("foreign");
    std::fs::write(
        foreign.join("summary.json"),
        "{\"name\": \"x\", \"values\": [1, 2]}\n",
    )
    .unwrap();
    // Two runs of moderate (named so by their file stems) that differ in rapier's substeps,
    // side by side in one folder: which one is `moderate`?
    let twice = mkdir("twice");
    let a = run_moderate(&twice, "a", "1.0", 4, Some("rapier-rope"));
    let b = run_moderate(&twice, "b", "1.0", 8, Some("rapier-rope"));
    // A sweep, and a folder holding one report.
    let sweep = first_harmonic_sweep(&mkdir("sweep"), "plain", false);
    let folder = mkdir("folder");
    copy_dir(&good, &folder.join("your-model"));
    let missing = d.join("no-such-folder");

    let out = d.join("out");
    let junit = d.join("junit.xml");
    let cases: Vec<(Vec<String>, Vec<PathBuf>)> = vec![
        (vec![s(&empty).into(), s(&good).into()], vec![empty.clone()]),
        (
            vec![s(&good).into(), s(&unrelated).into()],
            vec![unrelated.clone()],
        ),
        (vec![s(&truncated).into(), s(&good).into()], vec![summary]),
        (
            vec![s(&foreign).into(), s(&good).into()],
            vec![foreign.join("summary.json")],
        ),
        (
            vec![
                s(&foreign.join("summary.json")).into(),
                s(&good.join("summary.json")).into(),
            ],
            vec![foreign.join("summary.json")],
        ),
        (vec![s(&twice).into(), s(&folder).into()], vec![a, b]),
        (
            vec![s(&good).into(), s(&sweep).into()],
            vec![good.clone(), sweep.clone()],
        ),
        (
            vec![s(&good).into(), s(&folder).into()],
            vec![good.clone(), folder.clone()],
        ),
        (vec![s(&missing).into(), s(&good).into()], vec![missing]),
    ];
    for (args, named) in cases {
        let mut full: Vec<&str> = vec!["diff"];
        full.extend(args.iter().map(String::as_str));
        full.extend(["--out", s(&out), "--junit", s(&junit)]);
        let r = exec(&full);
        assert_eq!(r.code, 2, "{args:?}: {}{}", r.stdout, r.stderr);
        for p in named {
            assert!(
                r.stderr.contains(s(&p)),
                "{args:?}: {} not in {}",
                p.display(),
                r.stderr
            );
        }
        assert!(!out.exists(), "{args:?} wrote --out");
        assert!(!junit.exists(), "{args:?} wrote --junit");
    }
    for tolerance in ["--tolerance=-1", "--tolerance=nan", "--tolerance=inf"] {
        let r = exec(&[
            "diff",
            s(&good),
            s(&good),
            tolerance,
            "--out",
            s(&out),
            "--junit",
            s(&junit),
        ]);
        assert_eq!(r.code, 2, "{tolerance}");
        assert!(
            r.stderr.contains("--tolerance"),
            "{tolerance}: {}",
            r.stderr
        );
        assert!(!out.exists() && !junit.exists(), "{tolerance} wrote");
    }
}

#[test]
fn a_negative_tolerance_after_a_space_is_refused_naming_the_flag() {
    // `--tolerance -1` is how the help writes an option's value; the refusal should say the
    // tolerance is negative, not that `-1` is an unknown argument.
    let good = committed("your-model");
    let r = exec(&["diff", s(&good), s(&good), "--tolerance", "-1"]);
    assert_eq!(r.code, 2);
    assert!(r.stderr.contains("--tolerance"), "{}", r.stderr);
}

#[test]
fn out_writes_the_diff_folder_and_replaces_only_its_own() {
    let dir = tempfile::tempdir().unwrap();
    let report = committed("your-model");
    let worse = edited_report(dir.path(), "worse", scale_errors(&["theta"], 2.0));
    let out = dir.path().join("out");
    let folder = out.join("diff");
    let files = [
        ".solidpend",
        "diff.html",
        "diff.json",
        "diff.md",
        "diff.txt",
    ];

    assert_eq!(
        exec(&["diff", s(&report), s(&worse), "--out", s(&out)]).code,
        1
    );
    assert_eq!(crate::folders::names_in(&folder), files);
    assert_eq!(
        std::fs::read(folder.join(solidpend::output::MARKER)).unwrap(),
        solidpend::output::Kind::Diff.marker()
    );
    let written: Value =
        serde_json::from_slice(&std::fs::read(folder.join("diff.json")).unwrap()).unwrap();
    assert_eq!(written["new"], s(&worse));
    assert_eq!(count(&written, "regressed"), 1);
    for f in ["diff.txt", "diff.md", "diff.html"] {
        assert!(std::fs::metadata(folder.join(f)).unwrap().len() > 0, "{f}");
    }

    // A second diff replaces the folder whole: its JSON, and no stale file.
    std::fs::write(folder.join("stale.txt"), "left by hand\n").unwrap();
    assert_eq!(
        exec(&["diff", s(&report), s(&report), "--out", s(&out)]).code,
        0
    );
    assert_eq!(crate::folders::names_in(&folder), files);
    let written: Value =
        serde_json::from_slice(&std::fs::read(folder.join("diff.json")).unwrap()).unwrap();
    assert_eq!(written["new"], s(&report));
    assert_eq!(count(&written, "regressed"), 0);

    // A user's folder of that name, without the marker, is refused and left as it was.
    let user = dir.path().join("user");
    std::fs::create_dir_all(user.join("diff")).unwrap();
    std::fs::write(user.join("diff/notes.txt"), "mine\n").unwrap();
    let r = exec(&["diff", s(&report), s(&worse), "--out", s(&user)]);
    assert_eq!(r.code, 2);
    assert!(r.stderr.contains(s(&user.join("diff"))), "{}", r.stderr);
    assert_eq!(crate::folders::names_in(&user.join("diff")), ["notes.txt"]);
    assert_eq!(
        std::fs::read_to_string(user.join("diff/notes.txt")).unwrap(),
        "mine\n"
    );
}

/// The start tags named `name` in `xml`, which must be well-formed (every tag closed, a root).
fn elements(xml: &str, name: &[u8]) -> usize {
    use quick_xml::events::Event;
    let mut reader = quick_xml::reader::Reader::from_str(xml);
    let (mut depth, mut roots, mut found) = (0_i64, 0, 0);
    loop {
        match reader.read_event() {
            Ok(Event::Start(e)) => {
                roots += usize::from(depth == 0);
                depth += 1;
                found += usize::from(e.name().as_ref() == name);
            }
            Ok(Event::Empty(e)) => {
                roots += usize::from(depth == 0);
                found += usize::from(e.name().as_ref() == name);
            }
            Ok(Event::End(_)) => depth -= 1,
            Ok(Event::Eof) => break,
            Ok(_) => {}
            Err(e) => panic!("not well-formed XML: {e}: {xml}"),
        }
    }
    assert_eq!(depth, 0, "unclosed tags: {xml}");
    assert_eq!(roots, 1, "not one root element: {xml:?}");
    found
}

#[test]
fn junit_has_a_failure_per_regressed_value() {
    let dir = tempfile::tempdir().unwrap();
    let report = committed("your-model");
    // Two values made worse by hand (theta's and phi's max-abs errors, doubled: regressed by
    // construction, as an error is better lower), one better (theta' halved).
    let edited = edited_report(dir.path(), "edited", |v| {
        scale_errors(&["theta", "phi"], 2.0)(v);
        scale_errors(&["theta_dot"], 0.5)(v);
    });
    let junit = dir.path().join("junit.xml");
    let (d, code) = diff_json(&report, &edited, &["--junit", s(&junit)]);
    assert_eq!(code, 1);
    assert_eq!(count(&d, "regressed"), 2, "{}", d["counts"]);
    assert_eq!(count(&d, "improved"), 1, "{}", d["counts"]);
    let xml = std::fs::read_to_string(&junit).unwrap();
    assert_eq!(elements(&xml, b"failure"), 2, "{xml}");
}

#[test]
fn the_text_names_the_regressed_subjects() {
    // The text's layout is not settled; what it must do is say what regressed.
    let dir = tempfile::tempdir().unwrap();
    let report = committed("your-model");
    let worse = edited_report(dir.path(), "worse", scale_errors(&["theta"], 2.0));
    let r = exec(&["diff", s(&report), s(&worse)]);
    assert_eq!(r.code, 1);
    assert!(r.stdout.contains("formula-first-harmonic"), "{}", r.stdout);

    // check --baseline prints its checks table (which names every checked solver), then the
    // diff: it is the diff that must name the regressed one.
    let copy = your_model_copy(dir.path(), "your-model.toml", regressed_without_its_check);
    let r = exec(&["check", s(&copy), "--baseline", s(&report)]);
    assert_eq!(r.code, 1, "{}", r.stderr);
    let (_, after_table) = r
        .stdout
        .split_once(" failed\n")
        .expect("the checks table's last line");
    assert!(
        after_table.contains("formula-first-harmonic"),
        "{}",
        r.stdout
    );
}
