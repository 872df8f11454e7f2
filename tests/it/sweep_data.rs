//! A sweep's data read back is never trusted: an edited row of points.csv or of a shard is
//! refused on resume and on merge, naming the file, line, column and value; a shard of
//! another sweep of the same name is refused by its identity stamp; a split into more shards
//! than points, a shard file named with a huge N and malformed Slurm variables are refused
//! briefly, before any work; and a shard's status prints as JSON.

use std::path::{Path, PathBuf};

use assert_cmd::Command;

fn solidpend() -> Command {
    let mut c = Command::cargo_bin("solidpend").unwrap();
    for v in [
        "SLURM_ARRAY_TASK_ID",
        "SLURM_ARRAY_TASK_MIN",
        "SLURM_ARRAY_TASK_COUNT",
        "SLURM_ARRAY_TASK_STEP",
    ] {
        c.env_remove(v);
    }
    c
}

/// Three cheap points (one second of `moderate`) of rk4 and paper-ode: both ok everywhere,
/// with errors above zero.
fn tiny(dir: &Path, name: &str, base: &Path) -> PathBuf {
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(
        &path,
        format!(
            "name = \"{name}\"\nbase = {:?}\nsolvers = [\"rk4\", \"paper-ode\"]\n[[axis]]\n\
             key = \"anchor.a\"\nvalues = [0.05, 0.1, 0.15]\n[set]\n\"time.duration\" = 1.0\n",
            base.display().to_string()
        ),
    )
    .unwrap();
    path
}

fn moderate() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenarios/moderate.toml")
}

fn sweep(file: &Path, out: &Path, extra: &[&str]) -> assert_cmd::assert::Assert {
    solidpend()
        .args([
            "sweep",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .args(extra)
        .assert()
}

fn merge(folder: &Path) -> assert_cmd::assert::Assert {
    solidpend()
        .args(["sweep-merge", folder.to_str().unwrap()])
        .assert()
}

fn stderr(a: &assert_cmd::assert::Assert) -> String {
    String::from_utf8_lossy(&a.get_output().stderr).into_owned()
}

/// `text` (a journal) with column `column` of line `line` (1-based, the header is line 1)
/// set to `value`. The rows edited here are ok rows, whose fields hold no commas.
fn edit(text: &str, line: usize, column: &str, value: &str) -> String {
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let c = lines[0]
        .split(',')
        .position(|h| h == column)
        .unwrap_or_else(|| panic!("no column {column}"));
    let mut fields: Vec<&str> = lines[line - 1].split(',').collect();
    fields[c] = value;
    lines[line - 1] = fields.join(",");
    lines.join("\n") + "\n"
}

/// Each edit: line, column, value, and what the message says besides them. Line 2 is point 1's
/// reference row, line 3 its rk4 row (the solvers sort in registry order: reference, rk4,
/// paper-ode).
const EDITS: [(usize, &str, &str, &str); 8] = [
    (3, "anchor.a", "0.06", "point 1 has anchor.a = 0.05"),
    (3, "eps", "2.5", "point 1 has eps = 2.0"),
    (3, "status", "refused", "a refused row ran nothing"),
    (3, "status", "failed", "a failed row says why"),
    (3, "theta_max_abs", "NaN", "finite and >= 0"),
    (3, "phi_rms", "-0.001", "finite and >= 0"),
    (3, "theta_rel", "NaN", "max-abs over the amplitude"),
    (
        3,
        "solver",
        "series-printed",
        "this sweep writes rows for reference, rk4, paper-ode",
    ),
];

fn assert_refused(a: &assert_cmd::assert::Assert, file: &str, e: (usize, &str, &str, &str)) {
    let (line, column, value, rule) = e;
    let err = stderr(a);
    let at = format!("{file}: line {line}, column `{column}` = {value}");
    assert!(
        err.contains(&at) && err.contains(rule),
        "{column} = {value}: {err}"
    );
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn edited_rows_are_refused_on_resume_naming_the_line_column_and_value() {
    let dir = tempfile::tempdir().unwrap();
    let file = tiny(dir.path(), "edited", &moderate());
    let out = dir.path().join("out");
    sweep(&file, &out, &[]).success();
    let points = out.join("edited/points.csv");
    let whole = std::fs::read_to_string(&points).unwrap();
    for e in EDITS {
        let (line, column, value, _) = e;
        let bad = edit(&whole, line, column, value);
        std::fs::write(&points, &bad).unwrap();
        let a = sweep(&file, &out, &[]).code(2);
        assert_refused(&a, &points.display().to_string(), e);
        assert_eq!(
            std::fs::read_to_string(&points).unwrap(),
            bad,
            "the refused journal is left as it was"
        );
    }
    // What the code can produce is kept: a quantity the reference holds at zero and the
    // solver matches exactly has max-abs 0 and relative 0 / 0 = NaN.
    let legit = edit(
        &edit(&whole, 3, "theta_max_abs", "0.0"),
        3,
        "theta_rel",
        "NaN",
    );
    std::fs::write(&points, &legit).unwrap();
    sweep(&file, &out, &[]).success();
    assert_eq!(std::fs::read_to_string(&points).unwrap(), legit);
}

#[test]
fn edited_shard_rows_and_a_foreign_shard_are_refused_on_merge() {
    let dir = tempfile::tempdir().unwrap();
    let file = tiny(dir.path(), "twin", &moderate());
    let out = dir.path().join("out");
    // One worker journals the points in order, so line 3 is point 1's rk4 row here too.
    for k in ["1/2", "2/2"] {
        sweep(&file, &out, &["--shard", k, "--jobs", "1"]).success();
    }
    let folder = out.join("twin");
    let shard = folder.join("shards/1-of-2.csv");
    let whole = std::fs::read_to_string(&shard).unwrap();
    for e in EDITS {
        let (line, column, value, _) = e;
        std::fs::write(&shard, edit(&whole, line, column, value)).unwrap();
        let a = merge(&folder).code(2);
        assert_refused(&a, &shard.display().to_string(), e);
        assert!(!folder.join("points.csv").exists(), "nothing merged");
    }
    std::fs::write(&shard, &whole).unwrap();

    // The same sweep over another base (the same physics, one comment more) run elsewhere:
    // its shard 2 copied in, journal and stamp, merges silently without the stamp's check.
    let other = dir.path().join("other-base.toml");
    let base = std::fs::read_to_string(moderate()).unwrap() + "\n# another base\n";
    std::fs::write(&other, base).unwrap();
    let elsewhere = dir.path().join("elsewhere");
    std::fs::create_dir(&elsewhere).unwrap();
    let foreign = tiny(&elsewhere, "twin", &other);
    let out2 = dir.path().join("out2");
    sweep(&foreign, &out2, &["--shard", "2/2"]).success();
    for f in std::fs::read_dir(out2.join("twin/shards")).unwrap() {
        let f = f.unwrap();
        std::fs::copy(f.path(), folder.join("shards").join(f.file_name())).unwrap();
    }
    let a = merge(&folder).code(2);
    let err = stderr(&a);
    assert!(
        err.contains("2-of-2.csv") && err.contains("is not of this sweep"),
        "{err}"
    );
    assert!(!folder.join("points.csv").exists(), "nothing merged");
}

#[test]
fn a_split_into_more_shards_than_points_is_refused_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let file = tiny(dir.path(), "few", &moderate());
    let out = dir.path().join("out");
    let a = sweep(&file, &out, &["--shard", "1/4"]).code(2);
    let err = stderr(&a);
    assert!(
        err.contains("--shard 1/4") && err.contains("has 3 points"),
        "{err}"
    );
    let a = solidpend()
        .args([
            "sweep",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .args(["--shard", "slurm"])
        .env("SLURM_ARRAY_TASK_ID", "1")
        .env("SLURM_ARRAY_TASK_MIN", "1")
        .env("SLURM_ARRAY_TASK_COUNT", "4")
        .assert()
        .code(2);
    let err = stderr(&a);
    assert!(
        err.contains("$SLURM_ARRAY_TASK_COUNT = 4") && err.contains("has 3 points"),
        "{err}"
    );
    assert!(!out.exists(), "nothing written");
}

#[test]
fn a_shard_file_named_with_a_huge_n_gives_a_short_error() {
    let dir = tempfile::tempdir().unwrap();
    let file = tiny(dir.path(), "huge", &moderate());
    let out = dir.path().join("out");
    sweep(&file, &out, &["--shard", "1/3"]).success();
    let shards = out.join("huge/shards");
    let journal = std::fs::read(shards.join("1-of-3.csv")).unwrap();
    for f in std::fs::read_dir(&shards).unwrap() {
        std::fs::remove_file(f.unwrap().path()).unwrap();
    }
    for n in ["1000000", "18446744073709551615"] {
        let name = format!("1-of-{n}.csv");
        std::fs::write(shards.join(&name), &journal).unwrap();
        let a = merge(&out.join("huge")).code(2);
        let err = stderr(&a);
        assert!(err.contains(&name) && err.contains("has 3 points"), "{err}");
        // One line naming the file and the rule: a few hundred bytes, where listing the
        // missing shards took 22.9 MB at N = 10^6.
        assert!(err.len() < 500, "{} bytes: {err:.500}", err.len());
        std::fs::remove_file(shards.join(&name)).unwrap();
    }
}

#[test]
fn malformed_slurm_variables_are_refused_naming_the_variable_and_its_value() {
    let dir = tempfile::tempdir().unwrap();
    let file = tiny(dir.path(), "slurm", &moderate());
    let out = dir.path().join("out");
    let cases: [(&str, &str, &str, &str, &str); 4] = [
        ("2", "1", "3", "abc", "$SLURM_ARRAY_TASK_STEP = `abc`"),
        ("2", "1", "3", "0", "$SLURM_ARRAY_TASK_STEP = 0"),
        (
            "18446744073709551615",
            "0",
            "3",
            "1",
            "$SLURM_ARRAY_TASK_ID = 18446744073709551615",
        ),
        ("5", "1", "3", "1", "$SLURM_ARRAY_TASK_ID = 5"),
    ];
    for (id, min, count, step, expected) in cases {
        let a = solidpend()
            .args([
                "sweep",
                file.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
            ])
            .args(["--shard", "slurm"])
            .env("SLURM_ARRAY_TASK_ID", id)
            .env("SLURM_ARRAY_TASK_MIN", min)
            .env("SLURM_ARRAY_TASK_COUNT", count)
            .env("SLURM_ARRAY_TASK_STEP", step)
            .assert()
            .code(2);
        let err = stderr(&a);
        assert!(err.contains(expected), "{expected}: {err}");
        assert!(!out.exists(), "{expected}: nothing written");
    }
}

#[test]
fn a_shard_prints_its_status_as_json() {
    let dir = tempfile::tempdir().unwrap();
    let file = tiny(dir.path(), "status", &moderate());
    let out = dir.path().join("out");
    let status = |a: assert_cmd::assert::Assert| -> serde_json::Value {
        let v: serde_json::Value = serde_json::from_slice(&a.get_output().stdout)
            .unwrap_or_else(|e| panic!("stdout is not JSON ({e}): {:?}", a.get_output()));
        v["shard"].clone()
    };
    let first = status(sweep(&file, &out, &["--shard", "1/2", "--format", "json"]).success());
    let journal = out.join("status/shards/1-of-2.csv").display().to_string();
    // Shard 1 of 2 of three points holds points 1 and 3.
    assert_eq!(
        first,
        serde_json::json!({"k": 1, "n": 2, "points": 2, "run_now": 2, "kept": 0, "journal": journal})
    );
    let again = status(sweep(&file, &out, &["--shard", "1/2", "--format", "json"]).success());
    assert_eq!(
        again,
        serde_json::json!({"k": 1, "n": 2, "points": 2, "run_now": 0, "kept": 2, "journal": journal})
    );
    // The text form is as it was.
    let text = sweep(&file, &out, &["--shard", "1/2"]).success();
    assert_eq!(
        String::from_utf8_lossy(&text.get_output().stdout),
        format!("shard 1 of 2: 2 points (0 run now, 2 kept from before) in {journal}\n")
    );
}
