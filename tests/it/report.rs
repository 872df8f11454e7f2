//! The report, `check` and `convergence` end to end: every SVG parses as XML and has one legend
//! entry per series; the HTML is well-formed and references nothing external; the Markdown
//! tables are snapshots (insta) with rounded numbers; bounds pass and fail with exit codes 0
//! and 1, lower bounds work, and the JUnit XML is valid; the committed reports reproduce.

use std::path::{Path, PathBuf};

use assert_cmd::Command;
use quick_xml::events::Event;
use quick_xml::reader::Reader;

use solidpend::analysis;
use solidpend::render::{style, tables};
use solidpend::spec::{EngineName, Quantity, SolverId};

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
    // One legend per figure, beside its panels: each curve's name appears exactly once.
    for (figure, names) in [
        ("timeseries.svg", solvers.to_vec()),
        ("phase.svg", solvers.to_vec()),
        ("errors.svg", solvers[1..].to_vec()),
        (
            "setup.svg",
            vec!["anchor path (ellipse)", "string O1-O2", "body", "O2 to C"],
        ),
    ] {
        let texts = xml_texts(&std::fs::read_to_string(folder.join(figure)).unwrap());
        for name in &names {
            let n = texts.iter().filter(|t| t == name).count();
            assert_eq!(n, 1, "{figure}: legend entries for {name}");
        }
        if figure == "errors.svg" {
            assert!(
                !texts.iter().any(|t| t == "reference"),
                "errors.svg lists the reference"
            );
        }
    }
    let html = std::fs::read_to_string(folder.join("report.html")).unwrap();
    xml_texts(html.trim_start_matches("<!DOCTYPE html>"));
    for external in ["@import", "url(", "<link", "<svg"] {
        assert!(
            !html.contains(external),
            "report.html references something external or inlines a figure: {external}"
        );
    }
    // The only references are the figures beside it (each stored once), the other files of
    // its folder, and its own sections.
    for src in html.split("src=\"").skip(1) {
        let file = &src[..src.find('"').unwrap()];
        assert!(
            !file.contains('/') && file.ends_with(".svg") && folder.join(file).is_file(),
            "report.html references {file}, which is not a figure beside it"
        );
    }
    for href in html.split("href=\"").skip(1) {
        let target = &href[..href.find('"').unwrap()];
        match target.strip_prefix('#') {
            Some(id) => assert!(html.contains(&format!("id=\"{id}\"")), "no section {id}"),
            None => assert!(
                !target.contains('/') && folder.join(target).is_file(),
                "report.html links {target}, which is not a file beside it"
            ),
        }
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
    // No paper solver ran, so there are no errata to measure.
    assert!(!md.contains("errata"), "{md}");
}

#[test]
fn slow_a_report_with_every_solver() {
    let dir = tempfile::tempdir().unwrap();
    let folder = run_into(dir.path(), "paper-h200", &[]);
    // paper-h200 runs every solver of the default build but rapier's f32 twins.
    let ids: Vec<&str> = SolverId::all()
        .filter(|id| !id.as_str().ends_with("-f32"))
        .filter(|id| {
            id.engine_model()
                .is_none_or(|m| m.engine != EngineName::Mujoco)
        })
        .map(SolverId::as_str)
        .collect();
    check_report(&folder, &ids);
    let md = std::fs::read_to_string(folder.join("report.md")).unwrap();
    assert!(
        md.contains("- series-printed disagrees with the exact equations"),
        "{md}"
    );
    // In theta the paper's ODE and its printed series are closer to each other than to the
    // physics; in phi they are not (7.47e-3 apart, the series 2.05e-3 from the physics).
    assert!(
        md.contains("closer to each other than to the physics in theta only"),
        "{md}"
    );
    assert!(folder.join("diagnostics.svg").exists());
    // The errata, each with this run's numbers: the printed ODE against the fixed one.
    assert!(md.contains("## The paper's errata, measured"), "{md}");
    assert!(
        md.contains("with them fixed (paper-ode-consistent) it is"),
        "{md}"
    );
}

#[test]
fn markdown_tables_are_stable() {
    let prepared = analysis::prepare(shipped("fixed-anchor"), Some(&[SolverId::Rk4])).unwrap();
    let outcome = analysis::execute(prepared, &|_| {}, &analysis::Nowhere).unwrap();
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
    for f in ["rk4-convergence.svg", "rk4-work-precision.svg"] {
        xml_texts(
            &std::fs::read_to_string(dir.path().join("fixed-anchor-convergence").join(f)).unwrap(),
        );
    }
}

/// For every legend entry of `svg` that names a solver: (id, stroke colour, dasharray) of the
/// legend sample drawn just before its text.
fn legend_styles(svg: &str) -> Vec<(String, String, Option<String>)> {
    let mut out = Vec::new();
    let mut last: Option<(String, Option<String>)> = None;
    let attr = |tag: &str, name: &str| {
        tag.split(&format!(" {name}=\""))
            .nth(1)
            .map(|r| r[..r.find('"').unwrap()].to_string())
    };
    for piece in svg.split('<').skip(1) {
        if piece.starts_with("polyline") {
            last = attr(piece, "stroke").map(|c| (c, attr(piece, "stroke-dasharray")));
        } else if piece.starts_with("text") {
            let text = piece[piece.find('>').unwrap() + 1..].trim();
            if let (Ok(id), Some((colour, dash))) = (text.parse::<SolverId>(), &last) {
                out.push((id.to_string(), colour.clone(), dash.clone()));
            }
        }
    }
    out
}

#[test]
fn every_solver_looks_the_same_in_every_figure_and_the_animation() {
    let dir = tempfile::tempdir().unwrap();
    let folder = run_into(dir.path(), "paper-h50", &["--convergence", "1"]);
    let mut seen = 0;
    for figure in [
        "timeseries.svg",
        "phase.svg",
        "errors.svg",
        "diagnostics.svg",
    ] {
        let svg = std::fs::read_to_string(folder.join(figure)).unwrap();
        for (id, colour, dash) in legend_styles(&svg) {
            let s = style::of(id.parse().unwrap());
            assert_eq!(colour, s.hex(), "{figure}: {id}'s colour");
            assert_eq!(dash.as_deref(), s.dash, "{figure}: {id}'s dash");
            // Its curves carry the same dash as its legend sample.
            let curves = svg.matches(&format!("stroke=\"{}\"", s.hex())).count();
            let dashed = svg
                .matches(&format!("stroke=\"{}\" stroke-dasharray=", s.hex()))
                .count();
            assert_eq!(
                dashed,
                if s.dash.is_some() { curves } else { 0 },
                "{figure}: {id}"
            );
            seen += 1;
        }
    }
    // 13 solvers in timeseries and phase, 12 in errors, the diagnostics' own sets.
    assert!(seen > 40, "only {seen} legend entries checked");
    let html = std::fs::read_to_string(folder.join("report.html")).unwrap();
    // paper-h50 runs every solver but MuJoCo's (which have their own scenarios).
    for id in SolverId::all().filter(|id| {
        id.engine_model()
            .is_none_or(|m| m.engine != EngineName::Mujoco)
    }) {
        let s = style::of(id);
        let entry = format!(
            "\"id\":\"{id}\",\"colour\":\"{}\",\"width\":{}",
            s.css(),
            s.width
        );
        assert!(html.contains(&entry), "the animation's style for {id}");
    }
}

#[test]
fn solver_styles_are_distinct() {
    let styles: Vec<_> = SolverId::all().map(style::of).collect();
    for (i, a) in styles.iter().enumerate() {
        for b in &styles[..i] {
            assert_ne!(a.rgb, b.rgb, "two solvers share a colour");
        }
    }
    // The reference is drawn last, thin and black.
    let r = style::of(SolverId::Reference);
    assert!(styles.iter().all(|s| s.layer <= r.layer) && r.width == 1 && r.rgb == (0, 0, 0));
}

#[test]
fn decimation_keeps_every_extreme() {
    // 10^4 samples of a sine with one spike one sample wide: stride decimation would miss the
    // spike most of the time; keeping each bucket's extremes cannot.
    use solidpend::render::report::plot::{MAX_POINTS, decimate};
    let mut points: Vec<(f64, f64)> = (0..10_000)
        .map(|k| (k as f64, (k as f64 * 0.01).sin()))
        .collect();
    points[4321].1 = 7.0;
    points[777].1 = -5.0;
    let kept = decimate(&points);
    assert!(kept.len() <= MAX_POINTS + 1, "{}", kept.len());
    assert!(kept.contains(&points[4321]) && kept.contains(&points[777]));
    assert_eq!(kept.first(), points.first());
    assert_eq!(kept.last(), points.last());
    assert!(kept.windows(2).all(|w| w[0].0 < w[1].0), "order kept");
    // The sine's own peaks survive to within one bucket's travel (bucket = 40 samples).
    let top = kept
        .iter()
        .filter(|p| p.0 != 4321.0)
        .map(|p| p.1)
        .fold(f64::MIN, f64::max);
    assert!(top > (0.01f64 * 20.0).cos(), "{top}");
}

#[test]
fn a_verdict_claims_agreement_only_below_its_threshold() {
    use solidpend::analysis::verdict::{AGREES, DISAGREES};
    use solidpend::render::report::verdict::word;
    for k in -80..=20 {
        let rel = 10f64.powf(k as f64 / 10.0);
        let w = word(rel);
        assert_eq!(w.starts_with("agrees"), rel < AGREES, "{rel}: {w}");
        assert_eq!(w.starts_with("disagrees"), rel >= DISAGREES, "{rel}: {w}");
    }
    // And in the reports: a solver said to agree has every quantity within the threshold.
    let a = analysis::execute(
        analysis::prepare(shipped("moderate"), None).unwrap(),
        &|_| {},
        &analysis::Nowhere,
    )
    .unwrap();
    let sentences = solidpend::render::report::verdict::sentences(&a);
    for c in &a.compared {
        let worst = Quantity::ALL
            .iter()
            .map(|&q| c.error.get(q).relative)
            .fold(0.0_f64, f64::max);
        let line = sentences
            .iter()
            .find(|s| s.starts_with(&format!("{} ", c.run.id())))
            .unwrap();
        assert_eq!(line.contains(" agrees with"), worst < AGREES, "{line}");
    }
}

#[test]
fn the_paper_pair_sentence_is_true_for_both_angles() {
    use solidpend::render::report::verdict::paper_pair_sentence;
    let values = [1e-4, 1e-3, 1e-2];
    let mut cases = 0;
    for &(d0, o0, s0) in &triples(&values) {
        for &(d1, o1, s1) in &triples(&values) {
            let angles = [(Quantity::Theta, d0, o0, s0), (Quantity::Phi, d1, o1, s1)];
            let s = paper_pair_sentence(&angles);
            let closer = [d0 < o0 && d0 < s0, d1 < o1 && d1 < s1];
            let expected = match closer {
                [true, true] => "closer to each other than to the physics: ",
                [true, false] => "closer to each other than to the physics in theta only",
                [false, true] => "closer to each other than to the physics in phi only",
                [false, false] => "no closer to each other than to the physics",
            };
            assert!(s.contains(expected), "{closer:?}: {s}");
            // The conclusion is drawn only when it holds for both angles.
            assert_eq!(
                s.contains("why it saw agreement"),
                closer == [true, true],
                "{s}"
            );
            cases += 1;
        }
    }
    assert_eq!(cases, 729);
}

fn triples(v: &[f64]) -> Vec<(f64, f64, f64)> {
    let mut out = Vec::new();
    for &a in v {
        for &b in v {
            for &c in v {
                out.push((a, b, c));
            }
        }
    }
    out
}

#[test]
fn utc_dates_match_known_instants() {
    use solidpend::render::utc;
    // Independent truths: the epoch, a leap day, and the turn of a century leap year.
    assert_eq!(utc(0), "1970-01-01T00:00:00Z");
    assert_eq!(utc(951_782_400), "2000-02-29T00:00:00Z");
    assert_eq!(utc(1_709_210_096), "2024-02-29T12:34:56Z");
    assert_eq!(utc(4_102_444_799), "2099-12-31T23:59:59Z");
}
