//! Validation of the `[check]` table: each `[check.<solver>] <quantity> = bound` must name a
//! solver the scenario runs (not the reference, which is the yardstick) and one of the four
//! quantities; a bound is a positive number (an upper limit on the max-abs error) or a table
//! `{ max, min, metric }` with at least one limit.

use std::collections::BTreeMap;

use super::raw::RawBound;
use super::validate::Check;
use crate::check::{Bound, Metric};
use crate::compare::QUANTITIES;
use crate::error::InputError;
use crate::solvers::SolverSpec;

pub(super) fn checks(
    c: &Check,
    raw: Option<BTreeMap<String, BTreeMap<String, RawBound>>>,
    solvers: &[SolverSpec],
) -> Result<Vec<Bound>, InputError> {
    let mut out = Vec::new();
    for (solver, table) in raw.unwrap_or_default() {
        let key = format!("check.{solver}");
        if solver == "reference" || !solvers.iter().any(|s| s.id() == solver) {
            return Err(c.invalid(
                &key,
                "(table)",
                "must name a solver this scenario runs other than the reference",
            ));
        }
        for (quantity, bound) in table {
            let key = format!("check.{solver}.{quantity}");
            let q = QUANTITIES
                .iter()
                .position(|n| *n == quantity)
                .ok_or_else(|| {
                    c.invalid(
                        &key,
                        "(bound)",
                        "the quantity must be one of theta, phi, theta_dot, phi_dot",
                    )
                })?;
            let (max, min, metric) = bound_parts(c, &key, &bound)?;
            let max = max
                .map(|v| c.positive(&format!("{key}.max"), v))
                .transpose()?;
            let min = min
                .map(|v| c.positive(&format!("{key}.min"), v))
                .transpose()?;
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
                solver: solver.clone(),
                quantity: q,
                metric,
                max,
                min,
            });
        }
    }
    Ok(out)
}

/// (max, min, metric) of one written bound.
fn bound_parts(
    c: &Check,
    key: &str,
    bound: &RawBound,
) -> Result<(Option<f64>, Option<f64>, Metric), InputError> {
    let number = |k: &str, v: &toml::Value| -> Result<f64, InputError> {
        v.as_float()
            .or_else(|| v.as_integer().map(|i| i as f64))
            .ok_or_else(|| c.invalid(k, v, "must be a number"))
    };
    let toml::Value::Table(t) = bound else {
        let max = number(key, bound).map_err(|_| {
            c.invalid(
                key,
                bound,
                "must be a number (an upper limit on the max-abs error) or a table { max, min, metric }",
            )
        })?;
        return Ok((Some(max), None, Metric::MaxAbs));
    };
    let mut parts = (None, None, Metric::MaxAbs);
    for (k, v) in t {
        let sub = format!("{key}.{k}");
        match k.as_str() {
            "max" => parts.0 = Some(number(&sub, v)?),
            "min" => parts.1 = Some(number(&sub, v)?),
            "metric" => {
                parts.2 = v.as_str().and_then(Metric::parse).ok_or_else(|| {
                    c.invalid(&sub, v, "must be \"max-abs\", \"rms\" or \"relative\"")
                })?
            }
            _ => return Err(c.invalid(&sub, v, "is not a bound key: use max, min or metric")),
        }
    }
    if parts.0.is_none() && parts.1.is_none() {
        return Err(c.invalid(key, bound, "needs max, min or both"));
    }
    Ok(parts)
}
