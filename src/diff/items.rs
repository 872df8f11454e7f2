//! The values a document states, flattened into [`Item`]s keyed by subject and measure, and
//! two sides' items joined into classed [`Entry`]s. What is compared, per document:
//!
//! - a scenario's report: per solver its verdict word, every error metric (max-abs, RMS,
//!   relative) per quantity, its convergence study (finding, orders, each level's error, the
//!   extrapolated errors), its diagnostics' summaries (tension, energy residual, drift, slack),
//!   whether it ran or failed; each check's outcome; the warnings raised; the engines' energy
//!   budgets and pairwise differences; the reference's amplitudes and the periodic orbit;
//! - a sweep: per point and solver, the row's status and metrics;
//! - a claims ledger: per claim and world, the verdict and the measured values.

use std::collections::HashMap;

use serde::Serialize;
use serde_json::Value;

use super::load::{Doc, DocKind};
use super::{Class, Entry};
use crate::analysis::Class as Verdict;
use crate::analysis::convergence::ROUND_OFF;

/// One stated value.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Val {
    Num(f64),
    Word(String),
    /// JSON null: not measured there (no slack, no study, a NaN).
    Null,
}

impl std::fmt::Display for Val {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Val::Num(v) => write!(f, "{}", crate::diff::sig(*v)),
            Val::Word(w) => f.write_str(w),
            Val::Null => f.write_str("none"),
        }
    }
}

/// Which way a value is better.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Better {
    /// An error, a residual, a drift.
    Lower,
    /// A physical value, an order, a claim's verdict: no better direction.
    Neither,
    /// Words ranked best first; a word not in the list, or two of one rank, only changes.
    Ranked(&'static [&'static [&'static str]]),
}

/// The verdict's words, best first.
const VERDICTS: &[&[&str]] = &[&["agrees"], &["approximates"], &["disagrees"]];
/// A check passes, or does not (failing, undefined, unable to fail, not run).
const CHECKS: &[&[&str]] = &[&["pass"], &["fail", "undefined", "cannot-fail", "not-run"]];
/// A solver ran, or failed.
const RUNS: &[&[&str]] = &[&["ran"], &["failed"]];
/// A sweep row's status: ok, or failed (refused is neither: the series does not exist there).
const STATUSES: &[&[&str]] = &[&["ok"], &["failed"]];

/// One value a document states.
#[derive(Clone, Debug)]
pub struct Item {
    pub subject: String,
    pub what: String,
    pub unit: &'static str,
    pub val: Val,
    pub better: Better,
    /// At or below this the value is the reference's noise.
    pub resolution: Option<f64>,
    /// What pairs it with the other side's, when not its subject and measure: a sweep row's
    /// exact coordinates (its label rounds them and numbers the point).
    pub key: Option<String>,
}

fn num(v: Option<&Value>) -> Val {
    match v {
        Some(Value::Number(n)) => n.as_f64().map_or(Val::Null, Val::Num),
        Some(Value::String(s)) => Val::Word(s.clone()),
        Some(Value::Bool(b)) => Val::Word(b.to_string()),
        _ => Val::Null,
    }
}

const QUANTITIES: [(&str, &str, &str); 4] = [
    ("theta", "theta", "rad"),
    ("phi", "phi", "rad"),
    ("theta_dot", "theta'", "rad/s"),
    ("phi_dot", "phi'", "rad/s"),
];
const METRICS: [(&str, &str); 3] = [
    ("max_abs", "max-abs"),
    ("rms", "rms"),
    ("relative", "relative"),
];

/// Everything a document states.
pub fn items(doc: &Doc) -> Vec<Item> {
    match doc.kind {
        DocKind::Scenario => scenario(&doc.data),
        DocKind::Sweep => sweep(doc),
        DocKind::Claims => claims(&doc.data),
    }
}

struct Out(Vec<Item>);

impl Out {
    fn push(
        &mut self,
        subject: &str,
        what: impl Into<String>,
        unit: &'static str,
        val: Val,
        better: Better,
        resolution: Option<f64>,
    ) {
        self.0.push(Item {
            subject: subject.to_string(),
            what: what.into(),
            unit,
            val,
            better,
            resolution,
            key: None,
        });
    }

    /// `what`, or `what #n` when `subject` already has n - 1 items of that measure.
    fn occurrence(&self, subject: &str, what: &str) -> String {
        let n = self
            .0
            .iter()
            .filter(|i| {
                i.subject == subject
                    && (i.what == what
                        || i.what
                            .strip_prefix(what)
                            .is_some_and(|r| r.starts_with(" #")))
            })
            .count();
        if n == 0 {
            what.to_string()
        } else {
            format!("{what} #{}", n + 1)
        }
    }

    /// Pairs the last item pushed by `key`.
    fn keyed(&mut self, key: String) {
        if let Some(last) = self.0.last_mut() {
            last.key = Some(key);
        }
    }
}

fn scenario(s: &Value) -> Vec<Item> {
    let mut out = Out(Vec::new());
    let amp = |q: &str| {
        s.pointer(&format!("/amplitudes/{q}"))
            .and_then(Value::as_f64)
            .unwrap_or(0.0)
    };
    let solvers: &[Value] = s
        .get("solvers")
        .and_then(Value::as_array)
        .map_or(&[], Vec::as_slice);
    // The reference's accuracy relative to the angle amplitude (module docs, RESOLUTION_RULE).
    let angle_amp = amp("theta").max(amp("phi"));
    let studied = solvers
        .iter()
        .filter_map(|v| v.pointer("/convergence/resolution").and_then(Value::as_f64))
        .fold(0.0_f64, f64::max);
    let r = if angle_amp > 0.0 {
        (studied / angle_amp).max(ROUND_OFF)
    } else {
        ROUND_OFF
    };
    // The diagnostics' round-off floors: a drift (m) at 1e-11 of the string's length, an
    // energy residual (J) at 1e-11 of the energy the residual is a difference of, m g (l + h)
    // (rapier-multibody's drift is 0 by construction and 1.1e-16 m in another build: the
    // same). The energy budget over the oscillation energy scales the same floor by it.
    let param = |k: &str| {
        s.pointer(&format!("/scenario/params/{k}"))
            .and_then(Value::as_f64)
            .unwrap_or(0.0)
    };
    let drift_floor = ROUND_OFF * param("l");
    let energy_floor = ROUND_OFF * param("m") * param("g") * (param("l") + param("h"));
    let budget_floor = s
        .pointer("/engines/energy_scale_j")
        .and_then(Value::as_f64)
        .filter(|e| *e > 0.0)
        .map(|e| energy_floor / e);
    let res = |q: &str, metric: &str| Some(if metric == "relative" { r } else { r * amp(q) });
    for v in solvers {
        let Some(id) = v.get("id").and_then(Value::as_str) else {
            continue;
        };
        out.push(
            id,
            "run",
            "",
            Val::Word("ran".into()),
            Better::Ranked(RUNS),
            None,
        );
        if let Some(err) = v.get("error_vs_reference").filter(|e| !e.is_null()) {
            out.push(
                id,
                "verdict",
                "",
                verdict(v, err),
                Better::Ranked(VERDICTS),
                None,
            );
            for (q, shown, unit) in QUANTITIES {
                for (m, m_shown) in METRICS {
                    let unit = if m == "relative" { "" } else { unit };
                    out.push(
                        id,
                        format!("{shown} {m_shown} error"),
                        unit,
                        num(err.pointer(&format!("/{q}/{m}"))),
                        Better::Lower,
                        res(q, m),
                    );
                }
            }
        }
        if let Some(c) = v.get("convergence").filter(|c| !c.is_null()) {
            convergence(&mut out, id, c, r * angle_amp, &res);
        }
        if let Some(d) = v.get("diagnostics") {
            let diag: [(&str, &str, &'static str, Better, Option<f64>); 5] = [
                ("min_tension_n", "min tension", "N", Better::Neither, None),
                ("first_slack_s", "first slack", "s", Better::Neither, None),
                (
                    "max_abs_energy_residual_j",
                    "max |energy residual|",
                    "J",
                    Better::Lower,
                    Some(energy_floor),
                ),
                (
                    "max_abs_drift_m",
                    "max |drift|",
                    "m",
                    Better::Lower,
                    Some(drift_floor),
                ),
                (
                    "slack_fraction",
                    "slack fraction",
                    "",
                    Better::Neither,
                    None,
                ),
            ];
            for (key, what, unit, better, resolution) in diag {
                // A diagnostic its solver does not provide is null on both sides: skipped.
                let val = num(d.get(key));
                if val != Val::Null || key == "first_slack_s" {
                    out.push(id, what, unit, val, better, resolution);
                }
            }
        }
    }
    for f in s
        .get("failed")
        .and_then(Value::as_array)
        .into_iter()
        .flatten()
    {
        if let Some(id) = f.get("solver").and_then(Value::as_str) {
            out.push(
                id,
                "run",
                "",
                Val::Word("failed".into()),
                Better::Ranked(RUNS),
                None,
            );
        }
    }
    for c in s
        .get("checks")
        .and_then(Value::as_array)
        .into_iter()
        .flatten()
    {
        let solver = c.get("solver").and_then(Value::as_str).unwrap_or("?");
        // Keyed by solver, quantity and metric, not the bound: a bound edited and failing is
        // a check that regressed (the bound's edit is stated as an input difference).
        let what = out.occurrence(
            solver,
            &format!(
                "check {} {}",
                c.get("quantity").and_then(Value::as_str).unwrap_or("?"),
                c.get("metric").and_then(Value::as_str).unwrap_or("?"),
            ),
        );
        out.push(
            solver,
            what,
            "",
            num(c.get("status")),
            Better::Ranked(CHECKS),
            None,
        );
    }
    for w in s
        .get("warnings")
        .and_then(Value::as_array)
        .into_iter()
        .flatten()
    {
        // Keyed by code and occurrence (one code can be raised for several solvers), its
        // message the value: a message that changes (its numbers) is `changed`.
        let code = w.get("code").and_then(Value::as_str).unwrap_or("?");
        let what = out.occurrence("warnings", &format!("warning {code}"));
        out.push(
            "warnings",
            what,
            "",
            num(w.get("message")),
            Better::Neither,
            None,
        );
    }
    if let Some(engines) = s.get("engines") {
        for e in engines
            .get("solvers")
            .and_then(Value::as_array)
            .into_iter()
            .flatten()
        {
            let Some(id) = e.get("id").and_then(Value::as_str) else {
                continue;
            };
            out.push(
                id,
                "max |energy change| / oscillation energy",
                "",
                num(e.pointer("/energy/max_relative")),
                Better::Lower,
                budget_floor,
            );
        }
        for p in engines
            .get("pairs")
            .and_then(Value::as_array)
            .into_iter()
            .flatten()
        {
            let subject = format!(
                "{} vs {}",
                p.get("a").and_then(Value::as_str).unwrap_or("?"),
                p.get("b").and_then(Value::as_str).unwrap_or("?")
            );
            for (q, shown, unit) in QUANTITIES {
                out.push(
                    &subject,
                    format!("{shown} max-abs difference"),
                    unit,
                    num(p.pointer(&format!("/difference/{q}/max_abs"))),
                    Better::Neither,
                    res(q, "max_abs"),
                );
            }
        }
    }
    for (q, shown, unit) in QUANTITIES {
        out.push(
            "reference",
            format!("{shown} amplitude"),
            unit,
            num(s.pointer(&format!("/amplitudes/{q}"))),
            Better::Neither,
            None,
        );
    }
    if let Some(orbit) = s
        .pointer("/initial/periodic_orbit")
        .filter(|o| !o.is_null())
    {
        out.push(
            "periodic orbit",
            "stability",
            "",
            num(orbit.get("stability")),
            Better::Neither,
            None,
        );
        out.push(
            "periodic orbit",
            "max |Floquet multiplier|",
            "",
            num(orbit.get("max_modulus")),
            Better::Neither,
            None,
        );
    }
    out.0
}

/// The verdict word summary.json states, or (a summary from before it did) the word its
/// relative errors give under this build's thresholds.
fn verdict(solver: &Value, err: &Value) -> Val {
    if let Some(w) = solver.pointer("/verdict/class").and_then(Value::as_str) {
        return Val::Word(w.to_string());
    }
    let worst = QUANTITIES
        .iter()
        .map(|(q, _, _)| {
            err.pointer(&format!("/{q}/relative"))
                .and_then(Value::as_f64)
                .unwrap_or(f64::NAN)
        })
        .fold(0.0_f64, |a, b| if b > a || b.is_nan() { b } else { a });
    Val::Word(Verdict::of(worst).name().to_string())
}

fn convergence(
    out: &mut Out,
    id: &str,
    c: &Value,
    angle_resolution: f64,
    res: &dyn Fn(&str, &str) -> Option<f64>,
) {
    let finding = match c.get("finding") {
        Some(Value::Object(o)) => num(o.get("finding")),
        other => num(other),
    };
    out.push(
        id,
        "convergence finding",
        "",
        finding,
        Better::Neither,
        None,
    );
    out.push(
        id,
        "self-convergence order",
        "",
        num(c.get("self_order")),
        Better::Neither,
        None,
    );
    for l in c
        .get("levels")
        .and_then(Value::as_array)
        .into_iter()
        .flatten()
    {
        let dt = l.get("dt_s").and_then(Value::as_f64).unwrap_or(f64::NAN);
        out.push(
            id,
            format!("error at dt = {} s", super::sig(dt)),
            "rad",
            num(l.get("error")),
            Better::Lower,
            Some(angle_resolution),
        );
        // The observed order from the level before (none at the first).
        if l.get("order").is_some_and(|o| !o.is_null()) {
            out.push(
                id,
                format!("observed order at dt = {} s", super::sig(dt)),
                "",
                num(l.get("order")),
                Better::Neither,
                None,
            );
        }
    }
    if let Some(x) = c.get("extrapolated").filter(|x| !x.is_null()) {
        out.push(
            id,
            "extrapolated order",
            "",
            num(x.get("order")),
            Better::Neither,
            None,
        );
        out.push(
            id,
            "extrapolated error",
            "rad",
            num(x.get("error")),
            Better::Lower,
            Some(angle_resolution),
        );
        for (q, shown, unit) in QUANTITIES {
            out.push(
                id,
                format!("extrapolated {shown} max-abs error"),
                unit,
                num(x.pointer(&format!("/metrics/{q}/max_abs"))),
                Better::Lower,
                res(q, "max_abs"),
            );
        }
    }
}

fn sweep(doc: &Doc) -> Vec<Item> {
    let mut out = Out(Vec::new());
    for row in &doc.rows {
        let subject = format!("{} {}", row.label, row.solver);
        out.push(
            &subject,
            "status",
            "",
            Val::Word(row.status.clone()),
            Better::Ranked(STATUSES),
            None,
        );
        let key = |what: &str| format!("{}\u{0}{}\u{0}{what}", row.key, row.solver);
        out.keyed(key("status"));
        // The reference's amplitude of theta and phi, from the row itself (max-abs over
        // relative), for the resolution of the absolute errors.
        let get = |c: &str| {
            row.metrics
                .iter()
                .find(|(n, _)| n == c)
                .and_then(|(_, v)| *v)
        };
        // An empty cell (the reference's own row, a refused solver) states nothing.
        for (column, v) in row.metrics.iter().filter(|(_, v)| v.is_some()) {
            let unit = if column.ends_with("_rel") {
                ""
            } else if column.contains("_dot_") {
                "rad/s"
            } else {
                "rad"
            };
            let resolution = if column.ends_with("_rel") {
                Some(ROUND_OFF)
            } else {
                let q = column.trim_end_matches("_max_abs").trim_end_matches("_rms");
                match (get(&format!("{q}_max_abs")), get(&format!("{q}_rel"))) {
                    (Some(a), Some(rel)) if rel > 0.0 => Some(ROUND_OFF * a / rel),
                    _ => None,
                }
            };
            // `theta_dot_max_abs` -> `theta' max-abs error`, as a report's values read.
            let (q, m) = [
                ("_max_abs", "max-abs"),
                ("_rel", "relative"),
                ("_rms", "rms"),
            ]
            .iter()
            .find_map(|(suffix, m)| column.strip_suffix(suffix).map(|q| (q, *m)))
            .unwrap_or((column.as_str(), ""));
            let what = format!("{} {m} error", q.replace("_dot", "'"));
            out.push(
                &subject,
                what,
                unit,
                v.map_or(Val::Null, Val::Num),
                Better::Lower,
                resolution,
            );
            out.keyed(key(column));
        }
    }
    out.0
}

fn claims(c: &Value) -> Vec<Item> {
    let mut out = Out(Vec::new());
    let scenarios: Vec<String> = c
        .get("scenarios")
        .and_then(Value::as_array)
        .into_iter()
        .flatten()
        .map(|s| {
            s.get("name")
                .and_then(Value::as_str)
                .unwrap_or("?")
                .to_string()
        })
        .collect();
    for claim in c
        .get("claims")
        .and_then(Value::as_array)
        .into_iter()
        .flatten()
    {
        let id = claim.get("id").and_then(Value::as_str).unwrap_or("?");
        let Some(worlds) = claim.get("worlds").and_then(Value::as_object) else {
            continue;
        };
        for (world, w) in worlds {
            let verdict = match w.get("holds") {
                Some(Value::Bool(true)) => "holds",
                Some(Value::Bool(false)) => "fails",
                _ => "undecided",
            };
            out.push(
                id,
                format!("verdict in {world}"),
                "",
                Val::Word(verdict.into()),
                Better::Neither,
                None,
            );
            for (i, v) in w
                .get("values")
                .and_then(Value::as_array)
                .into_iter()
                .flatten()
                .enumerate()
            {
                let at = scenarios
                    .get(i)
                    .map_or_else(|| format!("#{}", i + 1), Clone::clone);
                out.push(
                    id,
                    format!("value in {world} at {at}"),
                    "",
                    num(Some(v)),
                    Better::Neither,
                    None,
                );
            }
        }
    }
    out.0
}

/// The rank of `word` in `ranks`, if it has one.
fn rank(ranks: &[&[&str]], word: &str) -> Option<usize> {
    ranks.iter().position(|r| r.contains(&word))
}

/// How `old` compares with `new`.
fn class(old: &Item, new: &Item, tolerance: f64) -> Class {
    match (&old.val, &new.val) {
        (Val::Num(a), Val::Num(b)) => {
            let (a, b) = (*a, *b);
            if a == b || (a.is_nan() && b.is_nan()) {
                return Class::Unchanged;
            }
            // An infinity or a NaN on one side is never within a tolerance: for an error it
            // is the worst value there is (the tolerance test below would pass inf).
            if !(a.is_finite() && b.is_finite()) {
                return match new.better {
                    Better::Lower if b.is_finite() => Class::Improved,
                    Better::Lower => Class::Regressed,
                    _ => Class::Changed,
                };
            }
            if let (Some(ro), Some(rn)) = (old.resolution, new.resolution)
                && a.abs() <= ro
                && b.abs() <= rn
            {
                return Class::Unchanged;
            }
            if (b - a).abs() <= tolerance * a.abs().max(b.abs()) {
                return Class::Unchanged;
            }
            match new.better {
                Better::Lower if b.abs() < a.abs() => Class::Improved,
                Better::Lower => Class::Regressed,
                _ => Class::Changed,
            }
        }
        (Val::Word(a), Val::Word(b)) if a == b => Class::Unchanged,
        (Val::Word(a), Val::Word(b)) => match new.better {
            Better::Ranked(ranks) => match (rank(ranks, a), rank(ranks, b)) {
                (Some(x), Some(y)) if y < x => Class::Improved,
                (Some(x), Some(y)) if y > x => Class::Regressed,
                _ => Class::Changed,
            },
            _ => Class::Changed,
        },
        (Val::Null, Val::Null) => Class::Unchanged,
        // An error that is no longer stated (a NaN serializes as null) is a regression; one
        // that now is, an improvement.
        (Val::Num(_), Val::Null) if new.better == Better::Lower => Class::Regressed,
        (Val::Null, Val::Num(_)) if new.better == Better::Lower => Class::Improved,
        _ => Class::Changed,
    }
}

/// Two sides' items joined by (subject, what): NEW's order, then what only OLD has.
pub fn join(old: &[Item], new: &[Item], tolerance: f64) -> Vec<Entry> {
    let key = |i: &Item| match &i.key {
        Some(k) => (k.clone(), String::new()),
        None => (i.subject.clone(), i.what.clone()),
    };
    // A solver that failed has both a `ran`-less entry and a `failed` one: the last wins.
    let olds: HashMap<(String, String), &Item> = old.iter().map(|i| (key(i), i)).collect();
    let news: HashMap<(String, String), &Item> = new.iter().map(|i| (key(i), i)).collect();
    let mut seen = std::collections::HashSet::new();
    let mut out = Vec::new();
    for n in new {
        let k = key(n);
        if !std::ptr::eq(news[&k], n) || !seen.insert(k.clone()) {
            continue;
        }
        let entry = match olds.get(&k) {
            Some(o) => {
                let c = class(o, n, tolerance);
                entry(Some(o), Some(n), c)
            }
            None => entry(None, Some(n), Class::New),
        };
        out.push(entry);
    }
    for o in old {
        let k = key(o);
        if !std::ptr::eq(olds[&k], o) || news.contains_key(&k) {
            continue;
        }
        out.push(entry(Some(o), None, Class::Gone));
    }
    out
}

fn entry(old: Option<&Item>, new: Option<&Item>, class: Class) -> Entry {
    let any = new.or(old).expect("an entry has a side");
    let relative = match (old.map(|i| &i.val), new.map(|i| &i.val)) {
        (Some(Val::Num(a)), Some(Val::Num(b))) if *a != 0.0 => Some((b - a) / a.abs()),
        _ => None,
    };
    Entry {
        subject: any.subject.clone(),
        what: any.what.clone(),
        unit: any.unit,
        old: old.map(|i| i.val.clone()),
        new: new.map(|i| i.val.clone()),
        class,
        relative,
        word: matches!(any.val, Val::Word(_)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn item(val: Val, better: Better, resolution: Option<f64>) -> Item {
        Item {
            subject: "s".into(),
            what: "w".into(),
            unit: "rad",
            val,
            better,
            resolution,
            key: None,
        }
    }

    fn n(v: f64) -> Item {
        item(Val::Num(v), Better::Lower, Some(1e-14))
    }

    #[test]
    fn a_relative_change_at_the_tolerance_is_unchanged_and_just_above_it_is_not() {
        // 1 -> 1 + 1e-6 is a relative change of 1e-6 of the larger value: within 1e-6.
        assert_eq!(class(&n(1.0), &n(1.0 + 0.999e-6), 1e-6), Class::Unchanged);
        assert_eq!(class(&n(1.0), &n(1.0 + 1.001e-6), 1e-6), Class::Regressed);
        assert_eq!(class(&n(1.0), &n(1.0 - 1.001e-6), 1e-6), Class::Improved);
    }

    #[test]
    fn values_both_below_their_resolution_are_unchanged_however_far_apart() {
        // A factor 100 between two round-off-level errors is noise, not a regression.
        assert_eq!(class(&n(1e-17), &n(1e-15), 1e-6), Class::Unchanged);
        // One side above its resolution: compared.
        assert_eq!(class(&n(1e-17), &n(1e-13), 1e-6), Class::Regressed);
        // No resolution stated: compared.
        let (a, b) = (
            item(Val::Num(1e-17), Better::Lower, None),
            item(Val::Num(1e-15), Better::Lower, None),
        );
        assert_eq!(class(&a, &b, 1e-6), Class::Regressed);
    }

    #[test]
    fn a_value_with_no_better_direction_only_changes() {
        let a = item(Val::Num(18.18), Better::Neither, None);
        let b = item(Val::Num(17.80), Better::Neither, None);
        assert_eq!(class(&a, &b, 1e-6), Class::Changed);
        assert_eq!(class(&b, &a, 1e-6), Class::Changed);
    }

    #[test]
    fn ranked_words_improve_or_regress_and_others_change_whatever_the_tolerance() {
        let w = |s: &str, r| item(Val::Word(s.into()), r, None);
        let v = Better::Ranked(VERDICTS);
        // A word is never within a tolerance: even an infinite one reports it.
        assert_eq!(
            class(&w("agrees", v), &w("approximates", v), f64::MAX),
            Class::Regressed
        );
        assert_eq!(
            class(&w("disagrees", v), &w("agrees", v), 0.0),
            Class::Improved
        );
        let c = Better::Ranked(CHECKS);
        assert_eq!(class(&w("pass", c), &w("fail", c), 1.0), Class::Regressed);
        // Two failing outcomes of one rank: changed, not improved.
        assert_eq!(
            class(&w("fail", c), &w("cannot-fail", c), 1.0),
            Class::Changed
        );
        let s = Better::Ranked(STATUSES);
        assert_eq!(class(&w("ok", s), &w("refused", s), 1.0), Class::Changed);
        assert_eq!(class(&w("ok", s), &w("failed", s), 1.0), Class::Regressed);
        let claim = Better::Neither;
        assert_eq!(
            class(&w("holds", claim), &w("fails", claim), 1.0),
            Class::Changed
        );
    }

    #[test]
    fn join_keeps_new_order_then_what_only_old_has() {
        let mk = |s: &str, v: f64| Item {
            subject: s.into(),
            ..n(v)
        };
        let old = [mk("a", 1.0), mk("b", 1.0), mk("gone", 1.0)];
        let new = [mk("new", 1.0), mk("b", 2.0), mk("a", 1.0)];
        let e = join(&old, &new, 1e-6);
        let got: Vec<(&str, Class)> = e.iter().map(|e| (e.subject.as_str(), e.class)).collect();
        assert_eq!(
            got,
            [
                ("new", Class::New),
                ("b", Class::Regressed),
                ("a", Class::Unchanged),
                ("gone", Class::Gone),
            ]
        );
        // (2 - 1) / 1.
        assert_eq!(e[1].relative, Some(1.0));
    }
}
