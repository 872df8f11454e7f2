//! The verdict in plain words, generated from the numbers: which solvers agree with the exact
//! equations and to what error, how far each series is off, and how closely the paper's own
//! ODE agrees with its series while both differ from the physics. Every sentence carries its
//! number.

use crate::analysis::{Analysis, Compared, Convergence, Finding};
use crate::render::sig;
use crate::spec::{Quantity, SolverId};

/// Relative (to the response amplitude) max error below which a solver "agrees".
pub const AGREES: f64 = 1e-3;
/// Relative max error above which a solver "disagrees" (between: "approximates").
pub const DISAGREES: f64 = 5e-2;

/// The larger of the theta and phi errors relative to their amplitudes, and which it was.
fn worst_relative(c: &Compared) -> (f64, Quantity) {
    Quantity::ANGLES
        .iter()
        .map(|&q| (c.error.get(q).relative, q))
        .fold((0.0, Quantity::Theta), |a, b| if b.0 > a.0 { b } else { a })
}

/// The verdict's sentences.
pub fn sentences(a: &Analysis) -> Vec<String> {
    let mut out = Vec::new();
    for c in &a.compared {
        let convergence = c
            .convergence
            .as_ref()
            .map(|s| format!(" {}", convergence_sentence(c.run.id(), s)))
            .unwrap_or_default();
        let (rel, q) = worst_relative(c);
        let word = if rel < AGREES {
            "agrees with the exact equations"
        } else if rel < DISAGREES {
            "approximates the exact equations"
        } else {
            "disagrees with the exact equations"
        };
        out.push(format!(
            "{} {word}: max error {} rad in theta and {} rad in phi ({} of the {q} amplitude {} rad).{convergence}",
            c.run.id(),
            sig(c.error.get(Quantity::Theta).max_abs),
            sig(c.error.get(Quantity::Phi).max_abs),
            sig(rel),
            sig(a.amplitudes[q.index()])
        ));
    }
    if let (Some(d), Some(ode), Some(series)) = (
        a.paper_ode_vs_printed,
        a.find(SolverId::PaperOde),
        a.find(SolverId::SeriesPrinted),
    ) {
        out.push(format!(
            "The paper's own ODE and its printed series differ by {} rad in theta and {} rad in \
             phi, while they are {} and {} rad from the physics in theta: the paper compared its \
             series with its own equations, which is why it saw agreement.",
            sig(d.get(Quantity::Theta).max_abs),
            sig(d.get(Quantity::Phi).max_abs),
            sig(ode.error.get(Quantity::Theta).max_abs),
            sig(series.error.get(Quantity::Theta).max_abs)
        ));
    }
    if a.orbit.is_none()
        && a.compared
            .iter()
            .any(|c| matches!(c.run.spec, crate::spec::SolverSpec::Series(_)))
    {
        out.push(
            "The numerical solvers did not start on the periodic orbit, so the series (which \
             describe the periodic response only) also miss the free oscillation."
                .to_string(),
        );
    }
    out
}

/// What a convergence study found, in one sentence with its numbers.
pub fn convergence_sentence(id: SolverId, c: &Convergence) -> String {
    let (first, last) = (&c.levels[0], &c.levels[c.levels.len() - 1]);
    let span = format!(
        "dt {} to {} s: error {} to {} rad",
        sig(first.dt_s),
        sig(last.dt_s),
        sig(first.error),
        sig(last.error)
    );
    let extrapolated = c
        .extrapolated
        .as_ref()
        .map(|e| format!("; extrapolated at order {}: {} rad", e.order, sig(e.error)))
        .unwrap_or_default();
    match c.finding {
        Finding::ToExact { order } => format!(
            "{id} converges to the exact equations at order {:.2} ({span}{extrapolated}).",
            order
        ),
        Finding::ToSomethingElse { order: Some(order) } => format!(
            "{id} converges at order {order:.2}, but to something else: the extrapolation does \
             not remove its error ({span}{extrapolated})."
        ),
        Finding::ToSomethingElse { order: None } => format!(
            "{id} converges to something else: its levels agree with each other to {} rad, \
             far closer than to the exact equations ({span}{extrapolated}).",
            sig(c.differences.last().copied().unwrap_or(f64::NAN))
        ),
        Finding::WithinResolution => format!(
            "{id} agrees with the exact equations at every level to within what the reference \
             resolves, {} rad ({span}{extrapolated}).",
            sig(c.resolution)
        ),
        Finding::PreAsymptotic => format!(
            "{id} is not yet in its asymptotic range: its observed order still rises ({}); \
             refine dt further before judging ({span}{extrapolated}).",
            c.levels
                .iter()
                .filter_map(|l| l.order)
                .map(|o| format!("{o:.2}"))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        Finding::NoConvergence => format!(
            "{id} does not converge as dt falls: the differences between its levels do not \
             shrink ({}), a precision floor or chaos ({span}).",
            c.differences
                .iter()
                .map(|d| sig(*d))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}
