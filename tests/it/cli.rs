//! End to end through the binary: `run` writes CSV that reads back to the library's own
//! trajectory bit for bit and a summary whose metrics match the CSVs; the embedded default
//! runs from any directory; `explain` prints the groups; outputs replace earlier ones whole.

use std::path::Path;

use assert_cmd::Command;
use serde_json::Value;

use solidpend::run;

use crate::helpers::shipped;

fn solidpend() -> Command {
    Command::cargo_bin("solidpend").unwrap()
}

/// Reads a CSV into its header and rows of f64.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut r = csv::Reader::from_path(path).unwrap();
    let header = r.headers().unwrap().iter().map(String::from).collect();
    let rows = r
        .records()
        .map(|rec| {
            rec.unwrap()
                .iter()
                .map(|v| v.parse::<f64>().unwrap())
                .collect()
        })
        .collect();
    (header, rows)
}

#[test]
fn run_writes_csv_that_reads_back_exactly_and_a_consistent_summary() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/plate-shape.toml");
    solidpend()
        .arg("run")
        .arg(&scenario)
        .arg("--out")
        .arg(dir.path())
        .assert()
        .success();
    let folder = dir.path().join("plate-shape");
    let (header, rows) = read_csv(&folder.join("rk4.csv"));
    assert_eq!(
        header,
        [
            "t",
            "theta",
            "phi",
            "theta_dot",
            "phi_dot",
            "tension",
            "energy_residual"
        ]
    );
    // 30 s every 0.05 s, both ends included.
    assert_eq!(rows.len(), 601);
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(row[0], k as f64 * 0.05);
    }

    // The same scenario through the library gives the same numbers bit for bit.
    let prepared = run::prepare(shipped("plate-shape"), None).unwrap();
    let outcome = run::execute(prepared, &mut |_| {}).unwrap();
    let rk4 = &outcome.runs[1].trajectory;
    for (row, x) in rows.iter().zip(&rk4.states) {
        assert_eq!(&row[1..5], x.as_slice());
    }

    // summary.json's max-abs theta error equals the one recomputed from the two CSVs.
    let (_, reference) = read_csv(&folder.join("reference.csv"));
    let max_dtheta = rows
        .iter()
        .zip(&reference)
        .map(|(a, b)| (a[1] - b[1]).abs())
        .fold(0.0, f64::max);
    let summary: Value =
        serde_json::from_slice(&std::fs::read(folder.join("summary.json")).unwrap()).unwrap();
    let solvers = summary["solvers"].as_array().unwrap();
    assert_eq!(solvers[0]["id"], "reference");
    assert_eq!(solvers[1]["id"], "rk4");
    assert_eq!(
        solvers[1]["error_vs_reference"]["theta"]["max_abs"]
            .as_f64()
            .unwrap(),
        max_dtheta
    );
    assert!(solvers[1]["cost"]["steps"].as_u64().unwrap() == 30_000);
    assert_eq!(summary["scenario"]["body"]["given"], "shape");
    assert!((summary["groups"]["eps"].as_f64().unwrap() - 1.0).abs() < 1e-12);
    // No staging folder is left behind.
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, ["plate-shape"]);
}

#[test]
fn the_embedded_default_runs_from_any_directory() {
    let dir = tempfile::tempdir().unwrap();
    let assert = solidpend()
        .current_dir(dir.path())
        .args(["run", "--format", "json"])
        .assert()
        .success();
    let out: Value = serde_json::from_slice(&assert.get_output().stdout).unwrap();
    assert_eq!(out[0]["name"], "paper-h200");
    assert_eq!(out[0]["periodic_orbit"]["stability"], "stable");
    for solver in ["reference", "rk4", "paper-ode"] {
        assert!(
            dir.path()
                .join(format!("reports/paper-h200/{solver}.csv"))
                .exists()
        );
    }
}

#[test]
fn a_rerun_replaces_the_folder_whole() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/fixed-anchor.toml");
    let run = |extra: &[&str]| {
        solidpend()
            .arg("run")
            .arg(&scenario)
            .arg("--out")
            .arg(dir.path())
            .args(extra)
            .assert()
            .success();
    };
    run(&[]);
    assert!(dir.path().join("fixed-anchor/rk4.csv").exists());
    run(&["--solvers", "reference"]);
    assert!(
        !dir.path().join("fixed-anchor/rk4.csv").exists(),
        "a stale solver file survived"
    );
    assert!(dir.path().join("fixed-anchor/reference.csv").exists());
}

#[test]
fn explain_prints_groups_modes_and_resonances() {
    let assert = solidpend().arg("explain").assert().success();
    let text = String::from_utf8_lossy(&assert.get_output().stdout).into_owned();
    for needle in ["eps = h/l", "nu_slow = 0.2734", "D1 = ", "warnings: none"] {
        assert!(text.contains(needle), "explain lacks {needle}:\n{text}");
    }
}

#[test]
fn explain_warns_near_a_resonance() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/plate-shape.toml"),
    )
    .unwrap()
    .replace("omega = 1.3", "omega = 2.9952");
    let file = dir.path().join("near.toml");
    std::fs::write(&file, text).unwrap();
    let assert = solidpend().arg("explain").arg(&file).assert().success();
    let out = String::from_utf8_lossy(&assert.get_output().stdout).into_owned();
    assert!(out.contains("forced resonance n = 1"), "{out}");
}

#[test]
fn engine_csv_carries_drift_and_the_rope_its_slack_flag() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/slack-string.toml");
    solidpend()
        .arg("run")
        .arg(&scenario)
        .args(["--solvers", "rapier-rope,rapier-distance", "--out"])
        .arg(dir.path())
        .assert()
        .success();
    let folder = dir.path().join("slack-string");
    let (header, _) = read_csv(&folder.join("rapier-distance.csv"));
    assert_eq!(
        header,
        ["t", "theta", "phi", "theta_dot", "phi_dot", "drift"]
    );
    let (header, rows) = read_csv(&folder.join("rapier-rope.csv"));
    assert_eq!(
        header,
        [
            "t",
            "theta",
            "phi",
            "theta_dot",
            "phi_dot",
            "drift",
            "slack"
        ]
    );
    assert!(rows.iter().all(|r| r[6] == 0.0 || r[6] == 1.0));
    assert!(!folder.join("rk4.csv").exists());
}
