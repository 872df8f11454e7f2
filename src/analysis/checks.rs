//! `[check]` bounds evaluated on the computed metrics: each bound's measured value and its
//! status. Part of the analysis, so that `check`, the report, summary.json and JUnit only show
//! the same results.

use serde::Serialize;

use super::metrics::ErrorMetrics;
use crate::spec::{Bound, SolverId};

/// Whether a bound held.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum CheckStatus {
    Pass,
    Fail,
    /// The bound's solver was not selected for this run (`--solvers`).
    NotRun,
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
}

impl CheckResult {
    pub fn passed(&self) -> bool {
        self.status == CheckStatus::Pass
    }
}

/// Evaluates every bound against the metrics of the solvers that ran.
pub fn evaluate(bounds: &[Bound], errors: &[(SolverId, ErrorMetrics)]) -> Vec<CheckResult> {
    bounds
        .iter()
        .map(|b| {
            let measured = errors
                .iter()
                .find(|(id, _)| *id == b.solver)
                .map(|(_, e)| e.get(b.quantity).get(b.metric));
            let status = match measured {
                None => CheckStatus::NotRun,
                Some(v)
                    if v.is_finite()
                        && b.max.is_none_or(|hi| v <= hi)
                        && b.min.is_none_or(|lo| v >= lo) =>
                {
                    CheckStatus::Pass
                }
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
            }
        })
        .collect()
}
