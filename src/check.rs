//! CI regression checks: a scenario's `[check]` table bounds error metrics against the
//! reference, `[check.<solver>] <quantity> = bound`. An upper bound guards an agreement; a lower
//! bound pins a known disagreement, so that a regression that hides it is caught too. This
//! module evaluates the bounds on a finished run and renders JUnit XML; `solidpend check`
//! prints and exits with the outcome.

use std::fmt::Write as _;

use serde::Serialize;

use crate::compare::{self, QUANTITIES};
use crate::run::Outcome;

/// Which error metric a bound limits.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Metric {
    /// max |solver - reference| (rad or rad/s).
    MaxAbs,
    /// RMS of solver - reference over the samples.
    Rms,
    /// max-abs divided by the reference's max |quantity| (its amplitude).
    Relative,
}

impl Metric {
    pub fn name(&self) -> &'static str {
        match self {
            Metric::MaxAbs => "max-abs",
            Metric::Rms => "rms",
            Metric::Relative => "relative",
        }
    }

    pub fn parse(s: &str) -> Option<Metric> {
        [Metric::MaxAbs, Metric::Rms, Metric::Relative]
            .into_iter()
            .find(|m| m.name() == s)
    }
}

/// One validated bound.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Bound {
    pub solver: String,
    /// Index into [`QUANTITIES`].
    pub quantity: usize,
    pub metric: Metric,
    /// Upper limit, if any.
    pub max: Option<f64>,
    /// Lower limit, if any.
    pub min: Option<f64>,
}

/// A bound and what was measured.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CheckResult {
    pub scenario: String,
    pub solver: String,
    pub quantity: &'static str,
    pub metric: Metric,
    pub measured: f64,
    pub max: Option<f64>,
    pub min: Option<f64>,
    pub pass: bool,
}

impl CheckResult {
    /// "measured <= max", "min <= measured" or both, as text.
    pub fn bound_text(&self) -> String {
        match (self.min, self.max) {
            (Some(lo), Some(hi)) => format!("[{lo:e}, {hi:e}]"),
            (None, Some(hi)) => format!("<= {hi:e}"),
            (Some(lo), None) => format!(">= {lo:e}"),
            (None, None) => "none".into(),
        }
    }
}

/// Evaluates every bound of `outcome`'s scenario. A bound on a solver that did not run
/// fails, with a NaN measurement.
pub fn evaluate(outcome: &Outcome) -> Vec<CheckResult> {
    let sc = &outcome.prepared.scenario;
    let reference = &outcome.runs[0].trajectory;
    sc.checks
        .iter()
        .map(|b| {
            let measured = outcome
                .runs
                .iter()
                .find(|r| r.spec.id() == b.solver)
                .and_then(|r| r.error)
                .map(|e| {
                    let d = e.0[b.quantity];
                    match b.metric {
                        Metric::MaxAbs => d.max_abs,
                        Metric::Rms => d.rms,
                        Metric::Relative => d.max_abs / compare::amplitude(reference, b.quantity),
                    }
                })
                .unwrap_or(f64::NAN);
            let pass = measured.is_finite()
                && b.max.is_none_or(|hi| measured <= hi)
                && b.min.is_none_or(|lo| measured >= lo);
            CheckResult {
                scenario: sc.name.clone(),
                solver: b.solver.clone(),
                quantity: QUANTITIES[b.quantity],
                metric: b.metric,
                measured,
                max: b.max,
                min: b.min,
                pass,
            }
        })
        .collect()
}

/// JUnit XML for `results`: one test case per bound, grouped by scenario.
pub fn junit(results: &[CheckResult]) -> String {
    let failures = results.iter().filter(|r| !r.pass).count();
    let mut s = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        s,
        "<testsuites name=\"solidpend check\" tests=\"{}\" failures=\"{failures}\">",
        results.len()
    );
    let mut scenarios: Vec<&str> = results.iter().map(|r| r.scenario.as_str()).collect();
    scenarios.dedup();
    for sc in scenarios {
        let cases: Vec<_> = results.iter().filter(|r| r.scenario == sc).collect();
        let fails = cases.iter().filter(|r| !r.pass).count();
        let _ = writeln!(
            s,
            "  <testsuite name=\"{}\" tests=\"{}\" failures=\"{fails}\">",
            xml(sc),
            cases.len()
        );
        for r in cases {
            let name = format!(
                "{} {} {} {}",
                r.solver,
                r.quantity,
                r.metric.name(),
                r.bound_text()
            );
            let _ = write!(
                s,
                "    <testcase classname=\"{}\" name=\"{}\"",
                xml(sc),
                xml(&name)
            );
            if r.pass {
                s.push_str("/>\n");
            } else {
                let _ = writeln!(
                    s,
                    ">\n      <failure message=\"measured {:e}, bound {}\"/>\n    </testcase>",
                    r.measured,
                    xml(&r.bound_text())
                );
            }
        }
        s.push_str("  </testsuite>\n");
    }
    s.push_str("</testsuites>\n");
    s
}

/// Escapes text for an XML attribute.
pub fn xml(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}
