//! Validation of the `[check]` table: each `[check.<solver>] <quantity> = bound` must name a
//! solver the scenario runs (not the reference, which is the yardstick); the solver ids, the
//! quantities and the metrics are enums, so serde has already refused any other name. A bound
//! is a positive number (an upper limit on the max-abs error) or a table `{ max, min, metric }`
//! with at least one limit.

use super::raw::{Key, RawBound, RawBoundTable, RawChecks};
use super::rules::Check;
use crate::error::InputError;
use crate::spec::{Bound, Metric, SolverId, SolverSpec};

pub(super) fn checks(
    c: &Check,
    raw: Option<RawChecks>,
    solvers: &[SolverSpec],
) -> Result<Vec<Bound>, InputError> {
    let mut out = Vec::new();
    for (Key(solver), table) in raw.unwrap_or_default() {
        if solver == SolverId::Reference || !solvers.iter().any(|s| s.id() == solver) {
            return Err(c.invalid(
                &format!("check.{solver}"),
                "(table)",
                "must name a solver this scenario runs other than the reference",
            ));
        }
        for (Key(quantity), bound) in table {
            let key = format!("check.{solver}.{quantity}");
            let (max, min, metric) = match bound {
                RawBound::Max(max) => (Some(max), None, Metric::MaxAbs),
                RawBound::Table(RawBoundTable { max, min, metric }) => {
                    if max.is_none() && min.is_none() {
                        return Err(c.invalid(&key, "{}", "needs max, min or both"));
                    }
                    (max, min, metric.unwrap_or(Metric::MaxAbs))
                }
            };
            let limit = |name: &str, v: Option<f64>| {
                v.map(|v| c.positive(&format!("{key}.{name}"), v))
                    .transpose()
            };
            let max = limit("max", max)?;
            let min = limit("min", min)?;
            if let (Some(lo), Some(hi)) = (min, max)
                && lo > hi
            {
                return Err(c.invalid(
                    &format!("{key}.min"),
                    lo,
                    format!("must not exceed max = {hi}"),
                ));
            }
            out.push(Bound {
                solver,
                quantity,
                metric,
                max,
                min,
            });
        }
    }
    Ok(out)
}
