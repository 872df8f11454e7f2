//! `[check]` bounds evaluated on the computed metrics: each bound's measured value, what it
//! guards and its status. Part of the analysis, so that `check`, the report, summary.json and
//! JUnit only show the same results.
//!
//! What a bound guards follows the verdict's class of the quantity it sits on (see
//! [`super::verdict`]), not the bound's shape: a bound on a quantity the verdict calls a
//! disagreement records a known disagreement, whatever it was written as. A bound that cannot
//! fail in practice is itself a failure ([`CheckStatus::CannotFail`]): an upper bound on an
//! agreement wider than the quantity's own amplitude, or an upper bound alone on a known
//! disagreement.

use serde::Serialize;
use strum::IntoStaticStr;

use super::metrics::ErrorMetrics;
use super::verdict::{Class, DISAGREES};
use crate::spec::{Bound, Metric, SolverId};

/// What a bound on an agreement guards.
pub const AN_AGREEMENT: &str = "an agreement";
/// What a bound on a disagreement guards.
pub const A_KNOWN_DISAGREEMENT: &str = "a known disagreement";
/// What a bound guards when its solver did not run or failed: no measurement, no class.
pub const NOT_MEASURED: &str = "-";

/// Whether a bound held.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, IntoStaticStr)]
#[serde(rename_all = "kebab-case")]
#[strum(serialize_all = "kebab-case")]
pub enum CheckStatus {
    Pass,
    Fail,
    /// The bound's solver was not selected for this run (`--solvers`).
    NotRun,
    /// A relative bound on a quantity the reference holds at exactly zero: a relative error
    /// has no meaning there. Counts as a failure: the bound cannot be checked as written.
    Undefined,
    /// The measured value is inside the bound, but the bound guards nothing: an upper limit
    /// on an agreement above the quantity's amplitude, or an upper limit alone on a known
    /// disagreement. Counts as a failure: the bound must be rewritten so that it can fail.
    CannotFail,
}

impl CheckStatus {
    /// `pass`, `fail`, `not-run`, `undefined` or `cannot-fail`, as summary.json spells it.
    pub fn name(self) -> &'static str {
        self.into()
    }
}

/// A bound and what was measured.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CheckResult {
    #[serde(flatten)]
    pub bound: Bound,
    /// The metric's value; `None` when the solver did not run.
    pub measured: Option<f64>,
    pub status: CheckStatus,
    /// What the bound guards: [`AN_AGREEMENT`], or [`A_KNOWN_DISAGREEMENT`] when the verdict
    /// calls the quantity a disagreement; [`NOT_MEASURED`] when the solver did not run or
    /// failed. When the reference holds the quantity at zero (no amplitude, so no class) the
    /// bound's shape decides: a lower limit alone documents a known disagreement.
    pub guards: &'static str,
    /// The reference's max |quantity| (rad or rad/s): the scale that relative errors, the
    /// verdict's classes and the widest useful upper bound are measured against.
    pub amplitude: f64,
    /// The solver's max-abs error in the quantity over [`Self::amplitude`]; `None` when the
    /// solver did not run.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub relative: Option<f64>,
    /// When the bound's solver failed: its failure, in one sentence.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub failure: Option<String>,
}

impl CheckResult {
    pub fn passed(&self) -> bool {
        self.status == CheckStatus::Pass
    }

    /// Why a bound could not be checked or cannot fail, in the user's terms.
    pub fn note(&self) -> Option<String> {
        if let Some(f) = &self.failure {
            return Some(f.clone());
        }
        let q = self.bound.quantity;
        match self.status {
            CheckStatus::Undefined => Some(format!(
                "undefined: the reference's {q} is identically zero, so its relative error has \
                 no meaning; bound it with metric = \"max-abs\""
            )),
            CheckStatus::CannotFail => Some(self.cannot_fail_note()),
            _ => None,
        }
    }

    fn cannot_fail_note(&self) -> String {
        let (q, unit) = (self.bound.quantity, self.bound.quantity.unit());
        // Three significant digits, as the tables show numbers (the analysis does no
        // rendering of its own, so not through `render::sig`).
        let sig = |v: f64| format!("{v:.2e}");
        let measured = self.measured.map_or("-".into(), sig);
        let amplitude = format!(
            "{q}'s amplitude {} {unit} (the reference's max |{q}|)",
            sig(self.amplitude)
        );
        if self.guards == A_KNOWN_DISAGREEMENT {
            format!(
                "cannot fail: measured {measured}, {} of {amplitude}, above the verdict's \
                 {DISAGREES:e}: a known disagreement, and max alone cannot catch it vanishing; \
                 add min: a band {{ min, max }} around the measured value, or min alone",
                self.relative.map_or("-".into(), sig),
            )
        } else {
            let max = self.bound.max.unwrap_or(f64::NAN);
            let (wider, below) = match self.bound.metric {
                Metric::Relative => (
                    format!("max = {max:e} is wider than 1, an error as large as {amplitude}"),
                    "1",
                ),
                Metric::MaxAbs | Metric::Rms => (
                    format!("max = {max:e} {unit} is wider than {amplitude}"),
                    "the amplitude",
                ),
            };
            format!(
                "cannot fail: measured {measured}, but {wider}, so it guards nothing; write a \
                 max below {below}, a band {{ min, max }} around the measured value, or a lower \
                 bound min"
            )
        }
    }
}

/// Evaluates every bound against the metrics of the solvers that ran, `amplitudes` being the
/// reference's max |quantity| in state order; a bound on a solver that failed fails, naming
/// the failure.
pub fn evaluate(
    bounds: &[Bound],
    errors: &[(SolverId, ErrorMetrics)],
    failed: &[super::SolverFailure],
    amplitudes: &[f64; 4],
) -> Vec<CheckResult> {
    bounds
        .iter()
        .map(|b| {
            let error = errors
                .iter()
                .find(|(id, _)| *id == b.solver)
                .map(|(_, e)| e.get(b.quantity));
            let measured = error.map(|e| e.get(b.metric));
            let relative = error.map(|e| e.relative);
            let amplitude = amplitudes[b.quantity.index()];
            let failure = failed
                .iter()
                .find(|f| f.solver == b.solver && measured.is_none())
                .map(super::SolverFailure::sentence);
            // No class without an amplitude: a quantity the reference holds at zero has no
            // scale to judge an error against, so neither label nor "cannot fail" applies.
            let class = relative.filter(|_| amplitude > 0.0).map(Class::of);
            let disagreement = match class {
                Some(c) => c == Class::Disagrees,
                None => b.pins_a_disagreement(),
            };
            let guards = match (measured, disagreement) {
                // Nothing measured, no class: the label would only repeat the bound's shape,
                // which may say the opposite of what the verdict says when the solver runs.
                (None, _) => NOT_MEASURED,
                (Some(_), true) => A_KNOWN_DISAGREEMENT,
                (Some(_), false) => AN_AGREEMENT,
            };
            let status = match measured {
                None if failure.is_some() => CheckStatus::Fail,
                None => CheckStatus::NotRun,
                Some(v)
                    if v.is_finite()
                        && b.max.is_none_or(|hi| v <= hi)
                        && b.min.is_none_or(|lo| v >= lo) =>
                {
                    match class {
                        Some(_) if cannot_fail(b, disagreement, amplitude) => {
                            CheckStatus::CannotFail
                        }
                        _ => CheckStatus::Pass,
                    }
                }
                Some(v) if v.is_nan() && b.metric == Metric::Relative => CheckStatus::Undefined,
                Some(_) => CheckStatus::Fail,
            };
            CheckResult {
                bound: b.clone(),
                measured,
                status,
                guards,
                amplitude,
                relative,
                failure,
            }
        })
        .collect()
}

/// Whether a bound that holds could not fail in practice. Only a bound that holds is judged:
/// one whose value is outside it has failed, and says so with the measurement.
///
/// - On a known disagreement, an upper limit alone records the disagreement with a ceiling
///   that a change making the solver agree (the disagreement vanishing, or hidden by a bug)
///   passes just as well; the quality bar pins a known disagreement from below, so it needs
///   `min` (with `max` as a regression ceiling, if wanted).
/// - On an agreement, an upper limit above the quantity's amplitude (for max-abs and RMS, the
///   reference's max |quantity|; for the relative metric, 1) allows an error as large as the
///   whole response: a solver would have to be wrong by more than the motion itself to fail
///   it, and by then the verdict calls it a disagreement anyway.
fn cannot_fail(b: &Bound, disagreement: bool, amplitude: f64) -> bool {
    if disagreement {
        return b.min.is_none();
    }
    let ceiling = match b.metric {
        Metric::Relative => 1.0,
        Metric::MaxAbs | Metric::Rms => amplitude,
    };
    b.max.is_some_and(|hi| hi > ceiling)
}
