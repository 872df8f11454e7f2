//! Where two documents' inputs differ: a scenario's echo in summary.json compared key by key
//! (lists of solvers and checks paired by their id, not their place), a sweep as its
//! summary.json states it (and its base scenario's text line by line, where both sides kept
//! the untracked sweep.json), a claims ledger's claims (text, measure,
//! test) and scenarios. A diff of two different inputs is stated as such before its values.

use serde::Serialize;
use serde_json::Value;
use similar::{ChangeTag, TextDiff};

use super::load::{Doc, DocKind};

/// One difference in the inputs: `key` (`solvers[rapier-rope].substeps`, `sweep file`) and
/// each side's value as text (`(none)` where a side has no such key).
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct ContentChange {
    pub key: String,
    pub old: String,
    pub new: String,
}

const NONE: &str = "(none)";

pub fn changes(old: &Doc, new: &Doc) -> Vec<ContentChange> {
    let mut out = Vec::new();
    match old.kind {
        DocKind::Scenario => {
            let aliases = aliases(&old.data, &new.data);
            tree(
                "",
                &named(&old.data, &aliases),
                &named(&new.data, &aliases),
                &mut out,
            );
        }
        DocKind::Sweep => {
            // The sweep as its summary.json states it (axes, solvers, metric, base, [set]);
            // the base scenario's text only where both sides kept sweep.json (untracked).
            for key in ["sweep", "set", "thresholds", "domain_rule"] {
                tree(
                    key,
                    old.data.get(key).unwrap_or(&Value::Null),
                    new.data.get(key).unwrap_or(&Value::Null),
                    &mut out,
                );
            }
            let text = |d: &Doc| {
                d.sweep_json
                    .as_ref()
                    .and_then(|s| s.get("base_text"))
                    .and_then(Value::as_str)
                    .map(str::to_string)
            };
            if let (Some(a), Some(b)) = (text(old), text(new)) {
                lines("base scenario", &a, &b, &mut out);
            }
            groups(old, new, &mut out);
        }
        DocKind::Claims => {
            for key in ["scenarios", "worlds"] {
                tree(
                    key,
                    old.data.get(key).unwrap_or(&Value::Null),
                    new.data.get(key).unwrap_or(&Value::Null),
                    &mut out,
                );
            }
            let claims = |d: &Doc| -> Value {
                let list = d.data.get("claims").and_then(Value::as_array);
                Value::Array(
                    list.into_iter()
                        .flatten()
                        .map(|c| {
                            let mut kept = serde_json::Map::new();
                            for k in ["id", "text", "measure", "test"] {
                                if let Some(v) = c.get(k) {
                                    kept.insert(k.into(), v.clone());
                                }
                            }
                            Value::Object(kept)
                        })
                        .collect(),
                )
            };
            tree("claims", &claims(old), &claims(new), &mut out);
        }
    }
    out
}

/// What tells one solver setting from another of its kind: its engine, string, precision,
/// variant and integrator (never a setting that may change, such as dt or substeps).
fn setting_key(v: &Value) -> String {
    [
        "kind",
        "engine",
        "string",
        "precision",
        "variant",
        "integrator",
    ]
    .iter()
    .filter_map(|f| v.get(*f).and_then(Value::as_str))
    .collect::<Vec<_>>()
    .join(" ")
}

/// The solver ids each side's runs give their settings (an engine's setting carries no id of
/// its own), by [`setting_key`]: from both sides, so that a solver that ran on one side and
/// failed on the other (and so has no config there) is named alike on both.
fn aliases<'a>(a: &'a Value, b: &'a Value) -> Vec<(String, &'a str)> {
    [a, b]
        .iter()
        .flat_map(|summary| {
            summary
                .get("solvers")
                .and_then(Value::as_array)
                .into_iter()
                .flatten()
        })
        .filter_map(|r| Some((setting_key(r.get("config")?), r.get("id")?.as_str()?)))
        .collect()
}

/// The scenario's echo with each solver setting named by the id it ran as.
fn named(summary: &Value, aliases: &[(String, &str)]) -> Value {
    let mut scenario = summary.get("scenario").cloned().unwrap_or(Value::Null);
    if let Some(list) = scenario.get_mut("solvers").and_then(Value::as_array_mut) {
        for setting in list.iter_mut().filter(|v| v.get("id").is_none()) {
            let key = setting_key(setting);
            if let Some((_, id)) = aliases.iter().find(|(k, _)| *k == key)
                && let Some(o) = setting.as_object_mut()
            {
                o.insert("id".into(), Value::String(id.to_string()));
            }
        }
    }
    scenario
}

fn shown(v: Option<&Value>) -> String {
    match v {
        None | Some(Value::Null) => NONE.into(),
        Some(Value::String(s)) => s.clone(),
        Some(v) => v.to_string(),
    }
}

fn join(prefix: &str, key: &str) -> String {
    if prefix.is_empty() {
        key.to_string()
    } else {
        format!("{prefix}.{key}")
    }
}

/// The name a list element is paired by: its `id`; a check's solver, quantity and metric; a
/// solver setting's kind with what distinguishes it (engine, string, precision, variant);
/// its `name`; else its place.
fn element_key(v: &Value, i: usize) -> String {
    let s = |k: &str| v.get(k).and_then(Value::as_str);
    if let Some(id) = s("id") {
        return id.to_string();
    }
    if let (Some(a), Some(q), Some(m)) = (s("solver"), s("quantity"), s("metric")) {
        return format!("{a} {q} {m}");
    }
    if s("kind").is_some() {
        return setting_key(v);
    }
    if let Some(n) = s("name") {
        return n.to_string();
    }
    i.to_string()
}

fn tree(prefix: &str, old: &Value, new: &Value, out: &mut Vec<ContentChange>) {
    if old == new {
        return;
    }
    match (old, new) {
        (Value::Object(a), Value::Object(b)) => {
            for (k, va) in a {
                match b.get(k) {
                    Some(vb) => tree(&join(prefix, k), va, vb, out),
                    None => out.push(ContentChange {
                        key: join(prefix, k),
                        old: shown(Some(va)),
                        new: NONE.into(),
                    }),
                }
            }
            for (k, vb) in b {
                if !a.contains_key(k) {
                    out.push(ContentChange {
                        key: join(prefix, k),
                        old: NONE.into(),
                        new: shown(Some(vb)),
                    });
                }
            }
        }
        (Value::Array(a), Value::Array(b)) if a.iter().chain(b).all(Value::is_object) => {
            let keyed = |l: &[Value]| -> Vec<(String, Value)> {
                l.iter()
                    .enumerate()
                    .map(|(i, v)| (element_key(v, i), v.clone()))
                    .collect()
            };
            let (ka, kb) = (keyed(a), keyed(b));
            let at = |k: &str| format!("{prefix}[{k}]");
            for (k, va) in &ka {
                match kb.iter().find(|(x, _)| x == k) {
                    Some((_, vb)) => tree(&at(k), va, vb, out),
                    None => out.push(ContentChange {
                        key: at(k),
                        old: shown(Some(va)),
                        new: NONE.into(),
                    }),
                }
            }
            for (k, vb) in &kb {
                if !ka.iter().any(|(x, _)| x == k) {
                    out.push(ContentChange {
                        key: at(k),
                        old: NONE.into(),
                        new: shown(Some(vb)),
                    });
                }
            }
        }
        _ => out.push(ContentChange {
            key: if prefix.is_empty() {
                "(the whole)".into()
            } else {
                prefix.to_string()
            },
            old: shown(Some(old)),
            new: shown(Some(new)),
        }),
    }
}

/// The changed lines of two texts, one change per run of removed and added lines.
fn lines(what: &str, old: &str, new: &str, out: &mut Vec<ContentChange>) {
    if old == new {
        return;
    }
    let diff = TextDiff::from_lines(old, new);
    for group in diff.grouped_ops(0) {
        let (mut removed, mut added) = (Vec::new(), Vec::new());
        let mut first = None;
        for op in group {
            for change in diff.iter_changes(&op) {
                first = first.or(change.old_index().or(change.new_index()));
                let line = change.value().trim_end_matches('\n').to_string();
                match change.tag() {
                    ChangeTag::Delete => removed.push(line),
                    ChangeTag::Insert => added.push(line),
                    ChangeTag::Equal => {}
                }
            }
        }
        let or_none = |v: Vec<String>| {
            if v.is_empty() {
                NONE.to_string()
            } else {
                v.join("\n")
            }
        };
        out.push(ContentChange {
            key: format!("{what}, line {}", first.map_or(0, |i| i + 1)),
            old: or_none(removed),
            new: or_none(added),
        });
    }
}

/// The points whose groups (what the base scenario derives at their coordinates) differ: the
/// base changed, though a committed sweep keeps no copy of it. One change, with the first
/// such point as the example.
fn groups(old: &Doc, new: &Doc, out: &mut Vec<ContentChange>) {
    let olds: std::collections::HashMap<&str, &str> = old
        .rows
        .iter()
        .map(|r| (r.key.as_str(), r.groups.as_str()))
        .collect();
    let mut seen = std::collections::HashSet::new();
    let mut differ: Vec<(&str, &str, &str)> = Vec::new();
    for r in &new.rows {
        if !seen.insert(r.key.as_str()) {
            continue;
        }
        if let Some(g) = olds.get(r.key.as_str())
            && *g != r.groups
        {
            differ.push((r.label.as_str(), g, r.groups.as_str()));
        }
    }
    if let Some((label, a, b)) = differ.first() {
        out.push(ContentChange {
            key: format!(
                "the points' groups (from the base scenario) at {} of {} points, e.g. {label}",
                differ.len(),
                seen.len()
            ),
            old: a.to_string(),
            new: b.to_string(),
        });
    }
}
