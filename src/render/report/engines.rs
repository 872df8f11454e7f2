//! The report's section "Engines against each other": per pair of engines with the same string
//! model (`analysis::engines`), a table row and a verdict sentence, and on a fixed anchor each
//! engine's energy budget. The verdict is a pure function of the analysis' numbers
//! ([`judge`], [`pair_sentence`]); nothing here computes a metric.
//!
//! How a pair is judged, each engine's error against the reference and the pair's difference
//! taken as the worst over theta, phi and their rates relative to the reference's amplitude,
//! and classed by the verdict's thresholds (agrees below 1e-3, disagrees from 5e-2):
//! - the two agree with each other (difference below 1e-3) and both with the model: the model
//!   holds; both not with the model: physics the model leaves out, not one engine's defect;
//!   one does and one nearly does: they sit on either side of a threshold, within their
//!   agreement with each other, and neither is blamed;
//! - they do not agree with each other and one is a class further from the model than the
//!   other (one crosses a threshold the other stays below): that one is out of line, a
//!   defect of its engine's string, not of the model, unless it is an f32-class engine whose
//!   convergence study finds no convergence (its precision floor: not a defect), or an
//!   f32-class engine without a study (out of line, but floor and defect cannot be told apart);
//! - they do not agree and are in the same class: neither is singled out.
//!
//! On a fixed anchor the out-of-line engine's energy budget is quoted, with every other engine
//! that keeps its energy (within 1e-3 of the oscillation energy) as a witness; a rigid string
//! and a rope witness for each other only where the model's rope never goes slack.

use crate::analysis::engines::{EnginePair, EngineRun, Engines};
use crate::analysis::verdict::AGREES;
use crate::analysis::{Class, ErrorMetrics, Finding};
use crate::render::sig;
use crate::render::table::{Cell, Table};
use crate::spec::{Precision, Quantity, SolverId, StringModel};

/// An engine keeps its energy when its residual stays within this fraction of the oscillation
/// energy E(0) - E_rest: the agreement threshold, applied to energy.
pub const ENERGY_KEPT: f64 = AGREES;

/// The section's opening paragraph.
pub const INTRO: &str = "Every pair of engine solvers from different engines that model the string the same way, \
    sample by sample: max |a - b| in theta and phi (rad), beside each one's max-abs error \
    against the reference. The sentences judge the worst of theta, phi, theta' and phi', over \
    the reference's amplitude of that quantity, by the verdict's thresholds: two engines agree \
    with each other, or with the model, below 1e-3; one that is a threshold further from the \
    model than its partner while the two do not agree is out of line. Two ids of one engine are \
    never paired: they share its defects.";

/// The energy table's note.
pub const ENERGY: &str = "The anchor is fixed, so the energy is an invariant of the physics and each engine's energy \
    residual E(t) - E(0) is its energy error. Relative: over the oscillation energy E(0) - \
    E_rest, E_rest being the potential energy of the body hanging at rest under the anchor; \
    an engine keeps its energy below 1e-3 of it.";

/// How one pair is judged (see the module's documentation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Judgement {
    /// They agree with each other and with the model.
    ModelHolds,
    /// They agree with each other and neither agrees with the model.
    PhysicsLeftOut,
    /// They agree with each other, on either side of a threshold against the model.
    WithinEachOther,
    /// `out` is a class further from the model than its partner, and the two do not agree;
    /// `defect` is false for an f32-class engine without a convergence study and for an f64
    /// one whose study does not converge (a flaw, or a step far too coarse).
    OutOfLine { out: SolverId, defect: bool },
    /// `out` is further from the model, but it is f32-class and does not converge as dt
    /// falls: its precision floor.
    Floor { out: SolverId },
    /// `out` is further from the model, but its convergence study finds it converging to the
    /// exact equations at `order`: its step's discretisation error, not a defect.
    Discretisation { out: SolverId, order: f64 },
    /// They do not agree with each other, and are in the same class against the model.
    NeitherSingledOut,
}

/// The worst relative error over the four quantities and which it was (NaN, unjudgeable,
/// counts as the worst, as in the verdict).
pub fn worst(e: &ErrorMetrics) -> (f64, Quantity) {
    Quantity::ALL
        .iter()
        .map(|&q| (e.get(q).relative, q))
        .fold((0.0, Quantity::Theta), |a, b| {
            if b.0 > a.0 || b.0.is_nan() { b } else { a }
        })
}

/// The rank of a relative error's class: 0 agrees, 1 approximates, 2 disagrees.
fn rank(rel: f64) -> u8 {
    match Class::of(rel) {
        Class::Agrees => 0,
        Class::Approximates => 1,
        Class::Disagrees => 2,
    }
}

/// The two engine runs of `pair`.
fn sides<'a>(e: &'a Engines, pair: &EnginePair) -> (&'a EngineRun, &'a EngineRun) {
    let find = |id| {
        e.find(id)
            .expect("a pair's solvers are among the engine runs")
    };
    (find(pair.a), find(pair.b))
}

/// The judgement of `pair`.
pub fn judge(e: &Engines, pair: &EnginePair) -> Judgement {
    let (a, b) = sides(e, pair);
    let (ra, rb) = (rank(worst(&a.error).0), rank(worst(&b.error).0));
    let together = rank(worst(&pair.difference).0) == 0;
    if together {
        return match (ra, rb) {
            (0, 0) => Judgement::ModelHolds,
            _ if ra > 0 && rb > 0 => Judgement::PhysicsLeftOut,
            _ => Judgement::WithinEachOther,
        };
    }
    if ra == rb {
        return Judgement::NeitherSingledOut;
    }
    let out = if ra > rb { a } else { b };
    match (out.model.precision, out.finding) {
        (_, Some(Finding::ToExact { order })) => Judgement::Discretisation { out: out.id, order },
        (Precision::F32, Some(Finding::NoConvergence)) => Judgement::Floor { out: out.id },
        (Precision::F32, None) | (Precision::F64, Some(Finding::NoConvergence)) => {
            Judgement::OutOfLine {
                out: out.id,
                defect: false,
            }
        }
        _ => Judgement::OutOfLine {
            out: out.id,
            defect: true,
        },
    }
}

/// The verdict's sentence on `pair`, with its numbers.
pub fn pair_sentence(e: &Engines, pair: &EnginePair) -> String {
    let (a, b) = sides(e, pair);
    let string = pair.string;
    let (rd, qd) = worst(&pair.difference);
    let diff = format!("they differ by {} in {qd}", sig(rd));
    let off = |r: &EngineRun| {
        let (rel, q) = worst(&r.error);
        format!("{} is {} off the model in {q}", r.id, sig(rel))
    };
    let errs = format!("{}, {}", off(a), off(b));
    // An engine further from the model than its partner for a reason that is neither its
    // string's fault nor the model's.
    let further = |out: SolverId, reason: &str| {
        let (x, p) = if out == a.id { (a, b) } else { (b, a) };
        format!(
            "{} is further from the model than {} ({}, {}; {diff}), but {reason}; neither {}'s \
             {} nor the model is at fault.",
            x.id,
            p.id,
            off(x),
            off(p),
            x.model.engine,
            part(string)
        )
    };
    match judge(e, pair) {
        Judgement::ModelHolds => format!(
            "{} and {} ({string}) agree with each other ({diff}) and with the model ({errs}): \
             the model holds.",
            a.id, b.id
        ),
        Judgement::PhysicsLeftOut => format!(
            "{} and {} ({string}) agree with each other ({diff}) and not with the model \
             ({errs}): physics the model leaves out{}, not one engine's defect.",
            a.id,
            b.id,
            slack(e, a, b)
        ),
        Judgement::WithinEachOther => format!(
            "{} and {} ({string}) agree with each other ({diff}); against the model they fall \
             on either side of a threshold ({errs}), within their agreement with each other: \
             neither is out of line.",
            a.id, b.id
        ),
        Judgement::NeitherSingledOut => format!(
            "{} and {} ({string}) do not agree with each other ({diff}), and neither is a \
             class closer to the model ({errs}; both {}): neither is singled out.",
            a.id,
            b.id,
            class_words(worst(&a.error).0)
        ),
        Judgement::OutOfLine { out, defect } => {
            let (x, p) = if out == a.id { (a, b) } else { (b, a) };
            let engine = x.model.engine;
            let tail = if defect {
                format!("a defect of {engine}'s {}, not of the model", part(string))
            } else if x.model.precision == Precision::F64 {
                // Its levels do not converge either: a flaw, or a step so coarse for this run
                // that even dt/4 leaves the error saturated (MuJoCo's Euler on fixed-anchor
                // loses 0.164, 0.0245, 0.00255 J at dt 1e-3, 1e-4, 1e-5 s: first order).
                format!(
                    "its levels do not converge over the convergence study either, so this \
                     report cannot tell a flaw of {engine}'s {} from a step too coarse for this \
                     run; the model is not at fault, since {}, with the same string model, is \
                     closer to it",
                    part(string),
                    p.id
                )
            } else {
                format!(
                    "{} is f32-class and no convergence study ran, so this report cannot tell \
                     whether this is its precision floor or a flaw of {engine}'s {}; the model \
                     is not at fault, since {}, with the same string model, is closer to it",
                    x.id,
                    part(string),
                    p.id
                )
            };
            format!(
                "{} is out of line: {} where {}, and {diff}{}: {tail}.",
                x.id,
                off(x),
                short(p),
                energy(e, x, p)
            )
        }
        Judgement::Discretisation { out, order } => further(
            out,
            &format!(
                "it converges to the exact equations at order {order:.2} as dt falls: its \
                 step's discretisation error, which a smaller dt closes"
            ),
        ),
        Judgement::Floor { out } => further(
            out,
            "its levels do not converge as dt falls: the precision floor of an f32-class \
             engine (or chaos amplifying its rounding)",
        ),
    }
}

/// The section's sentences: one per pair, or one line saying why there is none.
pub fn sentences(e: &Engines) -> Vec<String> {
    if e.pairs.is_empty() {
        let ids: Vec<&str> = e.solvers.iter().map(|r| r.id.as_str()).collect();
        return vec![format!(
            "No two engines with the same string model ran here (only {}), so no engine is \
             set against another; box2d-distance, box2d-rope, mujoco-rk4 and mujoco-euler are \
             the partners of rapier's distance, rope and multibody.",
            ids.join(", ")
        )];
    }
    e.pairs.iter().map(|p| pair_sentence(e, p)).collect()
}

/// The pairs' table, or `None` when there is no pair.
pub fn table(e: &Engines) -> Option<Table> {
    let mut t = Table::new(&[
        "a / b",
        "string",
        "|a - b| theta (rad)",
        "|a - b| phi (rad)",
        "a: theta error (rad)",
        "a: phi error (rad)",
        "b: theta error (rad)",
        "b: phi error (rad)",
    ]);
    for pair in &e.pairs {
        let (a, b) = sides(e, pair);
        let max = |m: &ErrorMetrics, q| Cell::from(sig(m.get(q).max_abs));
        t.row(vec![
            format!("{} / {}", a.id, b.id).into(),
            pair.string.to_string().into(),
            max(&pair.difference, Quantity::Theta),
            max(&pair.difference, Quantity::Phi),
            max(&a.error, Quantity::Theta),
            max(&a.error, Quantity::Phi),
            max(&b.error, Quantity::Theta),
            max(&b.error, Quantity::Phi),
        ]);
    }
    (!t.rows.is_empty()).then_some(t)
}

/// Each engine's energy budget, on a fixed anchor only (`None` on a moving one, where the
/// residual also holds the work estimate's error, or when no engine reports one).
pub fn energy_table(e: &Engines) -> Option<Table> {
    if !e.anchor_fixed {
        return None;
    }
    let mut t = Table::new(&[
        "engine",
        "string",
        "final E - E0 (J)",
        "final, relative",
        "max |E - E0|, relative",
    ]);
    for r in &e.solvers {
        let Some(en) = r.energy else { continue };
        t.row(vec![
            r.id.as_str().into(),
            r.model.string.to_string().into(),
            sig(en.final_j).into(),
            sig(en.final_relative).into(),
            sig(en.max_relative).into(),
        ]);
    }
    (!t.rows.is_empty()).then_some(t)
}

/// "p is r in q", for the partner beside the out-of-line engine.
fn short(p: &EngineRun) -> String {
    let (rel, q) = worst(&p.error);
    format!("{} is {} in {q}", p.id, sig(rel))
}

/// What the engine models the string with, in words.
fn part(s: StringModel) -> &'static str {
    match s {
        StringModel::Distance => "distance joint",
        StringModel::Rope => "rope",
        StringModel::Multibody => "multibody",
    }
}

/// A class's words, plural, for "both ...".
fn class_words(rel: f64) -> &'static str {
    match Class::of(rel) {
        Class::Agrees => "agree with the model",
        Class::Approximates => "approximate it",
        Class::Disagrees => "disagree with it",
    }
}

/// Where the string goes slack, when it does: the model's first negative tension, or the
/// engines' ropes carrying no force.
fn slack(e: &Engines, a: &EngineRun, b: &EngineRun) -> String {
    if let Some(t) = e.model_slack_s {
        return format!(
            " (the model's string tension turns negative at t = {} s, where a real rope goes \
             slack)",
            sig(t)
        );
    }
    let slack: Vec<String> = [a, b]
        .iter()
        .filter_map(|r| {
            let f = r.slack_fraction.filter(|f| *f > 0.0)?;
            Some(format!(
                "{}'s rope is slack at {} of the samples",
                r.id,
                sig(f)
            ))
        })
        .collect();
    if slack.is_empty() {
        String::new()
    } else {
        format!(" ({})", slack.join(", "))
    }
}

/// The out-of-line engine `x`'s energy budget and its witnesses, on a fixed anchor only.
fn energy(e: &Engines, x: &EngineRun, partner: &EngineRun) -> String {
    let Some(en) = x.energy.filter(|_| e.anchor_fixed) else {
        return String::new();
    };
    if en.max_relative < ENERGY_KEPT {
        return format!(
            "; {} keeps its energy to {} of its oscillation energy on this fixed anchor, so \
             its error is not an energy loss",
            x.id,
            sig(en.max_relative)
        );
    }
    let verb = if en.final_relative < 0.0 {
        "loses"
    } else {
        "gains"
    };
    let most = if sig(en.max_relative) == sig(en.final_relative.abs()) {
        String::new()
    } else {
        format!(" (at most {} on the way)", sig(en.max_relative))
    };
    // The partner first, then every other engine that keeps its energy. A rope and a rigid
    // string (distance, multibody) are the same physics only where the model's rope never
    // goes slack: only there does one witness for the other.
    let witnesses: Vec<(SolverId, f64)> = std::iter::once(partner)
        .chain(
            e.solvers
                .iter()
                .filter(|r| r.id != x.id && r.id != partner.id),
        )
        .filter(|r| {
            let rope = |s: StringModel| s == StringModel::Rope;
            rope(x.model.string) == rope(r.model.string) || e.reference_taut
        })
        .filter_map(|r| {
            let m = r.energy?.max_relative;
            (m < ENERGY_KEPT).then_some((r.id, m))
        })
        .collect();
    let kept = match witnesses.as_slice() {
        [] => String::new(),
        [(w, m)] => format!(", where {w} keeps its energy to {}", sig(*m)),
        many => format!(
            ", where {} keep theirs to {}",
            list(many.iter().map(|(w, _)| w.to_string())),
            list(many.iter().map(|(_, m)| sig(*m)))
        ),
    };
    format!(
        "; {} {verb} {} of its oscillation energy over {} s on this fixed anchor{most}{kept}",
        x.id,
        sig(en.final_relative.abs()),
        sig(e.duration_s)
    )
}

/// "a, b and c".
fn list(items: impl Iterator<Item = String>) -> String {
    let v: Vec<String> = items.collect();
    match v.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} and {last}", rest.join(", ")),
        _ => v.join(""),
    }
}
