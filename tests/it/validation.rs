//! One data-driven case per validation rule: each mutates a valid scenario, hands it to the
//! library's parser and `analysis::prepare` (what `run` does before any solver starts), and
//! asserts the refusal names the offending key and the rule. `check` is the only caller, so a
//! new rule is one line. A handful of cases go through the binary for its exit code 2 and
//! for writing nothing.

use assert_cmd::Command;

use solidpend::analysis;
use solidpend::scenario::Scenario;
use solidpend::spec::SolverId;

/// A small valid scenario; each case replaces one line (or appends one).
const BASE: &str = r#"name = "base"
[string]
length = 1.0
[body]
mass = 2.0
inertia = 0.5
com_distance = 2.0
[anchor]
a = 0.1
b = 0.08
omega = 2.0
[initial]
theta = 0.05
[time]
duration = 1.0
sample = 0.05
[solvers]
reference = { rtol = 1e-10, atol = 1e-12 }
rk4 = { dt = 1e-3 }
"#;

/// What the library says when it refuses `text` (parsing, validation, then the initial
/// state and `selection`, as `run` does before any solver starts); panics if it accepts.
fn refusal(text: &str, selection: Option<&[SolverId]>) -> String {
    let error = match Scenario::parse(text, "case.toml", Some("case")) {
        Err(e) => e,
        Ok(scenario) => match analysis::prepare(scenario, selection) {
            Err(e) => e,
            Ok(_) => panic!("accepted:\n{text}"),
        },
    };
    error.to_string()
}

/// Asserts that `text` is refused with a message naming `key` and `also` and the file.
fn check(text: &str, key: &str, also: &str) {
    check_message(&refusal(text, None), key, also);
}

fn check_selection(text: &str, selection: &[SolverId], key: &str, also: &str) {
    check_message(&refusal(text, Some(selection)), key, also);
}

fn check_message(message: &str, key: &str, also: &str) {
    assert!(message.contains(key), "message lacks `{key}`:\n{message}");
    assert!(message.contains(also), "message lacks `{also}`:\n{message}");
}

/// Runs `solidpend run` on `text` and asserts exit code 2, a message naming `key` and `also`,
/// no panic, and nothing written: for the few cases that guard the binary's behaviour (the
/// rules themselves are tested through the library above, one case per rule).
fn check_binary(text: &str, args: &[&str], key: &str, also: &str) {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("case.toml");
    std::fs::write(&file, text).unwrap();
    let out = dir.path().join("out");
    let assert = Command::cargo_bin("solidpend")
        .unwrap()
        .arg("run")
        .arg(&file)
        .arg("--out")
        .arg(&out)
        .args(args)
        .assert()
        .code(2);
    let stderr = String::from_utf8_lossy(&assert.get_output().stderr).into_owned();
    check_message(&stderr, key, also);
    assert!(
        stderr.contains("case.toml") || args.iter().any(|a| a.starts_with("--solvers")),
        "message lacks the file:\n{stderr}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(!out.exists(), "output written despite the error");
    assert!(
        std::fs::read_dir(dir.path())
            .unwrap()
            .all(|e| e.unwrap().file_name() == "case.toml")
    );
}

#[test]
fn the_binary_refuses_bad_input_with_exit_code_2_and_writes_nothing() {
    // One case per kind of refusal: syntax, schema, a rule, an argument, an unsatisfiable
    // request (no periodic orbit at a resonance).
    check_binary(
        &replace("length = 1.0", "length = = 1.0"),
        &[],
        "line 3",
        "column",
    );
    check_binary(&replace("mass = 2.0", "massa = 2.0"), &[], "body", "massa");
    check_binary(
        &replace("mass = 2.0", "mass = -2.0"),
        &[],
        "body.mass",
        "> 0",
    );
    check_binary(BASE, &["--solvers", "rk5"], "rk5", "known solvers");
    check_binary(
        &at_resonance(),
        &[],
        "initial.from",
        "forced resonance is n = 1",
    );
}

fn replace(line: &str, with: &str) -> String {
    assert!(BASE.contains(line), "BASE lacks {line}");
    BASE.replacen(line, with, 1)
}

#[test]
fn the_base_scenario_is_valid() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("case.toml");
    std::fs::write(&file, BASE).unwrap();
    Command::cargo_bin("solidpend")
        .unwrap()
        .args(["run", "--out"])
        .arg(dir.path().join("out"))
        .arg(&file)
        .assert()
        .success();
    assert!(dir.path().join("out/base/rk4.csv").exists());
}

#[test]
fn syntax_errors_keep_line_and_column() {
    check(
        &replace("length = 1.0", "length = = 1.0"),
        "line 3",
        "column",
    );
}

#[test]
fn unknown_keys_are_rejected() {
    check(&format!("colour = 1\n{BASE}"), "colour", "unknown field");
    check(&replace("mass = 2.0", "massa = 2.0"), "body", "massa");
    check(
        &replace("rk4 = { dt = 1e-3 }", "rk5 = { dt = 1e-3 }"),
        "solvers",
        "rk5",
    );
}

#[test]
fn missing_and_mistyped_keys_are_rejected() {
    check(&replace("length = 1.0", "# no length"), "string", "length");
    check(
        &replace("mass = 2.0", "mass = \"two\""),
        "body.mass",
        "invalid type",
    );
    check(
        &replace("[anchor]\na = 0.1\n", "[anchor]\n"),
        "anchor",
        "`a`",
    );
    check(&replace("mass = 2.0\n", ""), "body.mass", "required");
}

#[test]
fn numbers_must_be_finite() {
    check(&replace("mass = 2.0", "mass = nan"), "body.mass", "finite");
    check(
        &replace("length = 1.0", "length = inf"),
        "string.length",
        "finite",
    );
    check(
        &replace("theta = 0.05", "theta = -inf"),
        "initial.theta",
        "finite",
    );
}

#[test]
fn positive_keys_must_be_positive() {
    for (line, bad, key) in [
        ("length = 1.0", "length = 0.0", "string.length"),
        ("mass = 2.0", "mass = -2.0", "body.mass"),
        (
            "com_distance = 2.0",
            "com_distance = 0",
            "body.com_distance",
        ),
        ("omega = 2.0", "omega = 0.0", "anchor.omega"),
        ("duration = 1.0", "duration = -1.0", "time.duration"),
        ("sample = 0.05", "sample = 0.0", "time.sample"),
        (
            "rk4 = { dt = 1e-3 }",
            "rk4 = { dt = 0.0 }",
            "solvers.rk4.dt",
        ),
        ("rtol = 1e-10", "rtol = 0.0", "solvers.reference.rtol"),
        ("atol = 1e-12", "atol = -1e-12", "solvers.reference.atol"),
    ] {
        check(&replace(line, bad), key, "> 0");
    }
    check(&format!("g = 0.0\n{BASE}"), "g = 0", "> 0");
}

#[test]
fn zero_inertia_is_refused_as_degenerate() {
    check(
        &replace("inertia = 0.5", "inertia = 0.0"),
        "body.inertia",
        "degenerate",
    );
}

#[test]
fn ellipse_axes_must_be_non_negative() {
    check(&replace("a = 0.1", "a = -0.1"), "anchor.a", ">= 0");
    check(&replace("b = 0.08", "b = -0.08"), "anchor.b", ">= 0");
}

#[test]
fn sample_must_be_a_whole_multiple_of_every_dt() {
    check(
        &replace("rk4 = { dt = 1e-3 }", "rk4 = { dt = 0.03 }"),
        "solvers.rk4.dt",
        "whole number",
    );
    check(
        &replace("rk4 = { dt = 1e-3 }", "paper-ode = { dt = 0.07 }"),
        "solvers.paper-ode.dt",
        "whole number",
    );
}

#[test]
fn duration_must_be_a_whole_multiple_of_sample() {
    check(
        &replace("duration = 1.0", "duration = 1.01"),
        "time.duration",
        "whole multiple",
    );
}

#[test]
fn sample_and_step_counts_are_bounded() {
    check(
        &replace("duration = 1.0", "duration = 1e6"),
        "time.sample",
        "at most 1e7",
    );
    check(
        &replace("duration = 1.0", "duration = 2e5")
            .replacen("sample = 0.05", "sample = 1.0", 1)
            .replacen("dt = 1e-3", "dt = 1e-4", 1),
        "solvers.rk4.dt",
        "at most 1e9",
    );
}

#[test]
fn names_must_be_safe_folder_names() {
    check(
        &replace("name = \"base\"", "name = \"../escape\""),
        "name",
        "[A-Za-z0-9_-]+",
    );
}

#[test]
fn a_body_is_given_one_way_only() {
    let shape = "[body.shape]\nkind = \"ball\"\nradius = 0.5\ndensity = 1.0\nattach = [0.0, 0.5]\n";
    check(
        &replace("[anchor]", &format!("{shape}[anchor]")),
        "body.mass",
        "together with [body.shape]",
    );
}

#[test]
fn shapes_are_checked() {
    let body = "[body]\nmass = 2.0\ninertia = 0.5\ncom_distance = 2.0\n";
    let with = |shape: &str| replace(body, &format!("[body.shape]\n{shape}\n"));
    check(
        &with("kind = \"star\"\ndensity = 1.0\nattach = [0.0, 1.0]"),
        "body.shape.kind",
        "one of",
    );
    check(
        &with("kind = \"ball\"\ndensity = 1.0\nattach = [0.0, 1.0]"),
        "body.shape.radius",
        "required",
    );
    check(
        &with("kind = \"ball\"\nradius = 1.0\ndensity = 0.0\nattach = [0.0, 1.0]"),
        "body.shape.density",
        "> 0",
    );
    check(
        &with("kind = \"ball\"\nradius = 1.0\ndensity = 1.0\nattach = [0.0, 0.0]"),
        "body.shape.attach",
        "centre of mass",
    );
    check(
        &with("kind = \"cuboid\"\nhalf_extents = [0.1, -1.0]\ndensity = 1.0\nattach = [0.0, 1.0]"),
        "body.shape.half_extents[1]",
        "> 0",
    );
    check(
        &with(
            "kind = \"polygon\"\npoints = [[0.0, 0.0], [2.0, 0.0], [1.0, 0.5], [2.0, 2.0], [0.0, 2.0]]\ndensity = 1.0\nattach = [0.0, 1.0]",
        ),
        "body.shape.points",
        "convex",
    );
    check(
        &with(
            "kind = \"polygon\"\npoints = [[0.0, 0.0], [2.0, 0.0]]\ndensity = 1.0\nattach = [0.0, 1.0]",
        ),
        "body.shape.points",
        "at least 3",
    );
}

#[test]
fn initial_state_choices_are_checked() {
    check(
        &replace("theta = 0.05", "from = \"series\""),
        "initial.from",
        "one of",
    );
    check(
        &replace("theta = 0.05", "from = \"periodic\"\ntheta = 0.05"),
        "initial.theta",
        "periodic",
    );
}

#[test]
fn solver_selection_must_name_configured_solvers() {
    check_message(
        &refusal(BASE, Some(&[SolverId::PaperOde])),
        "paper-ode",
        "does not configure",
    );
}

/// omega_n = sqrt(g/l)/w = 1 exactly: the string pendulum's own frequency is the forcing's.
/// With h tiny against l the slow mode sits on n = 1 and D1 ~ 0: no periodic response.
fn at_resonance() -> String {
    BASE.replacen("theta = 0.05", "from = \"periodic\"", 1)
        .replacen("com_distance = 2.0", "com_distance = 1e-3", 1)
        .replacen("inertia = 0.5", "inertia = 1e-3", 1)
        .replacen("omega = 2.0", "omega = 3.1320919526731652", 1)
}

#[test]
fn a_periodic_orbit_at_a_resonance_is_refused_naming_it() {
    check(&at_resonance(), "initial.from", "forced resonance is n = 1");
}

#[test]
fn engine_settings_are_checked() {
    let with = |rapier: &str| replace("rk4 = { dt = 1e-3 }", &format!("rapier = {{ {rapier} }}"));
    check(&with("dt = 0.03"), "solvers.rapier.dt", "whole number");
    check(&with("dt = -1e-3"), "solvers.rapier.dt", "> 0");
    check(
        &with("dt = 1e-3, substeps = 0"),
        "solvers.rapier.substeps",
        "from 1 to",
    );
    check(
        &with("dt = 1e-3, precision = \"f16\""),
        "solvers.rapier.precision",
        "f32",
    );
    check(
        &with("dt = 1e-3, strings = [\"chain\"]"),
        "solvers.rapier.strings[0]",
        "one of",
    );
    check(
        &with("dt = 1e-3, strings = [\"rope\", \"rope\"]"),
        "solvers.rapier.strings[1]",
        "twice",
    );
    check(
        &with("dt = 1e-3, strings = []"),
        "solvers.rapier.strings",
        "at least one",
    );
    check(
        &with("dt = 1e-3, stiffness = 1e9"),
        "solvers.rapier",
        "stiffness",
    );
    check_selection(
        &with("dt = 1e-3"),
        &[SolverId::RapierRope],
        "rapier-rope",
        "does not configure",
    );
}

#[test]
fn series_settings_are_checked() {
    let with = |series: &str| replace("rk4 = { dt = 1e-3 }", &format!("series = {{ {series} }}"));
    check(&with("order = 4"), "solvers.series.order", "1, 2 or 3");
    check(
        &with("min_denominator = 0.0"),
        "solvers.series.min_denominator",
        "> 0",
    );
    check(
        &with("variants = [\"exact\"]"),
        "solvers.series.variants[0]",
        "one of",
    );
    check(
        &with("variants = [\"printed\", \"printed\"]"),
        "solvers.series.variants[1]",
        "twice",
    );
    check(
        &with("variants = []"),
        "solvers.series.variants",
        "at least one",
    );
    check(
        &replace("theta = 0.05", "from = \"series-exact\""),
        "initial.from",
        "series-small-forcing",
    );
}

/// BASE with omega set so that omega_n^2 = g/(l w^2) equals `wn2` exactly (l = 1, g = 9.81).
fn with_omega_n2(text: &str, wn2: f64) -> String {
    text.replacen(
        "omega = 2.0",
        &format!("omega = {:?}", (9.81 / wn2).sqrt()),
        1,
    )
}

#[test]
fn series_are_refused_at_their_singular_denominators() {
    let printed = replace(
        "rk4 = { dt = 1e-3 }",
        "series = { variants = [\"printed\"] }",
    );
    check(
        &with_omega_n2(&printed, 4.0),
        "solvers.series.variants[0]",
        "W4 = omega_n^2 - 4",
    );
    check(
        &with_omega_n2(&printed, 9.0),
        "solvers.series.variants[0]",
        "W9 = omega_n^2 - 9",
    );
    let corrected = replace(
        "rk4 = { dt = 1e-3 }",
        "series = { variants = [\"corrected\"] }",
    );
    check(
        &with_omega_n2(&corrected, 1.0),
        "solvers.series.variants[0]",
        "W1 = omega_n^2 - 1",
    );
    // As an initial state too, with the threshold named.
    let initial = replace("theta = 0.05", "from = \"series-printed\"");
    check(
        &with_omega_n2(&initial, 4.0),
        "initial.from",
        "min_denominator = 1e-3",
    );
    // A wider threshold refuses more: W4 = 0.05 passes the default, not min_denominator = 0.1.
    let wide = replace(
        "rk4 = { dt = 1e-3 }",
        "series = { variants = [\"printed\"], min_denominator = 0.1 }",
    );
    check(
        &with_omega_n2(&wide, 4.05),
        "solvers.series.variants[0]",
        "W4 = omega_n^2 - 4 = 5.000e-2",
    );
}

#[test]
fn small_forcing_is_refused_at_a_forced_resonance() {
    // The slow mode's frequency scales as 1/omega: choose omega so that nu_slow = 1 (D1 = 0).
    // BASE's body is moderate.toml's; nu_slow scales as 1/omega, so take it at omega = 1.
    let p = solidpend::model::Params {
        omega: 1.0,
        ..crate::helpers::moderate()
    };
    let omega = solidpend::model::Groups::new(&p).nu_slow;
    let text = replace(
        "rk4 = { dt = 1e-3 }",
        "series = { variants = [\"small-forcing\"] }",
    )
    .replacen("omega = 2.0", &format!("omega = {omega:?}"), 1);
    check(
        &text,
        "solvers.series.variants[0]",
        "D1 = (omega_n^2 - 1)(Omega^2 - 1) - mu",
    );
}

#[test]
fn series_are_refused_where_omega_or_a_second_mode_resonates() {
    // O1 = Omega^2 - 1 = 0: omega^2 = g h/(h^2 + J/m) for BASE's body (h 2, m 2, J 0.5).
    let omega = (9.81_f64 * 2.0 / (4.0 + 0.25)).sqrt();
    let printed = replace(
        "rk4 = { dt = 1e-3 }",
        "series = { variants = [\"printed\"] }",
    )
    .replacen("omega = 2.0", &format!("omega = {omega:?}"), 1);
    check(&printed, "solvers.series.variants[0]", "O1 = Omega^2 - 1");
    // D2 = 0: the slow mode at twice the forcing frequency; order 1 does not use D2.
    // BASE's body is moderate.toml's; nu_slow scales as 1/omega, so take it at omega = 1.
    let p = solidpend::model::Params {
        omega: 1.0,
        ..crate::helpers::moderate()
    };
    let omega = solidpend::model::Groups::new(&p).nu_slow / 2.0;
    let second = replace(
        "rk4 = { dt = 1e-3 }",
        "series = { variants = [\"small-forcing\"], order = 2 }",
    )
    .replacen("omega = 2.0", &format!("omega = {omega:?}"), 1);
    check(
        &second,
        "solvers.series.variants[0]",
        "D2 = (omega_n^2 - 4)(Omega^2 - 4) - 16 mu",
    );
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("case.toml");
    std::fs::write(&file, second.replace("order = 2", "order = 1")).unwrap();
    Command::cargo_bin("solidpend")
        .unwrap()
        .arg("explain")
        .arg(&file)
        .assert()
        .success();
}

#[test]
fn check_bounds_are_checked() {
    let with = |check: &str| format!("{BASE}[check]\n{check}\n");
    check(
        &with("rk4 = { theta = \"small\" }"),
        "check.rk4.theta",
        "expected a number",
    );
    check(
        &with("rk4 = { theta = { max = 1e-3, metric = \"worst\" } }"),
        "check.rk4.theta.metric",
        "relative",
    );
    check(
        &with("rk4 = { theta = { maximum = 1e-3 } }"),
        "check.rk4.theta.maximum",
        "expected one of `max`, `min`, `metric`",
    );
    check(
        &with("rk4 = { theta = { metric = \"rms\" } }"),
        "check.rk4.theta",
        "max, min or both",
    );
    check(
        &with("rk4 = { theta = -1e-3 }"),
        "check.rk4.theta.max",
        "> 0",
    );
    check(
        &with("rk4 = { omega = 1e-3 }"),
        "check.rk4.omega",
        "`theta`, `phi`, `theta_dot`, `phi_dot`",
    );
    check(
        &with("rapier-rope = { theta = 1e-3 }"),
        "check.rapier-rope",
        "runs",
    );
}

#[test]
fn convergence_levels_are_checked() {
    let with = |levels: &str| format!("{BASE}[convergence]\nlevels = {levels}\n");
    check(&with("2"), "convergence.levels", "from 3 to 6");
    check(&with("7"), "convergence.levels", "from 3 to 6");
    check(&with("3.5"), "convergence.levels", "invalid type");
    // 1e9 steps at the base dt are allowed; the finest level (dt/4) would take 4e9.
    let long = replace("duration = 1.0", "duration = 100.0").replacen(
        "rk4 = { dt = 1e-3 }",
        "rk4 = { dt = 1e-7 }",
        1,
    );
    check(
        &format!("{long}[convergence]\nlevels = 3\n"),
        "convergence.levels",
        "4e9 steps",
    );
    // The run flag is checked by the same rule, naming the flag.
    let sc = Scenario::parse(BASE, "case.toml", Some("case")).unwrap();
    let e = sc
        .with_convergence(Some(9), "--convergence")
        .unwrap_err()
        .to_string();
    check_message(&e, "--convergence = 9", "from 3 to 6");
}
