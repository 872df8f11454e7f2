//! The verdict in plain words, generated from the numbers: which solvers agree with the exact
//! equations and to what error, how far each series is off, and how closely the paper's own
//! ODE agrees with its series while both differ from the physics. Every sentence carries its
//! number.

use crate::analysis::{Analysis, Class, Compared, Convergence, Finding};
use crate::render::sig;
use crate::render::tables::formula_text;
use crate::spec::{Interpolation, Quantity, SolverId, SolverSpec};

/// The thresholds, as the report states them.
pub const THRESHOLDS: &str = "A solver agrees with the exact equations when its max-abs error in every one of theta, \
    phi, theta' and phi' is below 1e-3 of the reference's amplitude of that quantity, \
    approximates them below 5e-2, and disagrees above; the sentence names the quantity that \
    decided.";

/// The verdict's words for a worst relative error `rel`.
pub fn word(rel: f64) -> &'static str {
    match Class::of(rel) {
        Class::Agrees => "agrees with the exact equations",
        Class::Approximates => "approximates the exact equations",
        Class::Disagrees => "disagrees with the exact equations",
    }
}

/// The largest error relative to its amplitude over all four quantities, and which it was:
/// rates are judged as well as angles.
pub fn worst_relative(c: &Compared) -> (f64, Quantity) {
    Quantity::ALL
        .iter()
        .map(|&q| (c.error.get(q).relative, q))
        .fold((0.0, Quantity::Theta), |a, b| {
            if b.0 > a.0 || b.0.is_nan() { b } else { a }
        })
}

/// The verdict's sentences.
pub fn sentences(a: &Analysis) -> Vec<String> {
    let mut out: Vec<String> = a
        .failed
        .iter()
        .map(|f| {
            format!(
                "{} FAILED: it stopped at t = {} s: {}. Its results are not in this report; \
                 every other solver's are.",
                f.solver, f.t_s, f.message
            )
        })
        .collect();
    for c in &a.compared {
        let convergence = c
            .convergence
            .as_ref()
            .map(|s| format!(" {}", convergence_sentence(c.run.id(), s)))
            .unwrap_or_default();
        let (rel, q) = worst_relative(c);
        out.push(format!(
            "{} {}: max error {} rad in theta and {} rad in phi; worst relative to its amplitude \
             is {q}, {} of {} {}.{convergence}{}",
            c.run.id(),
            word(rel),
            sig(c.error.get(Quantity::Theta).max_abs),
            sig(c.error.get(Quantity::Phi).max_abs),
            sig(rel),
            sig(a.amplitudes[q.index()]),
            q.unit(),
            user_sentence(c),
        ));
    }
    if let (Some(d), Some(ode), Some(series)) = (
        a.paper_ode_vs_printed,
        a.find(SolverId::PaperOde),
        a.find(SolverId::SeriesPrinted),
    ) {
        let angles = Quantity::ANGLES.map(|q| {
            (
                q,
                d.get(q).max_abs,
                ode.error.get(q).max_abs,
                series.error.get(q).max_abs,
            )
        });
        out.push(paper_pair_sentence(&angles));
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

/// What a user's solver is, said after its verdict: a formula's expressions, an imported
/// file's name, hash and interpolation with its estimated error. Empty for the others.
pub fn user_sentence(c: &Compared) -> String {
    match &c.run.spec {
        SolverSpec::Formula(f) => format!(
            " Its formula{}: {}.",
            f.description
                .as_ref()
                .map(|d| format!(" ({d})"))
                .unwrap_or_default(),
            formula_text(f)
        ),
        SolverSpec::Imported(i) => {
            let how = match i.interpolation {
                Interpolation::Exact => {
                    "its times include every sample time, so its values are used as they are"
                        .to_string()
                }
                m => format!(
                    "it was put on the sample grid by interpolation ({}), whose error is \
                     estimated at {} rad in theta, {} rad in phi, {} rad/s in theta' and {} \
                     rad/s in phi': {}",
                    m.describe(),
                    sig(i.estimate[0]),
                    sig(i.estimate[1]),
                    sig(i.estimate[2]),
                    sig(i.estimate[3]),
                    lowercase_first(i.estimate_method.trim_end_matches('.'))
                ),
            };
            let within: Vec<String> = Quantity::ALL
                .iter()
                .filter(|q| c.error.get(**q).max_abs <= i.estimate[q.index()])
                .map(|q| q.to_string())
                .collect();
            let judged = if within.is_empty() {
                String::new()
            } else {
                format!(
                    " In {} its difference from the reference is within that estimate, so the \
                     comparison there measures the sampling of the file as much as the result \
                     in it.",
                    within.join(", ")
                )
            };
            format!(
                " It was read from {} (SHA-256 {}, {} rows); {how}.{judged}",
                i.file, i.sha256, i.rows
            )
        }
        _ => String::new(),
    }
}

fn lowercase_first(s: &str) -> String {
    let mut c = s.chars();
    match c.next() {
        Some(f) => f.to_lowercase().chain(c).collect(),
        None => String::new(),
    }
}

/// How the paper's own ODE and its printed series compare with each other and with the
/// physics, per angle: (quantity, |ode - series|, ode's error, series' error), all max-abs.
/// The sentence claims they are closer to each other than to the physics only for the angles
/// where that holds (in both errors), and draws the conclusion only when it holds for both.
pub fn paper_pair_sentence(angles: &[(Quantity, f64, f64, f64)]) -> String {
    let part = |&(q, d, ode, series): &(Quantity, f64, f64, f64)| {
        format!(
            "in {q} they differ by {} rad from each other and are {} (ODE) and {} (series) rad \
             from the physics",
            sig(d),
            sig(ode),
            sig(series)
        )
    };
    let closer: Vec<Quantity> = angles
        .iter()
        .filter(|(_, d, ode, series)| d < ode && d < series)
        .map(|a| a.0)
        .collect();
    let parts = angles.iter().map(part).collect::<Vec<_>>().join("; ");
    if closer.len() == angles.len() {
        format!(
            "The paper's own ODE and its printed series are closer to each other than to the \
             physics: {parts}. The paper compared its series with its own equations, which is \
             why it saw agreement."
        )
    } else if closer.is_empty() {
        format!(
            "The paper's own ODE and its printed series are no closer to each other than to the \
             physics: {parts}."
        )
    } else {
        let names: Vec<String> = closer.iter().map(|q| q.to_string()).collect();
        format!(
            "The paper's own ODE and its printed series are closer to each other than to the \
             physics in {} only: {parts}.",
            names.join(" and ")
        )
    }
}

/// Why a solver's levels stop converging: an f32-class engine's precision floor, said with
/// its cause, or for any other solver the two possibilities.
fn floor(id: SolverId) -> &'static str {
    use crate::spec::{EngineName, Precision};
    match id.engine_model() {
        Some(m) if m.precision == Precision::F32 && m.engine == EngineName::Box2d => {
            "its precision floor: Box2D keeps velocities, rotations, joint arms and impulses in \
             single precision (only world positions are double), so its error stops at the \
             rounding of those, about 1e-7 relative, however small dt"
        }
        Some(m) if m.precision == Precision::F32 => {
            "its precision floor: this rapier2d build computes in single precision, whose \
             rounding (about 1e-7 relative) stops the error falling however small dt"
        }
        _ => "a precision floor or chaos",
    }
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
             shrink ({}), {} ({span}).",
            c.differences
                .iter()
                .map(|d| sig(*d))
                .collect::<Vec<_>>()
                .join(", "),
            floor(id)
        ),
    }
}

/// The paper's errata (`docs/series.md`) with their effect measured in this run, for a
/// scenario that runs the paper's ODE or its printed series; empty otherwise.
pub fn errata(a: &Analysis) -> Vec<String> {
    let err = |id: SolverId, q: Quantity| a.find(id).map(|c| c.error.get(q).max_abs);
    let mut out = Vec::new();
    if let Some(theta) = err(SolverId::SeriesPrinted, Quantity::Theta) {
        let phi = err(SolverId::SeriesPrinted, Quantity::Phi).unwrap_or(f64::NAN);
        out.push(format!(
            "The expansion parameter is inverted: eq. (8) scales the angles by eps^-1 = l/h and \
             eqs. (9)-(10) by its inverse; read as stated, the printed series (23)/(22) is off by \
             O(1). Here series-printed is {} rad off in theta ({} of its amplitude) and {} rad \
             in phi, against a phi amplitude of {} rad: its Phi is too small by about eps^2.",
            sig(theta),
            sig(theta / a.amplitudes[0]),
            sig(phi),
            sig(a.amplitudes[1])
        ));
    }
    if let Some(ode) = err(SolverId::PaperOde, Quantity::Theta) {
        let fixed = err(SolverId::PaperOdeConsistent, Quantity::Theta)
            .map(|e| {
                format!(
                    "; with them fixed (paper-ode-consistent) it is {} rad off",
                    sig(e)
                )
            })
            .unwrap_or_default();
        out.push(format!(
            "Eqs. (13)-(14) carry typos (theta'' for phi'' in (13), the gravity cubics dropped, \
             the sigma Phi cos tau term at the wrong order). The paper's ODE as printed \
             (paper-ode) is {} rad off in theta{fixed}.",
            sig(ode)
        ));
    }
    if let (Some(printed), Some(corrected)) = (
        err(SolverId::SeriesPrinted, Quantity::Theta),
        err(SolverId::SeriesCorrected, Quantity::Theta),
    ) {
        out.push(format!(
            "Eqs. (19), (21) and (23) flip signs, write cos for sin and misplace denominators; \
             the same method done right (series-corrected) is {} rad off in theta against \
             series-printed's {}. It is the small-mu expansion of the valid solution, so its \
             error is set by mu = {}.",
            sig(corrected),
            sig(printed),
            sig(a.scenario.groups.mu)
        ));
    }
    if !out.is_empty() {
        out.push(
            "Omega^2 is printed without its 1/w^2 (a units error; solidpend uses the \
             dimensionless form). The full list, with the corrected formulas, is in \
             docs/series.md."
                .to_string(),
        );
    }
    out
}
