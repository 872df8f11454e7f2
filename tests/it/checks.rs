//! `[check]` bounds that can fail: what a bound guards follows the verdict's class of the
//! quantity it sits on (issue 18: twelve shipped upper bounds sat on disagreements, labelled
//! "an agreement", several wider than the quantity's own amplitude), and a bound that guards
//! nothing fails as "cannot fail". First on small synthetic metrics (one quantity, a chosen
//! amplitude and error), then through `check` and its JUnit, then on every shipped scenario.

use assert_cmd::Command;

use solidpend::analysis::checks::{A_KNOWN_DISAGREEMENT, AN_AGREEMENT, NOT_MEASURED, evaluate};
use solidpend::analysis::verdict::DISAGREES;
use solidpend::analysis::{CheckResult, CheckStatus, Class, ErrorMetrics, QuantityError};
use solidpend::render::{junit, tables};
use solidpend::spec::{Bound, Metric, Quantity, SolverId};

/// theta's amplitude in the synthetic cases, rad: fixed-anchor's (0.300 rad, measured).
const AMPLITUDE: f64 = 0.3;

/// `bound` on rk4's theta, whose max-abs error is `max_abs` against a reference whose max
/// |theta| is `amplitude` (the other quantities agree to 1e-9 of a unit amplitude). RMS is
/// half the max-abs, as for a sinusoidal error.
fn check_amplitude(bound: Bound, max_abs: f64, amplitude: f64) -> CheckResult {
    let agree = QuantityError {
        max_abs: 1e-9,
        rms: 5e-10,
        relative: 1e-9,
    };
    let theta = QuantityError {
        max_abs,
        rms: max_abs / 2.0,
        relative: max_abs / amplitude,
    };
    let errors = [(SolverId::Rk4, ErrorMetrics([theta, agree, agree, agree]))];
    let mut results = evaluate(&[bound], &errors, &[], &[amplitude, 1.0, 1.0, 1.0]);
    results.pop().unwrap()
}

fn check(bound: Bound, max_abs: f64) -> CheckResult {
    check_amplitude(bound, max_abs, AMPLITUDE)
}

fn bound(min: Option<f64>, max: Option<f64>, metric: Metric) -> Bound {
    Bound {
        solver: SolverId::Rk4,
        quantity: Quantity::Theta,
        metric,
        max,
        min,
    }
}

fn upper(max: f64) -> Bound {
    bound(None, Some(max), Metric::MaxAbs)
}

#[test]
fn an_agreement_bound_wider_than_the_amplitude_cannot_fail() {
    // An error of 1e-2 rad is 0.033 of the 0.3 rad amplitude: "approximates", an agreement.
    let r = check(upper(0.5), 1e-2);
    assert_eq!(r.guards, AN_AGREEMENT);
    assert_eq!(r.status, CheckStatus::CannotFail, "{r:?}");
    let note = r.note().unwrap();
    assert!(
        note.contains("amplitude 3.00e-1 rad") && note.contains("{ min, max }"),
        "{note}"
    );
    // The same error under a ceiling below the amplitude is an agreement that can fail.
    assert_eq!(check(upper(0.2), 1e-2).status, CheckStatus::Pass);
    // Relative and RMS bounds: the ceiling is 1 (the whole amplitude) and the amplitude.
    let relative = |max| check(bound(None, Some(max), Metric::Relative), 1e-2).status;
    assert_eq!(relative(2.0), CheckStatus::CannotFail);
    assert_eq!(relative(0.5), CheckStatus::Pass);
    let rms = |max| check(bound(None, Some(max), Metric::Rms), 1e-2).status;
    assert_eq!(rms(0.4), CheckStatus::CannotFail);
    assert_eq!(rms(0.1), CheckStatus::Pass);
    // A band does not rescue a vacuous ceiling on an agreement.
    let band = check(bound(Some(1e-3), Some(0.5), Metric::MaxAbs), 1e-2);
    assert_eq!(band.status, CheckStatus::CannotFail);
}

#[test]
fn the_guards_label_follows_the_verdict_class() {
    // Just either side of the verdict's line, 5e-2 of the amplitude, the same band is an
    // agreement and then a known disagreement; so are an upper and a lower bound.
    let below = AMPLITUDE * DISAGREES * 0.98;
    let above = AMPLITUDE * DISAGREES * 1.02;
    assert_eq!(Class::of(below / AMPLITUDE), Class::Approximates);
    assert_eq!(Class::of(above / AMPLITUDE), Class::Disagrees);
    let band = || bound(Some(1e-4), Some(0.1), Metric::MaxAbs);
    assert_eq!(check(band(), below).guards, AN_AGREEMENT);
    let pinned = check(band(), above);
    assert_eq!(pinned.guards, A_KNOWN_DISAGREEMENT);
    assert_eq!(pinned.status, CheckStatus::Pass, "{pinned:?}");
    let lower = || bound(Some(1e-4), None, Metric::MaxAbs);
    assert_eq!(check(lower(), above).guards, A_KNOWN_DISAGREEMENT);
    assert_eq!(check(lower(), below).guards, AN_AGREEMENT);
    // The class, not the metric the bound is written in, decides: a relative lower bound on
    // the same disagreement.
    let relative = check(bound(Some(1e-2), None, Metric::Relative), above);
    assert_eq!(relative.guards, A_KNOWN_DISAGREEMENT);
}

#[test]
fn an_upper_bound_alone_on_a_disagreement_cannot_fail() {
    // fixed-anchor's rope as shipped: theta off by 0.373 rad on a 0.300 rad amplitude (1.24 of
    // it), under a ceiling of 4 rad. Pinned from below as well, the same disagreement holds.
    let r = check(upper(4.0), 0.373);
    assert_eq!(r.guards, A_KNOWN_DISAGREEMENT);
    assert_eq!(r.status, CheckStatus::CannotFail, "{r:?}");
    let note = r.note().unwrap();
    assert!(
        note.contains("add min") && note.contains("amplitude 3.00e-1 rad"),
        "{note}"
    );
    let band = check(bound(Some(0.19), Some(0.75), Metric::MaxAbs), 0.373);
    assert_eq!(band.status, CheckStatus::Pass, "{band:?}");
    // A value outside a bound has failed, whatever the bound's shape: the measurement is
    // what the user needs first.
    assert_eq!(check(upper(0.3), 0.373).status, CheckStatus::Fail);
}

#[test]
fn a_quantity_the_reference_holds_at_zero_has_no_class() {
    // No amplitude, no scale: an upper bound on an error of 0 stays an agreement that passes
    // (not a NaN "disagreement" it cannot fail), and a relative bound stays undefined.
    let r = check_amplitude(upper(1e-12), 0.0, 0.0);
    assert_eq!((r.guards, r.status), (AN_AGREEMENT, CheckStatus::Pass));
    let relative = check_amplitude(bound(None, Some(0.1), Metric::Relative), 0.0, 0.0);
    assert_eq!(relative.status, CheckStatus::Undefined);
    // Nor has a solver that did not run: no label rather than one read off the bound's shape.
    let r = evaluate(&[upper(4.0)], &[], &[], &[AMPLITUDE, 1.0, 1.0, 1.0]).remove(0);
    assert_eq!((r.guards, r.status), (NOT_MEASURED, CheckStatus::NotRun));
}

#[test]
fn cannot_fail_shows_in_summary_json_the_checks_table_and_junit() {
    let r = check(upper(4.0), 0.373);
    let json = serde_json::to_value(&r).unwrap();
    assert_eq!(json["status"], "cannot-fail", "{json}");
    assert_eq!(json["guards"], A_KNOWN_DISAGREEMENT, "{json}");
    assert_eq!(json["amplitude"], AMPLITUDE, "{json}");
    let table = tables::checks(&[("case", &r)], true).text("");
    assert!(table.contains("CANNOT FAIL"), "{table}");
    let xml = junit::render(&[("case", std::slice::from_ref(&r))]);
    assert!(
        xml.contains("failures=\"1\"") && xml.contains("type=\"cannot-fail\""),
        "{xml}"
    );
}

/// A scenario `check` runs in a few hundred milliseconds: RK4 on a free pendulum released at
/// theta = 0.3 rad, off by about 1.3e-6 rad (measured, tests/it/report.rs).
const FREE: &str = "[string]\nlength = 1.0\n[body]\nmass = 1.0\ninertia = 0.1\ncom_distance = 0.5\n\
    [anchor]\na = 0.0\nb = 0.0\nomega = 1.0\n[initial]\ntheta = 0.3\n[time]\nduration = 5.0\nsample = 0.05\n\
    [solvers]\nrk4 = { dt = 1e-2 }\n";

#[test]
fn check_fails_a_bound_wider_than_the_amplitude_and_says_what_to_write() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("wide.toml");
    // 1 rad on a theta that never leaves [-0.3, 0.3] rad.
    std::fs::write(&file, format!("{FREE}[check]\nrk4 = {{ theta = 1.0 }}\n")).unwrap();
    let junit = dir.path().join("junit.xml");
    let out = Command::cargo_bin("solidpend")
        .unwrap()
        .arg("check")
        .arg(&file)
        .arg("--junit")
        .arg(&junit)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{text}");
    assert!(
        text.contains("CANNOT FAIL") && text.contains("0 passed, 1 failed"),
        "{text}"
    );
    assert!(
        text.contains("theta's amplitude 3.00e-1 rad") && text.contains("{ min, max }"),
        "{text}"
    );
    let xml = std::fs::read_to_string(&junit).unwrap();
    assert!(xml.contains("type=\"cannot-fail\""), "{xml}");
}

/// Every shipped scenario, as `solidpend check scenarios/*.toml` runs it: every bound passes,
/// none labelled an agreement sits on a quantity the verdict calls a disagreement (the class
/// recomputed here from the error table and the amplitudes the report shows), no agreement's
/// ceiling is wider than the quantity's amplitude, every known disagreement is pinned from
/// below above the verdict's line (so that `check` fails before it could vanish unseen), and
/// each measured value sits strictly inside its bound.
#[test]
fn slow_every_shipped_bound_can_fail() {
    assert_bounds_can_fail(crate::helpers::shipped_analyses());
}

/// The same for the MuJoCo scenarios (`scenarios/mujoco/`, the `mujoco` feature's).
#[cfg(feature = "mujoco")]
#[test]
fn slow_every_shipped_mujoco_bound_can_fail() {
    assert_bounds_can_fail(crate::helpers::mujoco_analyses());
}

fn assert_bounds_can_fail(analyses: &[(String, solidpend::analysis::Analysis)]) {
    let mut problems = Vec::new();
    for (name, a) in analyses {
        for r in &a.checks {
            let b = &r.bound;
            let what = format!(
                "{name}: {} {} {} {}",
                b.solver,
                b.quantity,
                b.metric,
                b.text()
            );
            let Some(c) = a.find(b.solver) else {
                problems.push(format!("{what}: the solver did not run"));
                continue;
            };
            let amplitude = a.amplitudes[b.quantity.index()];
            let class = Class::of(c.error.get(b.quantity).max_abs / amplitude);
            let measured = r.measured.unwrap();
            let ceiling = match b.metric {
                Metric::Relative => 1.0,
                _ => amplitude,
            };
            let line = match b.metric {
                Metric::Relative => DISAGREES,
                // RMS is at most max-abs, so an RMS floor at the line is conservative.
                _ => DISAGREES * amplitude,
            };
            if r.status != CheckStatus::Pass {
                problems.push(format!("{what}: {:?}: {:?}", r.status, r.note()));
            }
            if r.guards == AN_AGREEMENT && class == Class::Disagrees {
                problems.push(format!("{what}: labelled an agreement on a disagreement"));
            }
            if class == Class::Disagrees {
                if b.min.is_none_or(|lo| lo < line) {
                    problems.push(format!("{what}: a disagreement not pinned above {line:e}"));
                }
            } else if b.max.is_some_and(|hi| hi > ceiling) {
                problems.push(format!("{what}: wider than the amplitude {ceiling:e}"));
            }
            if b.min.is_some_and(|lo| measured <= lo) || b.max.is_some_and(|hi| measured >= hi) {
                problems.push(format!(
                    "{what}: measured {measured:e} is not strictly inside"
                ));
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}
