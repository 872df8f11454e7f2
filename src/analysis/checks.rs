//! `[check]` bounds evaluated on the computed metrics: each bound's measured value and its
//! status. Part of the analysis, so that `check`, the report, summary.json and JUnit only show
//! the same results.

use serde::Serialize;

use super::metrics::ErrorMetrics;
use crate::spec::{Bound, Metric, SolverId};

/// Whether a bound held.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum CheckStatus {
    Pass,
    Fail,
    /// The bound's solver was not selected for this run (`--solvers`).
    NotRun,
    /// A relative bound on a quantity the reference holds at exactly zero: a relative error
    /// has no meaning there. Counts as a failure: the bound cannot be checked as written.
    Undefined,
}

/// A bound and what was measured.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CheckResult {
    #[serde(flatten)]
    pub bound: Bound,
    /// The metric's value; `None` when the solver did not run.
    pub measured: Option<f64>,
    pub status: CheckStatus,
    /// What the bound guards: an agreement (an upper limit) or a known disagreement that must
    /// stay visible (a lower limit only).
    pub guards: &'static str,
    /// When the bound's solver failed: its failure, in one sentence.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub failure: Option<String>,
}

impl CheckResult {
    pub fn passed(&self) -> bool {
        self.status == CheckStatus::Pass
    }

    /// Why a bound could not be checked, in the user's terms.
    pub fn note(&self) -> Option<String> {
        if let Some(f) = &self.failure {
            return Some(f.clone());
        }
        (self.status == CheckStatus::Undefined).then(|| {
            format!(
                "undefined: the reference's {} is identically zero, so its relative error has \
                 no meaning; bound it with metric = \"max-abs\"",
                self.bound.quantity
            )
        })
    }
}

/// Evaluates every bound against the metrics of the solvers that ran; a bound on a solver
/// that failed fails, naming the failure.
pub fn evaluate(
    bounds: &[Bound],
    errors: &[(SolverId, ErrorMetrics)],
    failed: &[super::SolverFailure],
) -> Vec<CheckResult> {
    bounds
        .iter()
        .map(|b| {
            let measured = errors
                .iter()
                .find(|(id, _)| *id == b.solver)
                .map(|(_, e)| e.get(b.quantity).get(b.metric));
            let failure = failed
                .iter()
                .find(|f| f.solver == b.solver && measured.is_none())
                .map(super::SolverFailure::sentence);
            let status = match measured {
                None if failure.is_some() => CheckStatus::Fail,
                None => CheckStatus::NotRun,
                Some(v)
                    if v.is_finite()
                        && b.max.is_none_or(|hi| v <= hi)
                        && b.min.is_none_or(|lo| v >= lo) =>
                {
                    CheckStatus::Pass
                }
                Some(v) if v.is_nan() && b.metric == Metric::Relative => CheckStatus::Undefined,
                Some(_) => CheckStatus::Fail,
            };
            CheckResult {
                bound: b.clone(),
                measured,
                status,
                guards: if b.pins_a_disagreement() {
                    "a known disagreement"
                } else {
                    "an agreement"
                },
                failure,
            }
        })
        .collect()
}
