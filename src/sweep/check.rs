//! The checks a row read back from a journal (points.csv or a shard) must pass before a resume
//! or a merge keeps it: its coordinates and groups are, bit for bit, what the plan builds for
//! its point; its solver is one the sweep writes rows for; its status agrees with what it
//! carries, and its errors are values a comparison can produce. A journal is only ever
//! appended to by this program, and a kill cuts at most its last line (dropped by the reader),
//! so a row that fails here was edited or written by something else: it is refused, never
//! recomputed silently over.

use crate::spec::SolverId;

use super::Plan;
use super::rows::{self, Row, Status};

/// Why a row is refused: the column and its value as written, and the rule it breaks.
#[derive(Clone, Debug, PartialEq)]
pub struct Bad {
    pub column: String,
    pub value: String,
    pub rule: String,
}

fn bad(column: &str, value: impl ToString, rule: impl Into<String>) -> Bad {
    Bad {
        column: column.to_string(),
        value: value.to_string(),
        rule: rule.into(),
    }
}

/// Checks `row` against `plan`'s point `row.point` (which the reader has already bounded to
/// the sweep's points).
pub fn row(plan: &Plan, row: &Row) -> Result<(), Bad> {
    let sweep = &plan.sweep;
    for (axis, (&i, &v)) in sweep
        .axes
        .iter()
        .zip(sweep.indices(row.point).iter().zip(&row.coords))
    {
        // The CSV holds shortest round-trip numbers, so a row written by this sweep reads back
        // to the very bits of the axis value: anything else was edited.
        if v.to_bits() != axis.coords[i].to_bits() {
            return Err(bad(
                &axis.name,
                rows::num(v),
                format!(
                    "point {} has {} = {} in this sweep",
                    row.point,
                    axis.name,
                    rows::num(axis.coords[i])
                ),
            ));
        }
    }
    if plan.groups_fingerprint(row.point) != rows::groups_fingerprint(sweep, &row.groups) {
        // Rare (an edited file): rebuild the point to name the column that differs.
        let expected = super::group_values(plan.point(row.point).groups());
        let (i, name) = rows::written_groups(sweep)
            .find(|&(i, _)| row.groups[i].to_bits() != expected[i].to_bits())
            .expect("the fingerprints differ, so some group does");
        return Err(bad(
            name,
            rows::num(row.groups[i]),
            format!(
                "point {} has {name} = {} in this sweep",
                row.point,
                rows::num(expected[i])
            ),
        ));
    }
    if !sweep.row_solvers().contains(&row.solver) {
        return Err(bad(
            "solver",
            row.solver,
            format!(
                "this sweep writes rows for {}",
                sweep
                    .row_solvers()
                    .iter()
                    .map(|s| s.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        ));
    }
    status(row)?;
    if let Some(e) = &row.errors {
        errors(e)?;
    }
    Ok(())
}

/// The status against what the row carries, as `sweep::evaluate` writes rows: the reference's
/// row never has errors; an ok row of a compared solver has them, and steps, and no message;
/// a refused row has neither errors nor steps; a failed row has a message (its errors, when
/// the string went slack, are kept).
fn status(row: &Row) -> Result<(), Bad> {
    let st = row.status.as_str();
    let reference = row.solver == SolverId::Reference;
    if reference && row.errors.is_some() {
        return Err(bad(
            "theta_max_abs",
            "(a number)",
            "the reference's row has no errors: it is what the others are measured against",
        ));
    }
    match row.status {
        Status::Ok => {
            if !reference && row.errors.is_none() {
                return Err(bad(
                    "theta_max_abs",
                    "(empty)",
                    format!("an ok row of {} has its errors", row.solver),
                ));
            }
            if row.steps.is_none() {
                return Err(bad("steps", "(empty)", "an ok row has its steps"));
            }
            if !row.message.is_empty() {
                return Err(bad(
                    "status",
                    st,
                    "an ok row has no message; this one has one, so its status was changed",
                ));
            }
        }
        Status::Refused => {
            if row.errors.is_some() || row.steps.is_some() {
                return Err(bad(
                    "status",
                    st,
                    "a refused row ran nothing, so it has no errors and no steps",
                ));
            }
        }
        Status::Failed => {
            if row.message.is_empty() {
                return Err(bad(
                    "status",
                    st,
                    "a failed row says why in its message; this one has none",
                ));
            }
        }
    }
    Ok(())
}

/// Errors as a comparison of finite trajectories (a diverged solver fails instead) produces
/// them: max-abs and RMS finite and >= 0; a relative error is the max-abs over the
/// reference's amplitude, so it is 0 or NaN (0 / 0, a quantity the reference holds at zero)
/// where the max-abs is 0, and above 0, +inf included (over a zero amplitude), elsewhere.
fn errors(e: &rows::RowErrors) -> Result<(), Bad> {
    let names = rows::METRIC_COLUMNS;
    let plain = e.max_abs.iter().chain(&e.relative).chain(&e.rms);
    for (k, (&v, name)) in plain.zip(names).enumerate() {
        if (4..6).contains(&k) {
            let max_abs = e.max_abs[k - 4];
            let fits = if max_abs == 0.0 {
                v == 0.0 || v.is_nan()
            } else {
                v > 0.0
            };
            if !fits {
                return Err(bad(
                    name,
                    rows::num(v),
                    format!(
                        "a relative error is max-abs over the amplitude, and this row's max-abs \
                         is {}",
                        rows::num(max_abs)
                    ),
                ));
            }
        } else if !(v.is_finite() && v >= 0.0) {
            return Err(bad(name, rows::num(v), "an error is finite and >= 0"));
        }
    }
    Ok(())
}
