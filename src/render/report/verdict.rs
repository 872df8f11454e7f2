//! The verdict in plain words, generated from the numbers: which solvers agree with the exact
//! equations and to what error, how far each series is off, and how closely the paper's own
//! ODE agrees with its series while both differ from the physics. Every sentence carries its
//! number.

use crate::analysis::{Analysis, Compared};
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
        let (rel, q) = worst_relative(c);
        let word = if rel < AGREES {
            "agrees with the exact equations"
        } else if rel < DISAGREES {
            "approximates the exact equations"
        } else {
            "disagrees with the exact equations"
        };
        out.push(format!(
            "{} {word}: max error {} rad in theta and {} rad in phi ({} of the {q} amplitude {} rad).",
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
