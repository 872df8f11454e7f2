//! What a sweep's rows say, reduced once here so that every renderer states the same numbers:
//! counts by status, per solver the fitted log-log slope of its error along the first axis
//! (one fit per combination of the other axes), the stretches of the first axis where the
//! error stays within 1% and 10%, and whether each point lies in the paper's eq. (25) domain
//! as `docs/sweeps.md` reads it. The summary and the report read [`Entry`]s, the few bytes
//! of a row they use, so that finishing a large sweep holds no rows.

use std::collections::BTreeMap;

use serde::Serialize;

use crate::spec::{Metric, SolverId};

use super::rows::{Row, Status};
use super::spec::Sweep;

/// The error levels a report draws as contours and states regions for, in the metric's unit
/// (for `relative`: 1% and 10%).
pub const THRESHOLDS: [f64; 2] = [0.01, 0.1];

/// The paper's eq. (25) says only "eps -> inf; gamma, Omega, delta, sigma -> 0; omega_n -> inf".
/// We read "large" as at least 10 and "small" as at most 0.1, one decade from 1, on the
/// quantities as the series' denominators use them (omega_n^2 and Omega^2).
pub const DOMAIN_LARGE: f64 = 10.0;
pub const DOMAIN_SMALL: f64 = 0.1;

/// Whether a point's groups (eps, delta, sigma, mu, gamma, omega_n^2, Omega^2) lie in the
/// eq. (25) domain as read by [`DOMAIN_LARGE`] and [`DOMAIN_SMALL`]; mu is not constrained.
pub fn in_domain(groups: &[f64; 7]) -> bool {
    let [eps, delta, sigma, _mu, gamma, omega_n2, big_omega2] = *groups;
    eps >= DOMAIN_LARGE
        && omega_n2 >= DOMAIN_LARGE
        && [gamma, big_omega2, delta, sigma]
            .iter()
            .all(|&v| v <= DOMAIN_SMALL)
}

/// The value a map shows for `row`: the larger angle's `metric`, when the row is ok.
pub fn value(row: &Row, metric: Metric) -> Option<f64> {
    match (row.status, &row.errors) {
        (Status::Ok, Some(e)) => Some(e.angle(metric)),
        _ => None,
    }
}

/// One row as the summary and the report use it: 24 bytes, where a [`Row`] holds about 200
/// and its coordinates and message besides. Its coordinates follow from its point
/// ([`coord`]); the refused and failed rows a report lists are read again from points.csv.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Entry {
    /// [`value`] of the row in the sweep's metric.
    pub value: Option<f64>,
    pub point: u32,
    pub solver: SolverId,
    pub status: Status,
    /// Whether the point lies in the eq. (25) domain ([`in_domain`] of its groups).
    pub in_domain: bool,
}

impl Entry {
    pub fn of(row: &Row, metric: Metric) -> Entry {
        Entry {
            value: value(row, metric),
            point: u32::try_from(row.point).expect("a sweep has at most 10^6 points"),
            solver: row.solver,
            status: row.status,
            in_domain: in_domain(&row.groups),
        }
    }

    /// The 1-based point.
    pub fn point(&self) -> usize {
        self.point as usize
    }
}

/// The value of axis `axis` at 1-based `point`.
pub fn coord(sweep: &Sweep, point: usize, axis: usize) -> f64 {
    sweep.axes[axis].coords[sweep.indices(point)[axis]]
}

/// The other axes' values that fix one line along the first axis.
pub type At = Vec<(String, f64)>;

/// A least-squares fit of log10(error) against log10(first axis).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Slope {
    pub at: At,
    /// `None` with fewer than three ok points of positive error.
    pub slope: Option<f64>,
    /// The points the fit used.
    pub points: usize,
    /// The first-axis range they span.
    pub from: f64,
    pub to: f64,
}

/// Where along the first axis the error stays at or below `threshold`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Region {
    pub at: At,
    pub threshold: f64,
    /// Contiguous runs of sampled first-axis values with ok rows within the threshold.
    pub ranges: Vec<(f64, f64)>,
    pub within: usize,
    pub of: usize,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SolverSummary {
    pub solver: SolverId,
    /// Rows by status.
    pub counts: BTreeMap<Status, usize>,
    /// The largest and smallest value shown (ok rows).
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub slopes: Vec<Slope>,
    pub regions: Vec<Region>,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    pub points: usize,
    /// Rows by status, every solver's (the reference's included).
    pub counts: BTreeMap<Status, usize>,
    /// Points in the eq. (25) domain.
    pub in_domain: usize,
    pub solvers: Vec<SolverSummary>,
}

/// The summary of a finished sweep; `rows` sorted by point and solver, every point complete.
pub fn summarize(sweep: &Sweep, rows: &[Entry]) -> Summary {
    let mut counts = BTreeMap::new();
    for s in Status::ALL {
        counts.insert(s, 0);
    }
    for r in rows {
        *counts.entry(r.status).or_insert(0) += 1;
    }
    let in_domain_count = rows
        .iter()
        .filter(|r| r.solver == SolverId::Reference && r.in_domain)
        .count();
    let solvers = sweep
        .solvers
        .iter()
        .map(|&id| solver_summary(sweep, rows, id))
        .collect();
    Summary {
        points: sweep.len(),
        counts,
        in_domain: in_domain_count,
        solvers,
    }
}

/// The rows of `solver` grouped into lines along the first axis: per combination of the other
/// axes (in point order), the rows ordered by the first axis.
pub fn lines<'r>(sweep: &Sweep, rows: &'r [Entry], solver: SolverId) -> Vec<(At, Vec<&'r Entry>)> {
    let mut lines: BTreeMap<Vec<usize>, Vec<&Entry>> = BTreeMap::new();
    for r in rows.iter().filter(|r| r.solver == solver) {
        let idx = sweep.indices(r.point());
        lines.entry(idx[1..].to_vec()).or_default().push(r);
    }
    lines
        .into_iter()
        .map(|(rest, mut line)| {
            line.sort_by_key(|r| sweep.indices(r.point())[0]);
            let at = sweep.axes[1..]
                .iter()
                .zip(&rest)
                .map(|(a, &i)| (a.name.clone(), a.coords[i]))
                .collect();
            (at, line)
        })
        .collect()
}

fn solver_summary(sweep: &Sweep, rows: &[Entry], id: SolverId) -> SolverSummary {
    let mine: Vec<&Entry> = rows.iter().filter(|r| r.solver == id).collect();
    let mut counts = BTreeMap::new();
    for s in Status::ALL {
        counts.insert(s, mine.iter().filter(|r| r.status == s).count());
    }
    let values: Vec<f64> = mine
        .iter()
        .filter_map(|r| r.value)
        .filter(|v| v.is_finite())
        .collect();
    let min = values.iter().copied().reduce(f64::min);
    let max = values.iter().copied().reduce(f64::max);
    let mut slopes = Vec::new();
    let mut regions = Vec::new();
    for (at, line) in lines(sweep, rows, id) {
        let pts: Vec<(f64, f64)> = line
            .iter()
            .filter_map(|r| r.value.map(|v| (coord(sweep, r.point(), 0), v)))
            .filter(|&(x, v)| x > 0.0 && v > 0.0 && v.is_finite())
            .collect();
        slopes.push(Slope {
            at: at.clone(),
            slope: fit(&pts),
            points: pts.len(),
            from: pts.first().map_or(f64::NAN, |p| p.0),
            to: pts.last().map_or(f64::NAN, |p| p.0),
        });
        for threshold in THRESHOLDS {
            let mut ranges: Vec<(f64, f64)> = Vec::new();
            let mut open = false;
            let mut within = 0;
            for r in &line {
                let ok = r.value.is_some_and(|v| v <= threshold);
                let x = coord(sweep, r.point(), 0);
                if ok {
                    within += 1;
                    match (open, ranges.last_mut()) {
                        (true, Some(last)) => last.1 = x,
                        _ => ranges.push((x, x)),
                    }
                }
                open = ok;
            }
            regions.push(Region {
                at: at.clone(),
                threshold,
                ranges,
                within,
                of: line.len(),
            });
        }
    }
    SolverSummary {
        solver: id,
        counts,
        min,
        max,
        slopes,
        regions,
    }
}

/// The least-squares slope of log10(v) against log10(x), with at least three points.
pub fn fit(points: &[(f64, f64)]) -> Option<f64> {
    if points.len() < 3 {
        return None;
    }
    let n = points.len() as f64;
    let xy: Vec<(f64, f64)> = points
        .iter()
        .map(|&(x, v)| (x.log10(), v.log10()))
        .collect();
    let mx = xy.iter().map(|p| p.0).sum::<f64>() / n;
    let my = xy.iter().map(|p| p.1).sum::<f64>() / n;
    let sxx: f64 = xy.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = xy.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}
