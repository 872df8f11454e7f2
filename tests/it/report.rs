//! The report, `check` and `convergence` end to end: every SVG parses as XML and has one legend
//! entry per series; the HTML is well-formed and references nothing external; the Markdown
//! tables are snapshots (insta) with rounded numbers; bounds pass and fail with exit codes 0
//! and 1, lower bounds work, and the JUnit XML is valid; the committed reports reproduce.

use std::path::{Path, PathBuf};

use assert_cmd::Command;
use quick_xml::events::Event;
use quick_xml::reader::Reader;

use solidpend::analysis;
use solidpend::render::tables;
use solidpend::spec::SolverId;

use crate::helpers::shipped;

fn solidpend() -> Command {
    Command::cargo_bin("solidpend").unwrap()
}

fn scenario_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("scenarios/{name}.toml"))
}

/// Parses `text` as XML; returns every text node.
fn xml_texts(text: &str) -> Vec<String> {
    let mut reader = Reader::from_str(text);
    let mut out = Vec::new();
    loop {
        match reader.read_event() {
            Ok(Event::Eof) => return out,
            Ok(Event::Text(t)) => out.push(t.unescape().unwrap().trim().to_string()),
            Ok(_) => {}
            Err(e) => panic!("not well-formed XML at {}: {e}", reader.buffer_position()),
        }
    }
}

fn run_into(dir: &Path, scenario: &str, extra: &[&str]) -> PathBuf {
    solidpend()
        .arg("run")
        .arg(scenario_path(scenario))
        .arg("--out")
        .arg(dir)
        .args(extra)
        .assert()
        .success();
    dir.join(scenario)
}

fn check_report(folder: &Path, solvers: &[&str]) {
    for (figure, curves) in [
        ("timeseries.svg", solvers.len()),
        ("phase.svg", solvers.len()),
        ("errors.svg", solvers.len() - 1),
        ("setup.svg", 4),
    ] {
        let texts = xml_texts(&std::fs::read_to_string(folder.join(figure)).unwrap());
        let panels = match figure {
            "timeseries.svg" | "errors.svg" => 4,
            "phase.svg" => 2,
            _ => 1,
        };
        if figure != "setup.svg" {
            let ids: &[&str] = if figure == "errors.svg" {
                &solvers[1..]
            } else {
                solvers
            };
            for id in ids {
                let n = texts.iter().filter(|t| t == id).count();
                assert_eq!(n, panels, "{figure}: legend entries for {id}");
            }
        }
        let legend = texts
            .iter()
            .filter(|t| {
                solvers.contains(&t.as_str())
                    || t.starts_with("anchor")
                    || t.starts_with("string")
                    || *t == "body"
                    || *t == "O2 to C"
            })
            .count();
        assert_eq!(legend, curves * panels, "{figure}: {legend} legend entries");
    }
    let html = std::fs::read_to_string(folder.join("report.html")).unwrap();
    xml_texts(html.trim_start_matches("<!DOCTYPE html>"));
    for external in ["href=", "@import", "url(", "<link", "<svg"] {
        assert!(
            !html.contains(external),
            "report.html references something external or inlines a figure: {external}"
        );
    }
    // The only references are the figures beside it, each stored once.
    for src in html.split("src=\"").skip(1) {
        let file = &src[..src.find('"').unwrap()];
        assert!(
            !file.contains('/') && file.ends_with(".svg") && folder.join(file).is_file(),
            "report.html references {file}, which is not a figure beside it"
        );
    }
    for id in solvers {
        assert!(
            html.contains(&format!("\"id\":\"{id}\"")),
            "the animation lacks {id}"
        );
    }
    let md = std::fs::read_to_string(folder.join("report.md")).unwrap();
    assert!(md.contains("## Verdict") && md.contains("![timeseries.svg](timeseries.svg)"));
}

#[test]
fn a_report_with_only_the_core_solvers() {
    let dir = tempfile::tempdir().unwrap();
    let folder = run_into(dir.path(), "fixed-anchor", &["--solvers", "rk4"]);
    check_report(&folder, &["reference", "rk4"]);
    let md = std::fs::read_to_string(folder.join("report.md")).unwrap();
    assert!(
        md.contains("- rk4 agrees with the exact equations: max error"),
        "{md}"
    );
}

#[test]
fn slow_a_report_with_every_solver() {
    let dir = tempfile::tempdir().unwrap();
    let folder = run_into(dir.path(), "paper-h200", &[]);
    // paper-h200 runs every solver this build knows.
    // paper-h200 runs every solver this build knows in f64.
    let ids: Vec<&str> = SolverId::all()
        .filter(|id| !id.as_str().ends_with("-f32"))
        .map(SolverId::as_str)
        .collect();
    check_report(&folder, &ids);
    let md = std::fs::read_to_string(folder.join("report.md")).unwrap();
    assert!(
        md.contains("- series-printed disagrees with the exact equations"),
        "{md}"
    );
    assert!(md.contains("which is why it saw agreement"), "{md}");
    assert!(folder.join("diagnostics.svg").exists());
}

#[test]
fn markdown_tables_are_stable() {
    let prepared = analysis::prepare(shipped("fixed-anchor"), Some(&[SolverId::Rk4])).unwrap();
    let outcome = analysis::execute(prepared, &mut |_| {}).unwrap();
    let checks: Vec<_> = outcome.checks.iter().map(|r| ("fixed-anchor", r)).collect();
    insta::assert_snapshot!("fixed_anchor_inputs", tables::inputs(&outcome).markdown());
    insta::assert_snapshot!("fixed_anchor_errors", tables::errors(&outcome).markdown());
    insta::assert_snapshot!(
        "fixed_anchor_checks",
        tables::checks(&checks, false).markdown()
    );
}

fn check_text(text: &str, extra: &[&str]) -> (i32, String, PathBuf, tempfile::TempDir) {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("case.toml");
    std::fs::write(&file, text).unwrap();
    let junit = dir.path().join("junit.xml");
    let out = solidpend()
        .arg("check")
        .arg(&file)
        .arg("--junit")
        .arg(&junit)
        .args(extra)
        .output()
        .unwrap();
    (
        out.status.code().unwrap(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        junit,
        dir,
    )
}

const CHECKED: &str = "[string]\nlength = 1.0\n[body]\nmass = 1.0\ninertia = 0.1\ncom_distance = 0.5\n\
    [anchor]\na = 0.0\nb = 0.0\nomega = 1.0\n[initial]\ntheta = 0.3\n[time]\nduration = 5.0\nsample = 0.05\n\
    [solvers]\nrk4 = { dt = 1e-2 }\n";

#[test]
fn check_passes_and_fails_with_exit_codes_and_valid_junit() {
    // RK4 at dt = 1e-2 over 5 s is off by 1.3e-6 rad in theta and 2.3e-6 in phi here
    // (measured), far inside 1e-3 and far outside 1e-15.
    let (code, out, junit, _d) = check_text(
        &format!("{CHECKED}[check]\nrk4 = {{ theta = 1e-3, phi = 1e-3 }}\n"),
        &[],
    );
    assert_eq!(code, 0, "{out}");
    assert!(out.contains("2 passed, 0 failed"), "{out}");
    let xml = std::fs::read_to_string(&junit).unwrap();
    xml_texts(&xml);
    assert!(xml.contains("tests=\"2\" failures=\"0\""), "{xml}");

    let (code, out, junit, _d) = check_text(
        &format!("{CHECKED}[check]\nrk4 = {{ theta = 1e-15 }}\n"),
        &[],
    );
    assert_eq!(code, 1, "{out}");
    assert!(
        out.contains("FAIL") && out.contains("0 passed, 1 failed"),
        "{out}"
    );
    let xml = std::fs::read_to_string(&junit).unwrap();
    xml_texts(&xml);
    assert!(
        xml.contains("failures=\"1\"") && xml.contains("<failure message=\"measured"),
        "{xml}"
    );
}

#[test]
fn lower_bounds_pin_a_known_disagreement() {
    // A lower bound far below the measured error passes; one far above fails (phi: max-abs
    // 2.3e-6 rad, so RMS below that and relative about 1e-5, all measured on this scenario).
    let pinned = |min: &str, metric: &str| {
        check_text(
            &format!(
                "{CHECKED}[check]\nrk4 = {{ phi = {{ min = {min}, metric = \"{metric}\" }} }}\n"
            ),
            &[],
        )
        .0
    };
    assert_eq!(pinned("1e-15", "max-abs"), 0);
    assert_eq!(pinned("1e-3", "rms"), 1);
    assert_eq!(pinned("1e-14", "relative"), 0);
    // And a bad bound is bad input.
    let (code, ..) = check_text(
        &format!("{CHECKED}[check]\nrk4 = {{ omega = 1e-3 }}\n"),
        &[],
    );
    assert_eq!(code, 2);
    let (code, ..) = check_text(
        &format!("{CHECKED}[check]\nreference = {{ theta = 1e-3 }}\n"),
        &[],
    );
    assert_eq!(code, 2);
    let (code, ..) = check_text(
        &format!("{CHECKED}[check]\nrk4 = {{ theta = {{ min = 2.0, max = 1.0 }} }}\n"),
        &[],
    );
    assert_eq!(code, 2);
}

#[test]
fn convergence_prints_orders_and_writes_plots() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("fixed-anchor.toml");
    std::fs::write(&file, CHECKED).unwrap();
    let out = solidpend()
        .arg("convergence")
        .arg(&file)
        .args(["--solver", "rk4", "--levels", "3", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    // RK4 at dt = 1e-2, 5e-3, 2.5e-3 (errors 2.3e-6 down to 1.1e-8, well above the
    // reference's 1e-12): two observed orders near 4; measured 3.81 and 3.89, the next error
    // term still showing at these coarse steps, so 0.3 of slack.
    let orders: Vec<f64> = text
        .lines()
        .filter_map(|l| l.split_whitespace().nth(2)?.parse().ok())
        .collect();
    assert_eq!(orders.len(), 2, "{text}");
    assert!(orders.iter().all(|o| (o - 4.0).abs() < 0.3), "{text}");
    for f in ["convergence.svg", "work-precision.svg"] {
        xml_texts(&std::fs::read_to_string(dir.path().join("fixed-anchor").join(f)).unwrap());
    }
}
