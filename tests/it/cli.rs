//! End to end through the binary: `run` writes CSV that reads back to the library's own
//! trajectory bit for bit and a summary whose metrics match the CSVs; the embedded default
//! runs from any directory; `explain` prints the groups; outputs replace earlier ones whole.

use std::path::Path;

use assert_cmd::Command;
use serde_json::Value;

use solidpend::analysis;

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
    let prepared = analysis::prepare(shipped("plate-shape"), None).unwrap();
    let kept = analysis::Collect::default();
    analysis::execute(prepared, &|_| {}, &kept).unwrap();
    let rk4 = kept.trajectory("rk4").unwrap();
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
    assert_eq!(solvers[1]["steps"].as_u64(), Some(30_000));
    // Wall times are not a function of the inputs: they live in run.json, not here.
    assert!(
        !String::from_utf8(std::fs::read(folder.join("summary.json")).unwrap())
            .unwrap()
            .contains("wall")
    );
    let run: Value =
        serde_json::from_slice(&std::fs::read(folder.join("run.json")).unwrap()).unwrap();
    assert!(run["solvers"][1]["wall_s"].as_f64().unwrap() > 0.0);
    assert!(
        run["source"]
            .as_str()
            .unwrap()
            .ends_with("plate-shape.toml")
    );
    assert_eq!(run["command"][1], "run");
    // Provenance: when it started (UTC, today or later) and, built from this checkout, the
    // commit.
    let started = run["started_utc"].as_str().unwrap();
    assert!(
        started.len() == 20 && started.ends_with('Z') && started > "2026-",
        "{started}"
    );
    assert_eq!(run["git_commit"].as_str().map(str::len), Some(40));
    assert_eq!(summary["scenario"]["body"]["given"], "shape");
    // eps = h/l = 0.5/0.5 with h from parry's centre of mass: 1 up to rounding.
    assert!((summary["groups"]["eps"].as_f64().unwrap() - 1.0).abs() < 1e-12);
    // No staging folder is left behind.
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, ["plate-shape"]);
}

#[test]
fn slow_the_embedded_default_runs_from_any_directory() {
    let dir = tempfile::tempdir().unwrap();
    let assert = solidpend()
        .current_dir(dir.path())
        .args(["run", "--format", "json"])
        .assert()
        .success();
    let out: Value = serde_json::from_slice(&assert.get_output().stdout).unwrap();
    // stdout is the summary.json of each scenario, plus where it went and its run.json.
    assert_eq!(out[0]["scenario"]["name"], "paper-h200");
    assert_eq!(out[0]["initial"]["periodic_orbit"]["stability"], "stable");
    assert!(out[0]["out"].as_str().unwrap().ends_with("paper-h200"));
    assert!(out[0]["run"]["solvers"][0]["wall_s"].as_f64().unwrap() > 0.0);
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
    for needle in [
        "eps = h/l",
        "nu_slow = 0.2734",
        "D1 = ",
        "warning: series-corrected: mu = 0.750",
    ] {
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
        [
            "t",
            "theta",
            "phi",
            "theta_dot",
            "phi_dot",
            "tension",
            "energy_residual",
            "drift"
        ]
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
            "tension",
            "energy_residual",
            "drift",
            "slack"
        ]
    );
    assert!(rows.iter().all(|r| r[8] == 0.0 || r[8] == 1.0));
    assert!(!folder.join("rk4.csv").exists());
}

/// `explain`'s stdout for scenario text `text`.
fn explain_text(text: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("case.toml");
    std::fs::write(&file, text).unwrap();
    let assert = solidpend().arg("explain").arg(&file).assert().success();
    String::from_utf8_lossy(&assert.get_output().stdout).into_owned()
}

fn shipped_text(name: &str) -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("scenarios/{name}.toml")),
    )
    .unwrap()
}

#[test]
fn series_warnings_name_their_cause() {
    // The rods have mu = 0.75: the corrected series is warned about; the paper's domain holds.
    let rod = explain_text(&shipped_text("paper-h200"));
    assert!(
        rod.contains("series-corrected: mu = 0.750 is not small"),
        "{rod}"
    );
    assert!(!rod.contains("eq. (25)"), "{rod}");
    // The flywheel (mu = 0.0196) draws no series warning at all.
    // The flywheel is inside every series' domain; its one warning is the run's length (63 tau
    // against a slow period of 141.9 tau).
    let flywheel = explain_text(&shipped_text("paper-flywheel"));
    assert!(!flywheel.contains("warning: series-"), "{flywheel}");
    assert_eq!(flywheel.matches("warning:").count(), 1, "{flywheel}");
    assert!(
        flywheel.contains("shorter than one period of the slow mode"),
        "{flywheel}"
    );
    // moderate.toml (eps = 2) is outside the paper's claimed domain.
    let moderate = shipped_text("moderate").replacen(
        "paper-ode = { dt = 1e-3 }\n",
        "paper-ode = { dt = 1e-3 }\nseries = { variants = [\"printed\"] }\n",
        1,
    );
    let out = explain_text(&moderate);
    assert!(
        out.contains("series-printed: outside the paper's claimed domain, eq. (25): eps = 2.000"),
        "{out}"
    );
    // Ten times the paper's forcing on the flywheel: a response far above 0.05 rad.
    let strong = shipped_text("paper-flywheel").replace("a = 0.5", "a = 5.0");
    let out = explain_text(&strong);
    assert!(
        out.contains("series-small-forcing: the response amplitude is up to"),
        "{out}"
    );
}

#[test]
fn explain_warns_near_a_parametric_tongue() {
    // docs/model.md's tongue: eps = 200, mu = 0.5, sigma = 0.02, nu_slow = 0.4997 (2 nu = 0.9994).
    let p = solidpend::model::Params {
        g: 9.81,
        l: 1.0,
        h: 200.0,
        m: 1.0,
        j: 40000.0,
        a: 0.0,
        b: 4.0,
        omega: 1.0,
    };
    let omega = solidpend::model::Groups::new(&p).nu_slow / 0.4997;
    let text = format!(
        "[string]\nlength = 1.0\n[body]\nmass = 1.0\ninertia = 40000.0\ncom_distance = 200.0\n\
         [anchor]\na = 0.0\nb = 4.0\nomega = {omega:?}\n[time]\nduration = 10.0\nsample = 0.5\n"
    );
    let out = explain_text(&text);
    assert!(
        out.contains("from k = 1: near a parametric tongue"),
        "{out}"
    );
}

#[test]
fn run_with_a_convergence_study_writes_the_extrapolation_and_the_findings() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/moderate.toml");
    let out = solidpend()
        .arg("run")
        .arg(&scenario)
        .args([
            "--solvers",
            "rk4,rapier-distance",
            "--convergence",
            "3",
            "--out",
        ])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("rapier-distance converges to the exact equations at order"),
        "{text}"
    );
    let folder = dir.path().join("moderate");
    let summary: Value =
        serde_json::from_slice(&std::fs::read(folder.join("summary.json")).unwrap()).unwrap();
    let c = &summary["solvers"][2]["convergence"];
    assert_eq!(summary["solvers"][2]["id"], "rapier-distance");
    assert_eq!(c["finding"], "to-exact");
    assert_eq!(c["levels"].as_array().unwrap().len(), 3);
    assert_eq!(c["levels"][1]["dt_s"], 5e-4);
    assert_eq!(c["levels"][1]["substeps"], 4);
    // The extrapolated trajectory is its own CSV, and its error is the summary's.
    let (header, rows) = read_csv(&folder.join("rapier-distance.extrapolated.csv"));
    assert_eq!(header, ["t", "theta", "phi", "theta_dot", "phi_dot"]);
    let (_, reference) = read_csv(&folder.join("reference.csv"));
    let worst = rows.iter().zip(&reference).fold(0.0_f64, |m, (a, b)| {
        m.max((a[1] - b[1]).abs()).max((a[2] - b[2]).abs())
    });
    assert_eq!(worst, c["extrapolated"]["error"].as_f64().unwrap());
    // The study is off again with --convergence 1, and a level count out of range is refused.
    let out = solidpend()
        .arg("run")
        .arg(&scenario)
        .args(["--solvers", "rk4", "--convergence", "2", "--out"])
        .arg(dir.path().join("other"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--convergence = 2"));
    assert!(!dir.path().join("other").exists());
}

#[test]
fn convergence_json_gives_levels_the_extrapolation_and_the_finding() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/moderate.toml");
    let out = solidpend()
        .arg("convergence")
        .arg(&scenario)
        .args([
            "--solver",
            "rapier-distance",
            "--levels",
            "3",
            "--format",
            "json",
            "--out",
        ])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["solver"], "rapier-distance");
    assert_eq!(v["finding"], "to-exact");
    let levels = v["levels"].as_array().unwrap();
    assert_eq!(levels.len(), 3);
    for l in levels {
        assert!(l["dt_s"].is_f64() && l["error"].is_f64() && l["substeps"] == 4);
    }
    // Measured on moderate.toml: orders 1.07 and 1.03 against the reference.
    assert!((levels[2]["order"].as_f64().unwrap() - 1.0).abs() < 0.15);
    assert!(v["extrapolated"]["error"].as_f64().unwrap() < levels[2]["error"].as_f64().unwrap());
}

/// Solvers run in parallel: one worker and two give the same bytes in every file but
/// run.json (wall times), on a scenario with the engine and a convergence study.
#[test]
fn slow_one_worker_and_two_write_the_same_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = shipped_path("fast-mode");
    for jobs in ["1", "2"] {
        solidpend()
            .args(["run", scenario.to_str().unwrap(), "--jobs", jobs, "--out"])
            .arg(dir.path().join(jobs))
            .assert()
            .success();
    }
    let mut compared = 0;
    for entry in std::fs::read_dir(dir.path().join("1/fast-mode")).unwrap() {
        let name = entry.unwrap().file_name();
        if name == "run.json" {
            continue;
        }
        let one = std::fs::read(dir.path().join("1/fast-mode").join(&name)).unwrap();
        let two = std::fs::read(dir.path().join("2/fast-mode").join(&name)).unwrap();
        assert!(one == two, "{name:?} differs between --jobs 1 and 2");
        compared += 1;
    }
    assert!(compared >= 10, "only {compared} files");
}

fn shipped_path(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join(format!("{name}.toml"))
}

#[test]
fn output_into_a_closed_pipe_ends_quietly() {
    // `solidpend explain | head -0`: the reader is gone before the first line is printed.
    // Before, println! panicked on EPIPE ("failed printing to stdout: Broken pipe").
    let mut child = std::process::Command::new(assert_cmd::cargo::cargo_bin("solidpend"))
        .args(["explain", "--format", "json"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
}
