//! The values a document states, flattened into [`Item`]s keyed by subject and measure, each
//! with its better direction and resolution (`classify` joins two sides'). What is compared,
//! per document:
//!
//! - a scenario's report: per solver its verdict word, every error metric (max-abs, RMS,
//!   relative) per quantity, its convergence study (finding, orders, each level's error, the
//!   extrapolated errors), its diagnostics' summaries (tension, energy residual, drift, slack),
//!   whether it ran or failed; each check's outcome; the warnings raised; the engines' energy
//!   budgets and pairwise differences; the reference's amplitudes and the periodic orbit;
//! - a sweep: per point and solver, the row's status and metrics;
//! - a claims ledger: per claim and world, the verdict and the measured values.

use serde::Serialize;
use serde_json::Value;

use super::load::{Doc, DocKind};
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
pub(super) const VERDICTS: &[&[&str]] = &[&["agrees"], &["approximates"], &["disagrees"]];
/// A check passes, or does not (failing, undefined, unable to fail, not run).
pub(super) const CHECKS: &[&[&str]] =
    &[&["pass"], &["fail", "undefined", "cannot-fail", "not-run"]];
/// A solver ran, or failed.
pub(super) const RUNS: &[&[&str]] = &[&["ran"], &["failed"]];
/// A sweep row's status: ok, or failed (refused is neither: the series does not exist there).
pub(super) const STATUSES: &[&[&str]] = &[&["ok"], &["failed"]];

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
