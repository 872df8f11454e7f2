//! The verdict in plain words, generated from the numbers: which solvers agree with the exact
//! equations and to what error, how far each series is off, and how closely the paper's own
//! ODE agrees with its series while both differ from the physics. Every sentence carries its
//! number.

use super::sig;
use crate::compare::{self, QUANTITIES};
use crate::run::{Outcome, SolverRun};

/// Relative (to the response amplitude) max error below which a solver "agrees".
pub const AGREES: f64 = 1e-3;
/// Relative max error above which a solver "disagrees" (between: "approximates").
pub const DISAGREES: f64 = 5e-2;

/// The reference's max |quantity| over the run: the response amplitude.
pub fn amplitude(outcome: &Outcome, q: usize) -> f64 {
    compare::amplitude(&outcome.runs[0].trajectory, q)
}

/// The larger of the theta and phi errors relative to their amplitudes, and which it was.
fn worst_relative(outcome: &Outcome, r: &SolverRun) -> (f64, usize) {
    let e = r.error.expect("not the reference");
    (0..2)
        .map(|q| {
            (
                e.0[q].max_abs / amplitude(outcome, q).max(f64::MIN_POSITIVE),
                q,
            )
        })
        .fold((0.0, 0), |a, b| if b.0 > a.0 { b } else { a })
}

fn max_difference(a: &SolverRun, b: &SolverRun, q: usize) -> f64 {
    a.trajectory
        .states
        .iter()
        .zip(&b.trajectory.states)
        .fold(0.0_f64, |m, (x, y)| m.max((x[q] - y[q]).abs()))
}

/// The verdict's sentences.
pub fn sentences(outcome: &Outcome) -> Vec<String> {
    let mut out = Vec::new();
    for r in &outcome.runs[1..] {
        let e = r.error.expect("not the reference");
        let (rel, q) = worst_relative(outcome, r);
        let word = if rel < AGREES {
            "agrees with the exact equations"
        } else if rel < DISAGREES {
            "approximates the exact equations"
        } else {
            "disagrees with the exact equations"
        };
        out.push(format!(
            "{} {word}: max error {} rad in theta and {} rad in phi ({} of the {} amplitude {} rad).",
            r.spec.id(),
            sig(e.0[0].max_abs),
            sig(e.0[1].max_abs),
            sig(rel),
            QUANTITIES[q],
            sig(amplitude(outcome, q))
        ));
    }
    let find = |id: &str| outcome.runs.iter().find(|r| r.spec.id() == id);
    if let (Some(ode), Some(series)) = (find("paper-ode"), find("series-printed")) {
        let (d0, d1) = (
            max_difference(ode, series, 0),
            max_difference(ode, series, 1),
        );
        let (e0, e1) = (
            ode.error.unwrap().0[0].max_abs,
            series.error.unwrap().0[0].max_abs,
        );
        out.push(format!(
            "The paper's own ODE and its printed series differ by {} rad in theta and {} rad in \
             phi, while they are {} and {} rad from the physics in theta: the paper compared its \
             series with its own equations, which is why it saw agreement.",
            sig(d0),
            sig(d1),
            sig(e0),
            sig(e1)
        ));
    }
    if outcome.prepared.orbit.is_none()
        && outcome
            .runs
            .iter()
            .any(|r| r.spec.id().starts_with("series-"))
    {
        out.push(
            "The numerical solvers did not start on the periodic orbit, so the series (which \
             describe the periodic response only) also miss the free oscillation."
                .to_string(),
        );
    }
    out
}
