//! `solidpend diff` and `check --baseline` against hostile inputs, end to end through the
//! binary: a `--junit` path that is a user's file, a link, a FIFO, a folder or inside an input;
//! an `--out` inside an input; a baseline with nothing of the scenario run; an error that
//! becomes infinite or vanishes; a value stated twice; a points.csv cut at a line's end;
//! warnings raised twice with one code; a check whose bound was edited; an engine solver that
//! ran and then failed; folders reached through links (and a link loop); control characters
//! in what the JUnit XML quotes; a sweep whose base changed. Every input is a copy of a
//! committed report edited by hand (no solver runs), so the whole file takes seconds. Each test
//! asserts the exit code and that the user's data is intact, or the class the diff reports,
//! read from `--format json`.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use serde_json::Value;

use crate::diff::{
    Ran, class, committed, content, count, diff_json_by, edit_json, entries, entry, moved, num,
    root, s, solver_mut, str_of, subject, what,
};
use crate::folders::{names_in, solidpend};

/// A bound on a hang, not a speed test: every command here reads a few files (milliseconds).
const HANG: Duration = Duration::from_secs(30);

fn exec(args: &[&str]) -> Ran {
    let out = solidpend()
        .args(args)
        .timeout(HANG)
        .output()
        .unwrap_or_else(|e| panic!("{args:?} did not finish within {HANG:?}: {e}"));
    Ran {
        code: out.status.code().expect("the command exited, not killed"),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

/// A refusal: exit 2, the stderr naming `named`, nothing on stdout.
fn refused(args: &[&str], named: &str) -> Ran {
    let r = exec(args);
    assert_eq!(r.code, 2, "{args:?}: {}{}", r.stdout, r.stderr);
    assert!(
        r.stderr.contains(named),
        "{args:?}: {named:?} not in {}",
        r.stderr
    );
    assert!(r.stdout.is_empty(), "{args:?} printed {}", r.stdout);
    r
}

/// `solidpend diff old new --format json extra...`, bounded by [`HANG`]: the parsed output
/// and the exit code.
fn diff_json(old: &Path, new: &Path, extra: &[&str]) -> (Value, i32) {
    diff_json_by(exec, old, new, extra)
}

/// The values that are not unchanged.
fn moved_entries(d: &Value) -> Vec<&Value> {
    entries(d).into_iter().filter(|e| moved(e)).collect()
}

/// The committed scenario report `rel` copied as `dir/<tag>/<its folder name>`: summary.json,
/// and run.json when the committed folder has one (a report's values are all in
/// summary.json). Passed through `edit`; the copy's folder.
fn report_copy(dir: &Path, rel: &str, tag: &str, edit: impl FnOnce(&mut Value)) -> PathBuf {
    let from = committed(rel);
    let copy = dir.join(tag).join(from.file_name().unwrap());
    std::fs::create_dir_all(&copy).unwrap();
    for f in ["summary.json", "run.json"] {
        if from.join(f).is_file() {
            std::fs::copy(from.join(f), copy.join(f)).unwrap();
        }
    }
    edit_json(&copy.join("summary.json"), edit);
    copy
}

/// A copy of the committed sweep reports/sweeps/first-harmonic as `dir/<tag>/first-harmonic`
/// (summary.json and points.csv, as a clone has them: no sweep.json), its points.csv's lines
/// (header first, no line ends) passed through `edit`.
fn sweep_copy(dir: &Path, tag: &str, edit: impl FnOnce(&mut Vec<String>)) -> PathBuf {
    let from = committed("sweeps/first-harmonic");
    let copy = dir.join(tag).join("first-harmonic");
    std::fs::create_dir_all(&copy).unwrap();
    std::fs::copy(from.join("summary.json"), copy.join("summary.json")).unwrap();
    let text = std::fs::read_to_string(from.join("points.csv")).unwrap();
    assert!(text.ends_with('\n'), "points.csv ends with a line end");
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    edit(&mut lines);
    let mut out = lines.join("\n");
    out.push('\n');
    std::fs::write(copy.join("points.csv"), out).unwrap();
    copy
}

/// The index of `column` in points.csv's header line. The committed file quotes no cell (no
/// field holds a comma), so a line splits on commas.
fn column(lines: &[String], name: &str) -> usize {
    assert!(!lines.iter().any(|l| l.contains('"')), "a quoted cell");
    lines[0]
        .split(',')
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name} in {}", lines[0]))
}

/// `line` with its cell `i` replaced by `cell`.
fn with_cell(line: &str, i: usize, cell: &str) -> String {
    let mut cells: Vec<&str> = line.split(',').collect();
    cells[i] = cell;
    cells.join(",")
}

fn strs(v: &[String]) -> Vec<&str> {
    v.iter().map(String::as_str).collect()
}

/// A symbolic link at `link` to `to`.
fn symlink(to: &Path, link: &Path) {
    std::os::unix::fs::symlink(to, link).unwrap();
}

fn mkfifo(path: &Path) {
    let c = std::ffi::CString::new(s(path)).unwrap();
    // SAFETY: mkfifo reads a NUL-terminated path and touches nothing else.
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
}

/// Everything below `dir` as (path relative to it, bytes; links as `-> target`), sorted: a
/// folder's whole state, to compare before and after a refused command.
fn snapshot(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    fn walk(base: &Path, at: &Path, out: &mut Vec<(PathBuf, Vec<u8>)>) {
        for e in std::fs::read_dir(at).unwrap() {
            let p = e.unwrap().path();
            let rel = p.strip_prefix(base).unwrap().to_path_buf();
            let meta = std::fs::symlink_metadata(&p).unwrap();
            if meta.file_type().is_symlink() {
                let to = std::fs::read_link(&p).unwrap();
                out.push((rel, format!("-> {}", to.display()).into_bytes()));
            } else if meta.is_dir() {
                out.push((rel, b"(folder)".to_vec()));
                walk(base, &p, out);
            } else {
                out.push((rel, std::fs::read(&p).unwrap()));
            }
        }
    }
    let mut out = Vec::new();
    walk(dir, dir, &mut out);
    out.sort();
    out
}

/// A copy of the committed your-model report with formula-first-harmonic's theta max-abs
/// error multiplied by `factor`: by construction improved below 1, regressed above.
fn scaled_theta(dir: &Path, tag: &str, factor: f64) -> PathBuf {
    report_copy(dir, "your-model", tag, |v| {
        let x =
            &mut solver_mut(v, "formula-first-harmonic")["error_vs_reference"]["theta"]["max_abs"];
        *x = Value::from(num(x) * factor);
    })
}

#[test]
fn junit_never_replaces_a_file_link_fifo_or_folder_it_did_not_write() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let report = committed("your-model");
    let better = scaled_theta(d, "better", 0.5);
    let diff_to = |junit: &Path| {
        vec![
            "diff".to_string(),
            s(&report).to_string(),
            s(&better).to_string(),
            "--junit".to_string(),
            s(junit).to_string(),
        ]
    };

    // A file of the user's.
    let file = d.join("results.xml");
    std::fs::write(&file, "precious\n").unwrap();
    refused(&strs(&diff_to(&file)), s(&file));
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "precious\n");

    // A link to a file of the user's: neither replaced nor written through.
    let target = d.join("target.txt");
    std::fs::write(&target, "precious\n").unwrap();
    let link = d.join("link.xml");
    symlink(&target, &link);
    refused(&strs(&diff_to(&link)), s(&link));
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert_eq!(std::fs::read_link(&link).unwrap(), target);
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "precious\n");

    // A FIFO: refused without opening it (a write would block with no reader; exec bounds a
    // hang), and still a FIFO.
    let fifo = d.join("fifo.xml");
    mkfifo(&fifo);
    let start = Instant::now();
    refused(&strs(&diff_to(&fifo)), s(&fifo));
    assert!(
        start.elapsed() < Duration::from_secs(10),
        "{:?}",
        start.elapsed()
    );
    {
        use std::os::unix::fs::FileTypeExt as _;
        assert!(
            std::fs::symlink_metadata(&fifo)
                .unwrap()
                .file_type()
                .is_fifo()
        );
    }

    // A folder, empty as it was.
    let folder = d.join("folder.xml");
    std::fs::create_dir(&folder).unwrap();
    refused(&strs(&diff_to(&folder)), s(&folder));
    assert!(folder.is_dir());
    assert!(names_in(&folder).is_empty());

    // A JUnit file an earlier diff wrote is its own, and replaced.
    let own = d.join("own.xml");
    let r = exec(&["diff", s(&report), s(&report), "--junit", s(&own)]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let first = std::fs::read_to_string(&own).unwrap();
    assert!(!first.contains("improved"), "{first}");
    let r = exec(&strs(&diff_to(&own)));
    assert_eq!(r.code, 0, "an improvement only: {}", r.stderr);
    let second = std::fs::read_to_string(&own).unwrap();
    assert_ne!(first, second);
    assert!(second.contains("improved"), "{second}");
}

#[test]
fn junit_inside_an_input_is_refused_before_it_exists() {
    let dir = tempfile::tempdir().unwrap();
    let old = report_copy(dir.path(), "your-model", "old", |_| {});
    let new = scaled_theta(dir.path(), "new", 0.5);
    let (was_old, was_new) = (snapshot(&old), snapshot(&new));
    for junit in [old.join("junit.xml"), new.join("sub/dir/j.xml")] {
        refused(&["diff", s(&old), s(&new), "--junit", s(&junit)], s(&junit));
        assert!(!junit.exists(), "{} was written", junit.display());
        assert!(!new.join("sub").exists(), "a folder was made in NEW");
        assert_eq!(snapshot(&old), was_old);
        assert_eq!(snapshot(&new), was_new);
    }
}

#[test]
fn out_inside_an_input_or_beside_its_own_junit_is_refused_writing_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let old = report_copy(dir.path(), "your-model", "old", |_| {});
    let new = scaled_theta(dir.path(), "new", 2.0);
    let (was_old, was_new) = (snapshot(&old), snapshot(&new));
    for out in [old.clone(), old.join("sub"), new.clone()] {
        let r = refused(&["diff", s(&old), s(&new), "--out", s(&out)], s(&out));
        assert!(r.stderr.contains("--out"), "{}", r.stderr);
        assert_eq!(snapshot(&old), was_old, "--out {}", out.display());
        assert_eq!(snapshot(&new), was_new, "--out {}", out.display());
    }
    assert!(!old.join("sub").exists() && !old.join("diff").exists());

    // --junit inside the folder --out writes: refused before either is written.
    let x = dir.path().join("x");
    std::fs::create_dir(&x).unwrap();
    let junit = x.join("diff/diff.json");
    refused(
        &[
            "diff",
            s(&old),
            s(&new),
            "--out",
            s(&x),
            "--junit",
            s(&junit),
        ],
        "--junit",
    );
    assert!(!x.join("diff").exists(), "{:?}", names_in(&x));
    assert!(names_in(&x).is_empty(), "{:?}", names_in(&x));
}

#[test]
fn check_junit_at_the_baselines_summary_is_refused_before_any_solver() {
    let dir = tempfile::tempdir().unwrap();
    let baseline = dir.path().join("baseline");
    let report = report_copy(&baseline, "your-model", "", |_| {});
    assert_eq!(report, baseline.join("your-model"));
    let summary = report.join("summary.json");
    let before = std::fs::read(&summary).unwrap();
    let scenario = root().join("scenarios/your-model.toml");
    let start = Instant::now();
    for junit in [summary.clone(), report.join("junit.xml")] {
        refused(
            &[
                "check",
                s(&scenario),
                "--baseline",
                s(&baseline),
                "--junit",
                s(&junit),
            ],
            "--junit",
        );
    }
    assert!(
        start.elapsed() < Duration::from_secs(10),
        "{:?}",
        start.elapsed()
    );
    assert_eq!(std::fs::read(&summary).unwrap(), before);
    assert!(!report.join("junit.xml").exists());
}

#[test]
fn check_baseline_without_a_report_of_the_scenario_is_refused_before_any_solver() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = root().join("scenarios/your-model.toml");
    // Only a sweep: no scenario report at all.
    let sweeps = dir.path().join("sweeps");
    sweep_copy(&sweeps, "", |_| {});
    // Only another scenario's report.
    let other = dir.path().join("other");
    report_copy(&other, "paper-h200", "", |_| {});
    for baseline in [&sweeps, &other] {
        let start = Instant::now();
        let r = refused(
            &["check", s(&scenario), "--baseline", s(baseline)],
            "--baseline",
        );
        assert!(r.stderr.contains(s(baseline)), "{}", r.stderr);
        assert!(
            start.elapsed() < Duration::from_secs(10),
            "--baseline {}: {:?}",
            baseline.display(),
            start.elapsed()
        );
    }
    // The second names what it lacks: a report of the scenario run.
    let r = exec(&["check", s(&scenario), "--baseline", s(&other)]);
    assert!(r.stderr.contains("your-model"), "{}", r.stderr);
}

#[test]
fn an_error_that_becomes_infinite_or_vanishes_is_regressed() {
    let dir = tempfile::tempdir().unwrap();

    // A sweep's cell: the first ok row with a stated theta error gets `inf`.
    let old = sweep_copy(dir.path(), "old", |_| {});
    let mut row = String::new();
    let new = sweep_copy(dir.path(), "inf", |lines| {
        let (theta, status) = (column(lines, "theta_max_abs"), column(lines, "status"));
        let i = (1..lines.len())
            .find(|&i| {
                let cells: Vec<&str> = lines[i].split(',').collect();
                cells[status] == "ok" && !cells[theta].is_empty()
            })
            .expect("an ok row with a theta error");
        lines[i] = with_cell(&lines[i], theta, "inf");
        row = lines[i].clone();
    });
    let (d, code) = diff_json(&old, &new, &[]);
    let m = moved_entries(&d);
    assert_eq!(m.len(), 1, "{m:?}");
    assert_eq!(what(m[0]), "theta max-abs error", "{}", m[0]);
    assert!(subject(m[0]).starts_with("point 1 "), "{} for {row}", m[0]);
    assert_eq!(class(m[0]), "regressed", "{}", m[0]);
    assert_eq!(code, 1);

    // A scenario's error stated as null (a NaN serializes so): regressed; and back, improved.
    let report = report_copy(dir.path(), "your-model", "number", |_| {});
    let nulled = report_copy(dir.path(), "your-model", "null", |v| {
        solver_mut(v, "formula-first-harmonic")["error_vs_reference"]["theta"]["max_abs"] =
            Value::Null;
    });
    let (d, code) = diff_json(&report, &nulled, &[]);
    let e = entry(&d, "formula-first-harmonic", "theta max-abs error");
    assert_eq!(class(e), "regressed", "{e}");
    assert!(e["new"].is_null(), "{e}");
    assert_eq!(moved_entries(&d).len(), 1, "{:?}", moved_entries(&d));
    assert_eq!(code, 1);

    let (d, code) = diff_json(&nulled, &report, &[]);
    let e = entry(&d, "formula-first-harmonic", "theta max-abs error");
    assert_eq!(class(e), "improved", "{e}");
    assert_eq!(moved_entries(&d).len(), 1, "{:?}", moved_entries(&d));
    assert_eq!(code, 0);
}

#[test]
fn a_value_stated_twice_is_refused() {
    let dir = tempfile::tempdir().unwrap();

    // A summary.json with one solver's entry twice.
    let report = report_copy(dir.path(), "your-model", "one", |_| {});
    let twice = report_copy(dir.path(), "your-model", "twice", |v| {
        let copy = solver_mut(v, "rk4").clone();
        v["solvers"].as_array_mut().unwrap().push(copy);
    });
    let r = refused(&["diff", s(&report), s(&twice)], s(&twice));
    assert!(r.stderr.contains("twice"), "{}", r.stderr);

    // A points.csv with one data row twice, summary.json counting it (as a merge of two
    // shards holding one point would): the duplicate itself is what is refused.
    let old = sweep_copy(dir.path(), "old", |_| {});
    let counted = sweep_copy(dir.path(), "counted", |lines| {
        let row = lines[2].clone();
        lines.push(row);
    });
    edit_json(&counted.join("summary.json"), |v| {
        let ok = &mut v["summary"]["counts"]["ok"];
        *ok = Value::from(ok.as_u64().unwrap() + 1);
    });
    let r = refused(&["diff", s(&old), s(&counted)], s(&counted));
    assert!(r.stderr.contains("twice"), "{}", r.stderr);

    // The same row twice in points.csv alone: a row too many is not a truncation, and the
    // message must say what is wrong.
    let dup = sweep_copy(dir.path(), "dup", |lines| {
        let row = lines[2].clone();
        lines.push(row);
    });
    let r = refused(&["diff", s(&old), s(&dup)], s(&dup));
    assert!(
        r.stderr.contains("twice"),
        "a duplicated row not named as such: {}",
        r.stderr
    );
}

#[test]
fn a_points_csv_cut_at_a_line_end_is_refused_as_truncated() {
    let dir = tempfile::tempdir().unwrap();
    let old = sweep_copy(dir.path(), "old", |_| {});
    let header = sweep_copy(dir.path(), "header", |lines| lines.truncate(1));
    let half = sweep_copy(dir.path(), "half", |lines| {
        let n = lines.len();
        lines.truncate(n / 2);
    });
    for cut in [header, half] {
        let points = cut.join("points.csv");
        let before = std::fs::read(&points).unwrap();
        let r = refused(&["diff", s(&old), s(&cut)], s(&points));
        assert!(r.stderr.contains("truncated"), "{}", r.stderr);
        assert_eq!(std::fs::read(&points).unwrap(), before);
    }
}

#[test]
fn a_second_warning_of_one_code_that_goes_is_reported() {
    let dir = tempfile::tempdir().unwrap();
    let rel = "mujoco/mujoco-slack-string";
    let old = report_copy(dir.path(), rel, "old", |_| {});
    let codes: Vec<String> = {
        let v: Value =
            serde_json::from_slice(&std::fs::read(old.join("summary.json")).unwrap()).unwrap();
        v["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .map(|w| str_of(w, "code").to_string())
            .collect()
    };
    assert_eq!(
        codes.iter().filter(|c| *c == "string-slack").count(),
        2,
        "{codes:?}"
    );
    let second = codes
        .iter()
        .enumerate()
        .filter(|(_, c)| *c == "string-slack")
        .nth(1)
        .unwrap()
        .0;
    let new = report_copy(dir.path(), rel, "new", |v| {
        v["warnings"].as_array_mut().unwrap().remove(second);
    });
    let (d, code) = diff_json(&old, &new, &[]);
    let m = moved_entries(&d);
    assert_eq!(m.len(), 1, "{m:?}");
    assert_eq!(class(m[0]), "gone", "{}", m[0]);
    assert_eq!(subject(m[0]), "warnings", "{}", m[0]);
    assert!(what(m[0]).starts_with("warning string-slack"), "{}", m[0]);
    assert_eq!(code, 0);
    assert_eq!(exec(&["diff", s(&old), s(&new), "--strict"]).code, 1);
}

#[test]
fn a_check_whose_bound_was_edited_and_now_fails_is_regressed() {
    let dir = tempfile::tempdir().unwrap();
    let old = report_copy(dir.path(), "your-model", "old", |_| {});
    // rk4's theta max-abs check, bound 1e-12 and passing (measured 2.1e-15): the bound made
    // 1e-16, below what is measured, so it fails.
    let mut shown = (String::new(), String::new());
    let new = report_copy(dir.path(), "your-model", "new", |v| {
        let is = |c: &Value| {
            c["solver"] == "rk4" && c["quantity"] == "theta" && c["metric"] == "max-abs"
        };
        let i = v["checks"]
            .as_array()
            .unwrap()
            .iter()
            .position(is)
            .expect("rk4's theta check");
        let j = v["scenario"]["checks"]
            .as_array()
            .unwrap()
            .iter()
            .position(is)
            .expect("rk4's theta check in the scenario");
        let result = &mut v["checks"][i];
        assert_eq!(result["status"], "pass");
        assert!(num(&result["measured"]) > 1e-16);
        shown.0 = result["max"].to_string();
        result["max"] = Value::from(1e-16);
        result["status"] = "fail".into();
        v["scenario"]["checks"][j]["max"] = Value::from(1e-16);
        shown.1 = v["scenario"]["checks"][j]["max"].to_string();
    });
    let (d, code) = diff_json(&old, &new, &[]);
    let e = entry(&d, "rk4", "check theta max-abs");
    assert_eq!(class(e), "regressed", "{e}");
    assert_eq!((str_of(e, "old"), str_of(e, "new")), ("pass", "fail"));
    assert_eq!(moved_entries(&d).len(), 1, "{:?}", moved_entries(&d));
    assert_eq!(code, 1);
    assert_eq!(
        content(&d),
        [(
            "checks[rk4 theta max-abs].max".to_string(),
            shown.0.clone(),
            shown.1.clone()
        )]
    );
}

#[test]
fn an_engine_solver_that_ran_and_then_failed_is_regressed_with_no_input_change() {
    let dir = tempfile::tempdir().unwrap();
    let id = "rapier-rope";
    let old = report_copy(dir.path(), "paper-h200", "old", |_| {});
    let new = report_copy(dir.path(), "paper-h200", "new", |v| {
        let solvers = v["solvers"].as_array_mut().unwrap();
        let at = solvers
            .iter()
            .position(|x| x["id"] == id)
            .expect("rapier-rope ran");
        solvers.remove(at);
        v["failed"].as_array_mut().unwrap().push(serde_json::json!({
            "solver": id,
            "t_s": 12.5,
            "message": "the string's constraint diverged",
        }));
        // A failed solver has no energy budget and is in no pair.
        let engines = &mut v["engines"];
        engines["solvers"]
            .as_array_mut()
            .unwrap()
            .retain(|e| e["id"] != id);
        engines["pairs"]
            .as_array_mut()
            .unwrap()
            .retain(|p| p["a"] != id && p["b"] != id);
    });
    let (d, code) = diff_json(&old, &new, &[]);
    let e = entry(&d, id, "run");
    assert_eq!(class(e), "regressed", "{e}");
    assert_eq!((str_of(e, "old"), str_of(e, "new")), ("ran", "failed"));
    assert_eq!(code, 1);
    // The scenario is the same file: no difference in the inputs.
    assert!(content(&d).is_empty(), "{:?}", content(&d));
    // Nothing of another solver moved.
    for e in moved_entries(&d) {
        assert!(subject(e).split(" vs ").any(|p| p == id), "{e}");
    }
}

#[test]
fn a_link_to_a_report_folder_is_followed_and_a_link_loop_ends() {
    let dir = tempfile::tempdir().unwrap();
    let report = report_copy(dir.path(), "your-model", "kept", |_| {});
    let l = dir.path().join("l");
    std::fs::create_dir(&l).unwrap();
    symlink(&report, &l.join("x"));
    let docs = |d: &Value| d["docs"].as_array().unwrap().len();
    let (d, code) = diff_json(&l, &l, &[]);
    assert_eq!(code, 0);
    assert_eq!(docs(&d), 1, "{}", d["docs"]);
    assert_eq!(d["docs"][0]["name"], "your-model");
    assert!(count(&d, "values") > 0);

    // A link back to the folder itself: each real folder is read once, and the diff ends
    // (exec bounds a hang).
    symlink(&l, &l.join("loop"));
    let start = Instant::now();
    let (d, code) = diff_json(&l, &l, &[]);
    assert!(
        start.elapsed() < Duration::from_secs(10),
        "{:?}",
        start.elapsed()
    );
    assert_eq!(code, 0);
    assert_eq!(docs(&d), 1, "{}", d["docs"]);
}

#[test]
fn control_characters_never_reach_the_junit_xml() {
    use quick_xml::events::Event;
    let dir = tempfile::tempdir().unwrap();
    let old = report_copy(dir.path(), "your-model", "old", |_| {});
    let new = report_copy(dir.path(), "your-model", "new", |v| {
        v["scenario"]["description"] = "a bell \u{7} and an escape \u{1b} in it".into();
        let x =
            &mut solver_mut(v, "formula-first-harmonic")["error_vs_reference"]["theta"]["max_abs"];
        *x = Value::from(num(x) * 2.0);
    });
    let junit = dir.path().join("junit.xml");
    let (d, code) = diff_json(&old, &new, &["--junit", s(&junit)]);
    assert_eq!(code, 1);
    assert_eq!(count(&d, "regressed"), 1, "{}", d["counts"]);
    assert!(
        content(&d)
            .iter()
            .any(|(k, _, n)| k == "description" && n.contains('\u{7}')),
        "{:?}",
        content(&d)
    );
    let xml = std::fs::read_to_string(&junit).unwrap();
    // XML 1.0 allows no control character but tab, line feed and carriage return.
    let bad: Vec<char> = xml
        .chars()
        .filter(|c| (*c as u32) < 0x20 && !matches!(c, '\t' | '\n' | '\r'))
        .collect();
    assert!(bad.is_empty(), "{bad:?} in {xml}");
    // Read to the end, every tag closed, one failure (the regressed error).
    let mut reader = quick_xml::reader::Reader::from_str(&xml);
    let (mut depth, mut failures, mut events) = (0_i64, 0, 0);
    loop {
        match reader.read_event() {
            Ok(Event::Start(_)) => depth += 1,
            Ok(Event::End(_)) => depth -= 1,
            Ok(Event::Empty(e)) => failures += usize::from(e.name().as_ref() == b"failure"),
            Ok(Event::Text(t)) => {
                t.unescape()
                    .unwrap_or_else(|e| panic!("bad text ({e}): {xml}"));
            }
            Ok(Event::Eof) => break,
            Ok(_) => {}
            Err(e) => panic!(
                "not well-formed XML at {}: {e}: {xml}",
                reader.buffer_position()
            ),
        }
        events += 1;
    }
    assert_eq!(depth, 0, "unclosed tags: {xml}");
    assert_eq!(failures, 1, "{xml}");
    assert!(events > 3, "{xml}");
}

#[test]
fn a_sweep_whose_base_changed_pairs_its_rows_and_states_the_groups() {
    let dir = tempfile::tempdir().unwrap();
    let old = sweep_copy(dir.path(), "old", |_| {});
    let mut edited = 0;
    let new = sweep_copy(dir.path(), "new", |lines| {
        let (point, sigma) = (column(lines, "point"), column(lines, "sigma"));
        for line in lines.iter_mut().skip(1) {
            let cells: Vec<String> = line.split(',').map(str::to_string).collect();
            if cells[point] == "1" {
                let v: f64 = cells[sigma].parse().unwrap();
                *line = with_cell(line, sigma, &(v * 1.5).to_string());
                edited += 1;
            }
        }
    });
    assert!(edited >= 2, "point 1 has a row per solver: {edited}");
    let (d, code) = diff_json(&old, &new, &[]);
    assert_eq!(count(&d, "new"), 0, "{}", d["counts"]);
    assert_eq!(count(&d, "gone"), 0, "{}", d["counts"]);
    let rows = std::fs::read_to_string(old.join("points.csv"))
        .unwrap()
        .lines()
        .count()
        - 1;
    let statuses = entries(&d)
        .into_iter()
        .filter(|e| what(e) == "status")
        .count();
    assert_eq!(statuses, rows);
    assert!(moved_entries(&d).is_empty(), "{:?}", moved_entries(&d));
    let changes = content(&d);
    assert_eq!(changes.len(), 1, "{changes:?}");
    assert!(changes[0].0.contains("groups"), "{changes:?}");
    assert!(changes[0].1.contains("sigma=") && changes[0].1 != changes[0].2);
    assert_eq!(code, 0);
    assert_eq!(exec(&["diff", s(&old), s(&new), "--strict"]).code, 1);
}

/// A figure is not a value, but one that differs, or that one side lacks, is listed and
/// counts as a change for `--strict`: a report that lost its errors.svg is not "nothing".
#[test]
fn a_figure_that_differs_or_is_gone_is_listed_and_fails_only_strict() {
    let dir = tempfile::tempdir().unwrap();
    let old = report_copy(dir.path(), "your-model", "old", |_| {});
    let new = report_copy(dir.path(), "your-model", "new", |_| {});
    for f in ["errors.svg", "phase.svg"] {
        std::fs::copy(committed("your-model").join(f), old.join(f)).unwrap();
    }
    // NEW: errors.svg with one byte more, phase.svg gone.
    let mut bytes = std::fs::read(committed("your-model").join("errors.svg")).unwrap();
    bytes.extend_from_slice(b"<!-- x -->\n");
    std::fs::write(new.join("errors.svg"), bytes).unwrap();
    let (d, code) = diff_json(&old, &new, &[]);
    assert_eq!(code, 0, "figures alone are no regression");
    let figures: Vec<&str> = d["docs"][0]["figures"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| str_of(f, "name"))
        .collect();
    assert_eq!(figures, ["errors.svg", "phase.svg"]);
    assert_eq!(count(&d, "unchanged"), count(&d, "values"));
    let (_, strict) = diff_json(&old, &new, &["--strict"]);
    assert_eq!(strict, 1);
    let text = exec(&["diff", s(&old), s(&new)]);
    assert!(
        text.stdout
            .contains("Figures that differ: errors.svg, phase.svg"),
        "{}",
        text.stdout
    );
}
