//! The claims ledger (`solidpend claims`): each measure against a closed form, the trend rule
//! on values that hold and fail it, the paper's rods against numbers measured independently
//! (the issue's table; a Python count of the committed CSVs), the Floquet multipliers by
//! central differences against the exact variational ones, `--fail-on`, and malformed claims
//! files refused with the key named and nothing written.

use std::path::{Path, PathBuf};

use assert_cmd::Command;

use solidpend::claims::{self, Trend, measure};
use solidpend::periodic;
use solidpend::solvers::system::ExactSystem;

use crate::helpers::shipped;

fn solidpend() -> Command {
    Command::cargo_bin("solidpend").unwrap()
}

fn scenarios_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios")
}

/// A claims file in `dir` over the three paper rods, with `claims` appended.
fn claims_file(dir: &Path, name: &str, claims: &str) -> PathBuf {
    let s = scenarios_dir();
    let text = format!(
        "name = \"{name}\"\nsource = \"test\"\nscenarios = [{:?}, {:?}, {:?}]\n\
         worlds = [\"reference\", \"paper-ode\"]\n{claims}",
        s.join("paper-h50.toml"),
        s.join("paper-h200.toml"),
        s.join("paper-h400.toml")
    );
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    path
}

/// The issue's headline claim: theta's amplitude falls with h (it rises in the physics).
const THETA_AMPLITUDE_FALLS: &str = r#"
[[claim]]
id = "theta-amplitude-falls"
text = "amplitudes decrease"
quantity = "theta"
measure = "amplitude"
trend = "decreasing"
"#;

#[test]
fn a_pure_cosine_has_its_amplitude_and_one_wave_per_period() {
    // x = A cos(2 pi 7 k / 1400) over 7 whole periods: max |x| = A at k = 0, and exactly two
    // zero crossings per period (at the quarter points, never on a sample).
    let a = 0.37;
    let x: Vec<f64> = (0..1400)
        .map(|k| a * (std::f64::consts::TAU * 7.0 * k as f64 / 1400.0).cos())
        .collect();
    assert_eq!(measure::amplitude(&x), a);
    assert_eq!(measure::waves(&x), 7.0);
    // An offset does not change the count: waves are counted about the mean.
    let shifted: Vec<f64> = x.iter().map(|v| v + 5.0).collect();
    assert_eq!(measure::waves(&shifted), 7.0);
    // The relative error of 1.1 x against x is 0.1.
    let scaled: Vec<f64> = x.iter().map(|v| 1.1 * v).collect();
    // To rounding: 1.1 x - x and its ratio to max |x| are a few ulps off 0.1.
    assert!((measure::relative_error(&scaled, &x) - 0.1).abs() < 1e-15);
}

#[test]
fn a_damped_oscillation_falls_and_the_trend_rule_says_so() {
    // x = exp(-l t) cos(w t), windows of whole periods starting at a peak: the window's max
    // |x| is the envelope at its start, exp(-l k T), so the amplitudes fall.
    let (l, w) = (0.3, std::f64::consts::TAU);
    let per = 200;
    let window = |k: usize| -> Vec<f64> {
        (0..per)
            .map(|i| {
                let t = (k * per + i) as f64 / per as f64;
                (-l * t).exp() * (w * t).cos()
            })
            .collect()
    };
    let amplitudes: Vec<f64> = (0..3).map(|k| measure::amplitude(&window(k))).collect();
    for (k, a) in amplitudes.iter().enumerate() {
        // To rounding: exp(-l t) at the window's first sample, where cos(w t) = 1 to an ulp.
        assert!((a - (-l * k as f64).exp()).abs() < 1e-15, "{k}: {a}");
    }
    assert!(measure::trend_holds(Trend::Decreasing, 0.0, &amplitudes));
    assert!(!measure::trend_holds(Trend::Increasing, 0.0, &amplitudes));
    // Their spread is 1 - exp(-0.6) = 0.45 of the largest: constant within 0.5, not 0.4.
    assert!(measure::trend_holds(Trend::Constant, 0.5, &amplitudes));
    assert!(!measure::trend_holds(Trend::Constant, 0.4, &amplitudes));
    // Within and outside the default tolerance of 0.1.
    assert!(measure::trend_holds(
        Trend::Constant,
        0.1,
        &[1.0, 1.05, 0.97]
    ));
    assert!(!measure::trend_holds(Trend::Constant, 0.1, &[1.0, 1.2]));
    // A trend that does not move one way fails both ways.
    assert!(!measure::trend_holds(
        Trend::Increasing,
        0.0,
        &[1.0, 2.0, 1.5]
    ));
    assert!(!measure::trend_holds(
        Trend::Decreasing,
        0.0,
        &[1.0, 2.0, 1.5]
    ));
}

#[test]
fn the_paper_rods_give_the_independently_measured_amplitudes_and_wave_counts() {
    let dir = tempfile::tempdir().unwrap();
    let file = claims_file(
        dir.path(),
        "rods",
        &(THETA_AMPLITUDE_FALLS.to_string()
            + r#"
[[claim]]
id = "phi-waves"
text = "the number of the waves decrease"
quantity = "phi"
measure = "waves"
trend = "decreasing"
"#),
    );
    let ledger = claims::evaluate(claims::read(&file).unwrap(), &|_| {}).unwrap();
    let world = |j: usize, w: usize| -> Vec<f64> {
        ledger.judged[j].worlds[w]
            .1
            .values
            .iter()
            .map(|v| v.unwrap())
            .collect()
    };
    // The issue's table (measured before this code existed): max theta 1.78e-3, 4.78e-3,
    // 5.58e-3 in the physics and 3.26e-2, 3.12e-2, 3.10e-2 in the paper's ODE, 3 digits: a
    // match is within half a unit of the third digit, at most 0.5 % of the value.
    let close = |got: &[f64], want: [f64; 3]| {
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).abs() <= 0.005 * w, "{got:?} vs {want:?}");
        }
    };
    close(&world(0, 0), [1.78e-3, 4.78e-3, 5.58e-3]);
    close(&world(0, 1), [3.26e-2, 3.12e-2, 3.10e-2]);
    // A trend that fails (the physics) and one that holds (the paper's ODE).
    assert_eq!(ledger.judged[0].worlds[0].1.holds, Some(false));
    assert_eq!(ledger.judged[0].worlds[1].1.holds, Some(true));
    // phi's crossings of its mean, counted by a Python script over the committed reports'
    // CSVs: 21, 21, 21 (physics) and 12, 6, 4 (paper's ODE). (The issue's table counted
    // crossings of zero, 20, 21, 21 and 10, 6, 4; phi's mean is not zero.)
    assert_eq!(world(1, 0), vec![10.5, 10.5, 10.5]);
    assert_eq!(world(1, 1), vec![6.0, 3.0, 2.0]);
    assert_eq!(ledger.judged[1].worlds[0].1.holds, Some(false));
    assert_eq!(ledger.judged[1].worlds[1].1.holds, Some(true));
}

#[test]
fn floquet_multipliers_by_central_differences_match_the_variational_ones() {
    // periodic::find integrates the exact variational equations (dual numbers); find_for
    // takes central differences of the flow. Measured: orbits 1.8e-14 rad apart, moduli
    // 1.1e-9 apart. The bounds are the shooting's own residual tolerance (1e-10 of the state,
    // about 1e-13 rad here, so 1e-11 is generous) and 1e-7, two decades below the stability
    // tolerance the claim uses (1e-6).
    let sc = shipped("paper-h200");
    let exact = periodic::find(&sc.params, &sc.groups).unwrap();
    let fd = periodic::find_for(
        &ExactSystem { params: &sc.params },
        sc.params.period(),
        // Started 5 % off, so that Newton has to converge.
        exact.initial.map(|v| 1.05 * v),
    )
    .unwrap();
    let gap = exact
        .initial
        .iter()
        .zip(&fd.initial)
        .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
    eprintln!(
        "orbit gap {gap:.2e}, moduli {} vs {}",
        exact.max_modulus, fd.max_modulus
    );
    assert!(gap < 1e-11, "{gap:e}");
    assert!((exact.max_modulus - fd.max_modulus).abs() < 1e-7);
}

#[test]
fn fail_on_exits_one_only_when_a_claim_fails_in_that_world() {
    let dir = tempfile::tempdir().unwrap();
    let file = claims_file(dir.path(), "gate", THETA_AMPLITUDE_FALLS);
    let out = dir.path().join("out");
    let claims = |extra: &[&str]| {
        solidpend()
            .arg("claims")
            .arg(&file)
            .arg("--out")
            .arg(&out)
            .args(extra)
            .assert()
    };
    // The physics fails it, the paper's ODE holds it.
    claims(&["--fail-on", "reference"]).code(1);
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("claims-gate/claims.json")).unwrap())
            .unwrap();
    let claim = &json["claims"][0];
    assert_eq!(claim["id"], "theta-amplitude-falls");
    assert_eq!(claim["worlds"]["reference"]["holds"], false);
    assert_eq!(claim["worlds"]["paper-ode"]["holds"], true);
    assert_eq!(
        claim["worlds"]["reference"]["values"]
            .as_array()
            .unwrap()
            .len(),
        3
    );
    claims(&["--fail-on", "paper-ode"]).code(0);
    claims(&[]).code(0);
    // A world the file does not judge is a bad argument.
    let assert = claims(&["--fail-on", "rk4"]).code(2);
    let err = String::from_utf8_lossy(&assert.get_output().stderr).into_owned();
    assert!(err.contains("--fail-on rk4"), "{err}");
    for f in ["claims.md", "claims.html", "theta-amplitude-falls.svg"] {
        assert!(out.join("claims-gate").join(f).is_file(), "{f}");
    }
}

/// `solidpend claims file --out out`, which must exit 2: its stderr.
fn refused(file: &Path, out: &Path) -> String {
    let assert = solidpend()
        .arg("claims")
        .arg(file)
        .arg("--out")
        .arg(out)
        .assert()
        .code(2);
    String::from_utf8_lossy(&assert.get_output().stderr).into_owned()
}

#[test]
fn malformed_claims_files_are_refused_naming_the_key() {
    let dir = tempfile::tempdir().unwrap();
    let ok = "id = \"c\"\ntext = \"t\"\n";
    // (claims text, a fragment the message must hold)
    let cases: &[(&str, &str)] = &[
        (
            "[[claim]]\nid = \"c\"\ntext = \"t\"\nquantity = \"theta\"\nmeasure = \"amplitude\"\ntrend = \"decreasing\"\ncolour = 1\n",
            "unknown field `colour`",
        ),
        (
            &format!("[[claim]]\n{ok}measure = \"amplitude\"\ntrend = \"decreasing\"\n"),
            "claim[0] (c).quantity",
        ),
        (
            &format!(
                "[[claim]]\n{ok}measure = \"floquet\"\nquantity = \"phi\"\nbound = {{ max = 1.0 }}\n"
            ),
            "not of one quantity",
        ),
        (
            &format!(
                "[[claim]]\n{ok}quantity = \"theta\"\nmeasure = \"amplitude\"\ntrend = \"decreasing\"\nbound = {{ max = 1.0 }}\n"
            ),
            "a trend or a bound, not both",
        ),
        (
            &format!("[[claim]]\n{ok}quantity = \"theta\"\nmeasure = \"amplitude\"\n"),
            "needs a trend",
        ),
        (
            &format!(
                "[[claim]]\n{ok}quantity = \"theta\"\nmeasure = \"amplitude\"\nbound = {{ min = 2.0, max = 1.0 }}\n"
            ),
            "min must not exceed max",
        ),
        (
            &format!(
                "[[claim]]\n{ok}quantity = \"theta\"\nmeasure = \"amplitude\"\nbound = {{}}\n"
            ),
            "needs min, max or both",
        ),
        (
            &format!(
                "[[claim]]\n{ok}quantity = \"theta\"\nmeasure = \"amplitude\"\ntrend = \"increasing\"\ntolerance = 0.2\n"
            ),
            "only trend = \"constant\" takes a tolerance",
        ),
        (
            &format!(
                "[[claim]]\n{ok}quantity = \"theta\"\nmeasure = \"amplitude\"\ntrend = \"constant\"\ntolerance = 1.5\n"
            ),
            "claim[0] (c).tolerance = 1.5",
        ),
        (
            &format!(
                "[[claim]]\n{ok}quantity = \"theta\"\nmeasure = \"amplitude\"\nagainst = \"rk4\"\ntrend = \"decreasing\"\n"
            ),
            "only measure = \"error\"",
        ),
        (
            &format!(
                "[[claim]]\n{ok}quantity = \"theta\"\nmeasure = \"error\"\nagainst = \"rapier-rope-f32\"\nbound = {{ max = 1.0 }}\n"
            ),
            "does not configure it",
        ),
        (
            &format!("[[claim]]\n{ok}measure = \"group\"\nbound = {{ max = 1.0 }}\n"),
            "needs a group",
        ),
        (
            &format!(
                "[[claim]]\n{ok}quantity = \"theta\"\nmeasure = \"waves\"\ntrend = \"sideways\"\n"
            ),
            "unknown variant `sideways`",
        ),
        (
            &format!(
                "[[claim]]\n{ok}quantity = \"theta\"\nmeasure = \"amplitude\"\ntrend = \"decreasing\"\n[[claim]]\n{ok}quantity = \"phi\"\nmeasure = \"amplitude\"\ntrend = \"decreasing\"\n"
            ),
            "is used by another claim",
        ),
        ("", "missing field `claim`"),
    ];
    for (i, (claims, fragment)) in cases.iter().enumerate() {
        let file = claims_file(dir.path(), &format!("bad{i}"), claims);
        let out = dir.path().join(format!("out{i}"));
        let err = refused(&file, &out);
        assert!(err.contains(&format!("bad{i}.toml")), "case {i}: {err}");
        assert!(
            err.contains(fragment),
            "case {i}: want {fragment:?} in {err}"
        );
        assert!(!err.contains("panicked"), "case {i}: {err}");
        assert!(!out.exists(), "case {i}: something was written");
    }
    // The top level: a world a scenario does not configure, and a scenario that is not there.
    let s = scenarios_dir();
    for (text, fragment) in [
        (
            format!(
                "name = \"w\"\nsource = \"t\"\nscenarios = [{:?}]\nworlds = [\"rapier-rope-f32\"]\n[[claim]]\nid = \"c\"\ntext = \"t\"\nmeasure = \"floquet\"\nbound = {{ max = 1.0 }}\n",
                s.join("paper-h200.toml")
            ),
            "worlds[0] = rapier-rope-f32",
        ),
        (
            "name = \"w\"\nsource = \"t\"\nscenarios = [\"nowhere.toml\"]\nworlds = [\"reference\"]\n[[claim]]\nid = \"c\"\ntext = \"t\"\nmeasure = \"floquet\"\nbound = { max = 1.0 }\n".to_string(),
            "scenarios[0] = \"nowhere.toml\"",
        ),
        (
            format!(
                "name = \"w\"\nsource = \"t\"\nscenarios = [{:?}]\nworlds = [\"reference\"]\n[[claim]]\nid = \"c\"\ntext = \"t\"\nquantity = \"theta\"\nmeasure = \"amplitude\"\ntrend = \"decreasing\"\n",
                s.join("paper-h200.toml")
            ),
            "a trend needs at least two scenarios",
        ),
    ] {
        let file = dir.path().join("top.toml");
        std::fs::write(&file, text).unwrap();
        let out = dir.path().join("out-top");
        let err = refused(&file, &out);
        assert!(
            err.contains("top.toml") && err.contains(fragment),
            "want {fragment:?} in {err}"
        );
        assert!(!out.exists());
    }
}

#[test]
fn a_sentence_names_a_strict_trend_before_a_small_spread() {
    // The paper's ODE's max |theta| falls by 5 % (3.26e-2 to 3.10e-2): it "falls", which is
    // what the trend rule judges, though it also stays within 10 %.
    assert_eq!(
        measure::describe(&[3.26e-2, 3.12e-2, 3.10e-2], 0.1),
        "falls by 4.9 %"
    );
    // (1.3 - 1) / 1 and (3.26e-2 - 3.10e-2) / 3.26e-2, to the one decimal shown.
    assert_eq!(measure::describe(&[1.0, 1.2, 1.3], 0.1), "rises by 30.0 %");
    // The printed series' max |theta|: 0.02631917552 to 0.02631918045, 1.87e-5 %.
    assert_eq!(
        measure::describe(&[0.02631917552, 0.02631918043, 0.02631918045], 0.1),
        "rises by 1.9e-5 %"
    );
    assert_eq!(
        measure::describe(&[10.5, 10.5, 10.5], 0.1),
        "stays the same"
    );
    assert_eq!(
        measure::describe(&[12.0, 10.0, 10.5], 0.2),
        "stays within 20 %"
    );
    assert_eq!(
        measure::describe(&[12.0, 10.0, 10.5], 0.1),
        "goes up and down"
    );
}
