//! `solidpend diff`'s outputs, pure functions of a [`Diff`]. Each leads with one paragraph:
//! how many values regressed (or, when none did, improved, changed, ...) out of how many, the
//! first three named with their old and new values and relative change, the other classes
//! counted, and the documents only on one side or compared across different inputs. Then, per
//! document with anything to say (a moved value, a changed input, one side only), where each
//! side was read from, the builds, what differs in the inputs, and a table of the moved values
//! only (subject, value, old, new, change, class), regressions first; a footer states the
//! tolerance, the resolution rule and the counts per class. The formats:
//!
//! - [`text`]: the console's, the paragraphs wrapped at 100 columns;
//! - [`markdown`]: the same with `##` sections and pipe tables;
//! - [`json`]: the serialized [`Diff`] (every value, unchanged ones too) with the counts, the
//!   resolution rule, the summary paragraph and whether anything regressed;
//! - [`html`]: one self-contained page, the tables coloured by class, and each changed figure
//!   of OLD and NEW side by side, embedded as base64 `data:` URIs;
//! - [`junit`]: one suite per document, one case per moved value (a regression fails), and
//!   one passing "unchanged values" case per document.
//!
//! Deterministic: no clock, no file system (the HTML's figures come through a closure).

use std::fmt::Write as _;
use std::path::Path;

use super::table::{Cell, Table};
use super::{html_head, xml};
use crate::diff::{
    Class, ContentChange, DEFAULT_TOLERANCE, Diff, DocDiff, DocKind, Entry, RESOLUTION_RULE, Val,
    shown_pair, sig,
};

/// The classes a moved value can have, in the order the summary and tables lead with them.
const MOVED: [Class; 5] = [
    Class::Regressed,
    Class::Improved,
    Class::Changed,
    Class::New,
    Class::Gone,
];

/// How many moved values the summary names before "and K more".
const NAMED: usize = 3;

/// The width the text output wraps its paragraphs at (tables are never wrapped).
const WIDTH: usize = 100;

/// Input values longer than this are shortened in text and Markdown (JSON has them whole).
const LONG: usize = 100;

fn rank(c: Class) -> usize {
    MOVED.iter().position(|&m| m == c).unwrap_or(MOVED.len())
}

fn two_sided(doc: &DocDiff) -> bool {
    doc.old_path.is_some() && doc.new_path.is_some()
}

/// `1e-6 relative`, as the tolerance is stated.
fn tolerance(d: &Diff) -> String {
    format!("{:e} relative", d.tolerance)
}

/// A relative change as a signed percentage, three significant figures: `+10.0%`, `-99.9%`,
/// `+0.00120%`; in powers of ten below 0.001% and from 10^4 % on (`+1.20e-5%`, `+2.50e6%`).
fn percent(r: f64) -> String {
    let sign = if r > 0.0 { "+" } else { "-" };
    let p = r.abs() * 100.0;
    let shown = if (1e-3..1e4).contains(&p) {
        // The exponent after rounding to three figures (0.009999 is 0.0100, not 0.01000).
        let rounded = format!("{p:.2e}");
        let exp: i32 = rounded
            .split_once('e')
            .and_then(|(_, e)| e.parse().ok())
            .unwrap_or(0);
        let decimals = (2 - exp).max(0) as usize;
        format!("{p:.decimals$}")
    } else {
        sig(p)
    };
    format!("{sign}{shown}%")
}

/// The change column: a percentage for two numbers, "from 0" when OLD was zero, "-" for
/// words, a missing side or a value not measured on one side.
fn change(e: &Entry) -> String {
    match (&e.old, &e.new, e.relative) {
        (Some(Val::Num(_)), Some(Val::Num(_)), Some(r)) => percent(r),
        (Some(Val::Num(a)), Some(Val::Num(_)), None) if *a == 0.0 => "from 0".into(),
        _ => "-".into(),
    }
}

/// The two values as shown: with as many digits as it takes to read differently.
fn values(e: &Entry) -> (String, String) {
    match (&e.old, &e.new) {
        (Some(a), Some(b)) => shown_pair(a, b),
        (Some(a), None) => (a.to_string(), "-".into()),
        (None, Some(b)) => ("-".into(), b.to_string()),
        (None, None) => ("-".into(), "-".into()),
    }
}

/// `theta max-abs error (rad)`.
fn value_label(e: &Entry) -> String {
    if e.unit.is_empty() {
        e.what.clone()
    } else {
        format!("{} ({})", e.what, e.unit)
    }
}

/// ` rad` after a number, nothing after a word.
fn unit_after(e: &Entry, v: &Option<Val>) -> String {
    match v {
        Some(Val::Num(_)) if !e.unit.is_empty() => format!(" {}", e.unit),
        _ => String::new(),
    }
}

/// What one moved value did: `0.373 -> 0.410 rad (+10.0%)`, `agrees -> disagrees`, `new:
/// 0.2 rad`, `gone (was 0.2 rad)`.
fn movement(e: &Entry) -> String {
    let (old, new) = values(e);
    match (&e.old, &e.new) {
        (None, _) => format!("new: {new}{}", unit_after(e, &e.new)),
        (_, None) => format!("gone (was {old}{})", unit_after(e, &e.old)),
        _ => {
            let c = change(e);
            let c = if c == "-" {
                String::new()
            } else {
                format!(" ({c})")
            };
            format!("{old} -> {new}{}{c}", unit_after(e, &e.new))
        }
    }
}

/// Moved values in a sentence, those of one subject together: `rapier-rope on paper-h200,
/// theta max-abs error 0.373 -> 0.410 rad (+10.0%) and phi rms error 0.0200 -> 0.0250 rad
/// (+25.0%); rk4 on paper-h200, ...`.
fn named(values: &[(&DocDiff, &Entry)]) -> String {
    let mut groups: Vec<(String, Vec<String>)> = Vec::new();
    for (doc, e) in values {
        let who = format!("{} on {}", e.subject, doc.name);
        let what = format!("{} {}", e.what, movement(e));
        match groups.last_mut() {
            Some((w, list)) if *w == who => list.push(what),
            _ => groups.push((who, vec![what])),
        }
    }
    groups
        .iter()
        .map(|(who, list)| {
            let list: Vec<&str> = list.iter().map(String::as_str).collect();
            format!("{who}, {}", either(&list, "and"))
        })
        .collect::<Vec<_>>()
        .join("; ")
}

fn plural(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

/// `its 40 values count as new`.
fn count_as(n: usize, class: &str) -> String {
    if n == 1 {
        format!("its 1 value counts as {class}")
    } else {
        format!("its {n} values count as {class}")
    }
}

/// `a`, `a or b`, `a, b or c` (`or` being `and`, or `or`).
fn either(words: &[&str], or: &str) -> String {
    match words {
        [] => String::new(),
        [a] => a.to_string(),
        [init @ .., last] => format!("{} {or} {last}", init.join(", ")),
    }
}

/// The one-paragraph summary every format leads with.
pub fn summary(d: &Diff) -> String {
    let c = d.counts();
    let tol = format!(
        "tolerance {}, or below the reference's resolution",
        tolerance(d)
    );
    let mut s = if c.values == 0 {
        "No values compared.".to_string()
    } else if let Some(&lead) = MOVED.iter().find(|&&m| c.get(m) > 0) {
        let before: Vec<&str> = MOVED[..rank(lead)].iter().map(|m| m.as_str()).collect();
        let mut s = if before.is_empty() {
            String::new()
        } else {
            format!("No value {}; ", either(&before, "or"))
        };
        let n = c.get(lead);
        let _ = write!(
            s,
            "{n} of {} {} {}",
            c.values,
            if c.values == 1 { "value" } else { "values" },
            lead.as_str()
        );
        // Named from documents on both sides: a document on one side is stated as a whole.
        let first: Vec<(&DocDiff, &Entry)> = d
            .entries()
            .filter(|(doc, e)| e.class == lead && two_sided(doc))
            .take(NAMED)
            .collect();
        if !first.is_empty() {
            let _ = write!(s, ": {}", named(&first));
            if n > first.len() {
                let _ = write!(s, "; and {} more", n - first.len());
            }
        }
        let rest: Vec<String> = MOVED[rank(lead) + 1..]
            .iter()
            .map(|&m| format!("{} {}", c.get(m), m.as_str()))
            .collect();
        s.push_str(". ");
        if !rest.is_empty() {
            let _ = write!(s, "{}; ", rest.join(", "));
        }
        let _ = write!(s, "{} unchanged ({tol}).", c.unchanged);
        s
    } else {
        format!(
            "No value moved: {} {} unchanged ({tol}).",
            if c.values == 1 { "the" } else { "all" },
            plural(c.values, "value", "values")
        )
    };
    for (side, only, class) in [("NEW", true, "new"), ("OLD", false, "gone")] {
        let docs: Vec<String> = d
            .docs
            .iter()
            .filter(|doc| {
                if only {
                    doc.old_path.is_none()
                } else {
                    doc.new_path.is_none()
                }
            })
            .map(|doc| format!("{} ({})", doc.label(), count_as(doc.entries.len(), class)))
            .collect();
        if !docs.is_empty() {
            let _ = write!(s, " Only in {side}, not compared: {}.", docs.join(", "));
        }
    }
    let differ: Vec<String> = d
        .docs
        .iter()
        .filter(|doc| !doc.content.is_empty())
        .map(DocDiff::label)
        .collect();
    if !differ.is_empty() {
        let _ = write!(
            s,
            " The inputs differ in {}: {} compare two different inputs.",
            differ.join(", "),
            if differ.len() == 1 {
                "its values"
            } else {
                "their values"
            }
        );
    }
    s
}

/// Whether a document gets a section: a moved value, a changed input, or one side only.
fn has_news(doc: &DocDiff) -> bool {
    !two_sided(doc)
        || !doc.content.is_empty()
        || !doc.figures.is_empty()
        || doc.entries.iter().any(Entry::moved)
}

/// `Figures that differ: errors.svg, phase.svg (diff.html shows them side by side).`
fn figures_line(doc: &DocDiff) -> Option<String> {
    (!doc.figures.is_empty()).then(|| {
        format!(
            "Figures that differ: {} (diff.html shows them side by side).",
            doc.figures
                .iter()
                .map(|f| f.name.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        )
    })
}

/// `(OLD reports/a -> NEW /tmp/b)` or `(only in NEW: /tmp/b; not compared, its 40 values
/// count as new)`.
fn where_from(doc: &DocDiff) -> String {
    let n = doc.entries.len();
    match (&doc.old_path, &doc.new_path) {
        (Some(o), Some(n)) => format!("OLD {o} -> NEW {n}"),
        (None, Some(p)) => format!("only in NEW: {p}; not compared, {}", count_as(n, "new")),
        (Some(p), None) => format!("only in OLD: {p}; not compared, {}", count_as(n, "gone")),
        (None, None) => "on neither side".into(),
    }
}

/// `s` with its first letter capitalised, to open a sentence.
fn sentence(s: &str) -> String {
    let mut c = s.chars();
    c.next()
        .map_or_else(String::new, |f| f.to_uppercase().chain(c).collect())
}

/// `built by solidpend 0.1.0 (commit abc) -> solidpend 0.1.0 (commit def)`, `built by
/// solidpend 0.1.0 on both sides (same build)`, or nothing when neither side says.
fn builds(doc: &DocDiff) -> Option<String> {
    let shown = |b: &Option<crate::diff::Build>| {
        b.as_ref().map_or_else(
            || "a build its files do not record (no run.json or sweep.json)".to_string(),
            |b| b.to_string(),
        )
    };
    match (&doc.old_build, &doc.new_build) {
        (None, None) => None,
        (Some(a), Some(b)) if a == b => Some(format!("Built by {a} on both sides (same build).")),
        _ if !two_sided(doc) => Some(format!(
            "Built by {}.",
            shown(if doc.old_path.is_some() {
                &doc.old_build
            } else {
                &doc.new_build
            })
        )),
        (o, n) => Some(format!("Built by {} -> {}.", shown(o), shown(n))),
    }
}

/// `The scenario differs`, `The sweep file differs`, `The claims file differs`.
fn differs(kind: DocKind) -> &'static str {
    match kind {
        DocKind::Scenario => "The scenario differs",
        DocKind::Sweep => "The sweep file differs",
        DocKind::Claims => "The claims file differs",
    }
}

const DIFFERENT_INPUTS: &str = "so the values below compare two different inputs";

/// An input's value on one line, shortened past [`LONG`] characters.
fn short(v: &str) -> String {
    let one = v.replace('\n', " / ");
    if one.chars().count() > LONG {
        let cut: String = one.chars().take(LONG - 3).collect();
        format!("{cut}...")
    } else {
        one
    }
}

fn content_line(c: &ContentChange) -> String {
    format!("{}: {} -> {}", c.key, short(&c.old), short(&c.new))
}

/// The moved values, regressions first, then in the document's order.
fn moved(doc: &DocDiff) -> Vec<&Entry> {
    let mut m: Vec<&Entry> = doc.entries.iter().filter(|e| e.moved()).collect();
    m.sort_by_key(|e| rank(e.class));
    m
}

/// The CSS class of a cell of class `c`: `text` too for the text columns.
fn css(c: Class, text: bool) -> &'static str {
    match (c, text) {
        (Class::Improved, false) => "improved",
        (Class::Improved, true) => "text improved",
        (Class::Regressed, false) => "regressed",
        (Class::Regressed, true) => "text regressed",
        (Class::Changed, false) => "changed",
        (Class::Changed, true) => "text changed",
        (Class::New, false) => "new",
        (Class::New, true) => "text new",
        (Class::Gone, false) => "gone",
        (Class::Gone, true) => "text gone",
        (Class::Unchanged, false) => "unchanged",
        (Class::Unchanged, true) => "text unchanged",
    }
}

/// The table of a document's moved values; `None` when none moved.
fn table(doc: &DocDiff) -> Option<Table> {
    let moved = moved(doc);
    if moved.is_empty() {
        return None;
    }
    let mut t = Table::new(&["subject", "value", "old", "new", "change", "class"]);
    for e in moved {
        let (old, new) = values(e);
        let k = e.class;
        t.row(vec![
            Cell::with_class(e.subject.clone(), css(k, true)),
            Cell::with_class(value_label(e), css(k, true)),
            Cell::with_class(old, css(k, false)),
            Cell::with_class(new, css(k, false)),
            Cell::with_class(change(e), css(k, false)),
            Cell::with_class(k.as_str(), css(k, true)),
        ]);
    }
    Some(t)
}

/// The counts of every class, `2 regressed, 1 improved, ..., 113 unchanged (of 118)`.
fn counts_line(d: &Diff) -> String {
    let c = d.counts();
    let mut parts: Vec<String> = MOVED
        .iter()
        .map(|&m| format!("{} {}", c.get(m), m.as_str()))
        .collect();
    parts.push(format!("{} unchanged", c.unchanged));
    format!(
        "{} (of {})",
        parts.join(", "),
        plural(c.values, "value", "values")
    )
}

/// The footer: the counts, the tolerance and the resolution rule.
fn footer(d: &Diff) -> String {
    let default = if d.tolerance == DEFAULT_TOLERANCE {
        ", the default"
    } else {
        ""
    };
    format!(
        "Values: {}. Unchanged means a relative change of at most the tolerance ({}{default}), \
         or two values both below the reference's resolution; a word that differs is never \
         unchanged. The resolution: {RESOLUTION_RULE}.",
        counts_line(d),
        tolerance(d)
    )
}

/// The documents in which nothing moved, as one sentence (`Compared, nothing moved: ...`
/// when that is every document); empty when there are none.
fn quiet(d: &Diff) -> String {
    let docs: Vec<String> = d
        .docs
        .iter()
        .filter(|doc| !has_news(doc))
        .map(|doc| {
            format!(
                "{} ({})",
                doc.label(),
                plural(doc.entries.len(), "value", "values")
            )
        })
        .collect();
    if docs.is_empty() {
        String::new()
    } else if docs.len() == d.docs.len() {
        format!("Compared, nothing moved: {}.", docs.join(", "))
    } else {
        format!("Nothing moved in: {}.", docs.join(", "))
    }
}

/// Greedy word wrap at [`WIDTH`] columns, `indent` before every line but the first.
fn wrap(s: &str, indent: &str) -> String {
    let mut out = String::new();
    let mut line = 0;
    for word in s.split(' ') {
        let w = word.chars().count();
        if line > 0 && line + 1 + w > WIDTH {
            out.push('\n');
            out.push_str(indent);
            line = indent.len();
        } else if line > 0 {
            out.push(' ');
            line += 1;
        }
        out.push_str(word);
        line += w;
    }
    out
}

/// The text output.
pub fn text(d: &Diff) -> String {
    let mut s = wrap(&summary(d), "");
    s.push('\n');
    for doc in d.docs.iter().filter(|doc| has_news(doc)) {
        let _ = writeln!(s, "\n{} ({})", doc.label(), where_from(doc));
        if let Some(b) = builds(doc) {
            let _ = writeln!(s, "  {}", wrap(&b, "  "));
        }
        if !doc.content.is_empty() {
            let _ = writeln!(s, "  {}, {DIFFERENT_INPUTS}:", differs(doc.kind));
            for c in &doc.content {
                let _ = writeln!(s, "    {}", content_line(c));
            }
        }
        if let Some(f) = figures_line(doc) {
            let _ = writeln!(s, "  {}", wrap(&f, "  "));
        }
        if two_sided(doc)
            && let Some(t) = table(doc)
        {
            s.push('\n');
            s.push_str(&t.text("  "));
        }
    }
    let quiet = quiet(d);
    if !quiet.is_empty() {
        let _ = writeln!(s, "\n{}", wrap(&quiet, ""));
    }
    let _ = writeln!(s, "\n{}", wrap(&footer(d), ""));
    s
}

/// Text in Markdown's inline code, backticks doubled around one that contains one.
fn code(s: &str) -> String {
    if s.contains('`') {
        format!("`` {s} ``")
    } else {
        format!("`{s}`")
    }
}

/// The Markdown output.
pub fn markdown(d: &Diff) -> String {
    let mut s = format!(
        "# solidpend diff\n\nOLD {} -> NEW {}\n\n{}\n",
        code(&d.old),
        code(&d.new),
        summary(d)
    );
    for doc in d.docs.iter().filter(|doc| has_news(doc)) {
        let paths = match (&doc.old_path, &doc.new_path) {
            (Some(o), Some(n)) => format!("OLD {} -> NEW {}.", code(o), code(n)),
            _ => format!("{}.", sentence(&where_from(doc))),
        };
        let _ = writeln!(s, "\n## {}\n\n{paths}", doc.label());
        if let Some(b) = builds(doc) {
            let _ = writeln!(s, "{b}");
        }
        if !doc.content.is_empty() {
            let _ = writeln!(s, "\n{}, {DIFFERENT_INPUTS}:\n", differs(doc.kind));
            for c in &doc.content {
                let _ = writeln!(
                    s,
                    "- {}: {} -> {}",
                    code(&c.key),
                    code(&short(&c.old)),
                    code(&short(&c.new))
                );
            }
        }
        if let Some(f) = figures_line(doc) {
            let _ = writeln!(s, "\n{f}");
        }
        if two_sided(doc)
            && let Some(t) = table(doc)
        {
            s.push('\n');
            s.push_str(&t.markdown());
        }
    }
    let quiet = quiet(d);
    if !quiet.is_empty() {
        let _ = writeln!(s, "\n{quiet}");
    }
    let _ = writeln!(s, "\n{}", footer(d));
    s
}

/// The JSON output: the [`Diff`] as serialized (every value, unchanged ones too), with the
/// counts, the resolution rule, the summary paragraph, and whether anything regressed (the
/// default exit status) or changed at all (`--strict`'s).
pub fn json(d: &Diff) -> serde_json::Value {
    let mut v = serde_json::to_value(d).expect("serializable");
    v["counts"] = serde_json::to_value(d.counts()).expect("serializable");
    v["tolerance"] = serde_json::json!(d.tolerance);
    v["resolution_rule"] = RESOLUTION_RULE.into();
    v["summary"] = summary(d).into();
    v["regressed"] = d.regressed().into();
    v["any_change"] = d.any_change().into();
    v
}

/// Standard base64 (RFC 4648, with padding).
fn base64(bytes: &[u8]) -> String {
    const ABC: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            *chunk.get(1).unwrap_or(&0),
            *chunk.get(2).unwrap_or(&0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for i in 0..4 {
            if i <= chunk.len() {
                s.push(ABC[(n >> (18 - 6 * i) & 63) as usize] as char);
            } else {
                s.push('=');
            }
        }
    }
    s
}

/// The diff page's additions to the common stylesheet: a colour per class, the figures in
/// two columns.
const CSS: &str = "td.regressed{background:#f8d7d7}td.improved{background:#e3f4e3}\
    td.changed{background:#fcefd2}td.new,td.gone{background:#eee;color:#444}\
    p.summary{font-size:1.1em;border-left:4px solid #888;padding:.3em .8em;background:#f6f6f6}\
    p.summary.regressed{border-color:#c0392b}p.summary.quiet{border-color:#2e8b57}\
    ul.inputs code{white-space:pre-wrap;overflow-wrap:anywhere}\
    .pair{display:grid;grid-template-columns:1fr 1fr;gap:1em;margin:.5em 0 1.5em;\
    width:96vw;position:relative;left:50%;transform:translateX(-50%)}\
    .pair figure{margin:0;border:1px solid #ccc;padding:4px;min-width:0}\
    .pair figcaption{font-size:.85em;color:#444;overflow-wrap:anywhere;margin-bottom:4px}\
    .pair figcaption b{color:#111}p.missing{color:#a00}\
    .changes th:nth-child(n+3):nth-child(-n+5){text-align:right}\
    p.footer{font-size:.85em;color:#444;border-top:1px solid #ccc;padding-top:.5em}";

/// The HTML output; `figure` gives a figure file's bytes (None: unreadable). Each document
/// with a moved value or a changed input shows its changed figures, OLD left and NEW right.
pub fn html(d: &Diff, figure: &dyn Fn(&Path) -> Option<Vec<u8>>) -> String {
    let c = d.counts();
    let mut s = html_head(&format!("solidpend diff: {} -> {}", d.old, d.new), CSS);
    let _ = writeln!(
        s,
        "<h1>solidpend diff</h1>\n<p>OLD <code>{}</code> &#8594; NEW <code>{}</code></p>",
        xml(&d.old),
        xml(&d.new)
    );
    let tone = if c.regressed > 0 {
        " regressed"
    } else if !d.any_change() {
        " quiet"
    } else {
        ""
    };
    let _ = writeln!(s, "<p class=\"summary{tone}\">{}</p>", xml(&summary(d)));
    for doc in d.docs.iter().filter(|doc| has_news(doc)) {
        let _ = writeln!(s, "<h2>{}</h2>", xml(&doc.label()));
        let paths = match (&doc.old_path, &doc.new_path) {
            (Some(o), Some(n)) => format!(
                "OLD <code>{}</code> &#8594; NEW <code>{}</code>.",
                xml(o),
                xml(n)
            ),
            _ => format!("{}.", xml(&sentence(&where_from(doc)))),
        };
        let built = builds(doc).map_or(String::new(), |b| format!(" {}", xml(&b)));
        let _ = writeln!(s, "<p>{paths}{built}</p>");
        if !doc.content.is_empty() {
            let _ = writeln!(
                s,
                "<p><strong>{}</strong>, {DIFFERENT_INPUTS}:</p>\n<ul class=\"inputs\">",
                differs(doc.kind)
            );
            for ch in &doc.content {
                let _ = writeln!(
                    s,
                    "<li><code>{}</code>: <code>{}</code> &#8594; <code>{}</code></li>",
                    xml(&ch.key),
                    xml(&ch.old),
                    xml(&ch.new)
                );
            }
            s.push_str("</ul>\n");
        }
        if !two_sided(doc) {
            continue;
        }
        if let Some(t) = table(doc) {
            let _ = writeln!(s, "<div class=\"changes\">\n{}</div>", t.html());
        }
        for f in &doc.figures {
            let _ = writeln!(s, "<h3>{}</h3>\n<div class=\"pair\">", xml(&f.name));
            for (side, path) in [("OLD", &f.old), ("NEW", &f.new)] {
                let shown = path.display().to_string();
                let _ = write!(
                    s,
                    "<figure><figcaption><b>{side}</b> {}</figcaption>",
                    xml(&shown)
                );
                match figure(path) {
                    Some(bytes) => {
                        let _ = write!(
                            s,
                            "<img src=\"data:image/svg+xml;base64,{}\" alt=\"{side} {}\"/>",
                            base64(&bytes),
                            xml(&f.name)
                        );
                    }
                    None => {
                        let _ = write!(
                            s,
                            "<p class=\"missing\">figure absent or unreadable: {}</p>",
                            xml(&shown)
                        );
                    }
                }
                s.push_str("</figure>\n");
            }
            s.push_str("</div>\n");
        }
    }
    let quiet = quiet(d);
    if !quiet.is_empty() {
        let _ = writeln!(s, "<p>{}</p>", xml(&quiet));
    }
    let _ = writeln!(
        s,
        "<p class=\"footer\">{}</p>\n</body>\n</html>",
        xml(&footer(d))
    );
    s
}

/// JUnit XML: one suite per document (named by its label), one case per moved value (a
/// regression fails, typed `regressed`; the other classes pass, their class and values in
/// `<system-out>`), and one passing case per document, "unchanged values", counting them, so
/// that a diff where nothing moved still shows its tests. A document's changed inputs are
/// its suite's `<system-out>`.
pub fn junit(d: &Diff) -> String {
    let (cases, failures, suites) = junit_suites(d);
    let mut s = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        s,
        "<testsuites name=\"solidpend diff\" tests=\"{cases}\" failures=\"{failures}\">"
    );
    s.push_str(&suites);
    s.push_str("</testsuites>\n");
    s
}

/// The test suites of [`junit`] without their `<testsuites>` wrapper, with their count of
/// test cases and failures: `check --baseline --junit` adds them to the bounds' suites.
pub fn junit_suites(d: &Diff) -> (usize, usize, String) {
    let c = d.counts();
    let cases: usize = d
        .docs
        .iter()
        .map(|doc| doc.entries.iter().filter(|e| e.moved()).count() + 1)
        .sum();
    let mut s = String::new();
    for doc in &d.docs {
        let label = xml(&doc.label());
        let moved: Vec<&Entry> = doc.entries.iter().filter(|e| e.moved()).collect();
        let fails = moved.iter().filter(|e| e.class == Class::Regressed).count();
        let _ = writeln!(
            s,
            "  <testsuite name=\"{label}\" tests=\"{}\" failures=\"{fails}\">",
            moved.len() + 1
        );
        for e in moved {
            let name = format!("{}: {}", e.subject, value_label(e));
            let _ = write!(
                s,
                "    <testcase classname=\"{label}\" name=\"{}\">",
                xml(&name)
            );
            if e.class == Class::Regressed {
                let _ = write!(
                    s,
                    "\n      <failure type=\"regressed\" message=\"{}\"/>",
                    xml(&movement(e))
                );
            }
            let _ = writeln!(
                s,
                "\n      <system-out>{}: {}</system-out>\n    </testcase>",
                e.class.as_str(),
                xml(&movement(e))
            );
        }
        let unchanged = doc.entries.iter().filter(|e| !e.moved()).count();
        let _ = writeln!(
            s,
            "    <testcase classname=\"{label}\" name=\"unchanged values\">\n      \
             <system-out>{} unchanged (tolerance {}, or below the reference's resolution); {}</system-out>\n    \
             </testcase>",
            plural(unchanged, "value", "values"),
            xml(&tolerance(d)),
            xml(&where_from(doc))
        );
        if !doc.content.is_empty() {
            let lines: Vec<String> = doc.content.iter().map(content_line).collect();
            let _ = writeln!(
                s,
                "    <system-out>{}, {DIFFERENT_INPUTS}:\n{}</system-out>",
                differs(doc.kind),
                xml(&lines.join("\n"))
            );
        }
        s.push_str("  </testsuite>\n");
    }
    (cases, c.regressed, s)
}

#[cfg(test)]
mod tests {
    use std::path::PathBuf;

    use quick_xml::Reader;
    use quick_xml::events::Event;

    use super::*;
    use crate::diff::{Build, FigurePair};

    fn num(
        subject: &str,
        what: &str,
        unit: &'static str,
        old: f64,
        new: f64,
        class: Class,
    ) -> Entry {
        Entry {
            subject: subject.into(),
            what: what.into(),
            unit,
            old: Some(Val::Num(old)),
            new: Some(Val::Num(new)),
            class,
            relative: (old != 0.0).then(|| (new - old) / old.abs()),
            word: false,
        }
    }

    fn word(subject: &str, what: &str, old: &str, new: &str, class: Class) -> Entry {
        Entry {
            subject: subject.into(),
            what: what.into(),
            unit: "",
            old: Some(Val::Word(old.into())),
            new: Some(Val::Word(new.into())),
            class,
            relative: None,
            word: true,
        }
    }

    fn doc(name: &str, entries: Vec<Entry>) -> DocDiff {
        DocDiff {
            kind: DocKind::Scenario,
            name: name.into(),
            old_path: Some(format!("old/{name}")),
            new_path: Some(format!("new/{name}")),
            old_build: None,
            new_build: None,
            content: Vec::new(),
            entries,
            figures: Vec::new(),
        }
    }

    /// One scenario with one regression, one improvement, one word change and two unchanged
    /// values; a second scenario where nothing moved.
    fn sample() -> Diff {
        let mut a = doc(
            "fixed-anchor",
            vec![
                num(
                    "rk4",
                    "theta max-abs error",
                    "rad",
                    1e-3,
                    1e-3,
                    Class::Unchanged,
                ),
                num(
                    "rapier-rope",
                    "theta max-abs error",
                    "rad",
                    0.373,
                    0.41,
                    Class::Regressed,
                ),
                num(
                    "rapier-rope",
                    "phi rms error",
                    "rad",
                    0.02,
                    0.01,
                    Class::Improved,
                ),
                word(
                    "paper-ode",
                    "verdict",
                    "agrees",
                    "approximates",
                    Class::Changed,
                ),
                num(
                    "reference",
                    "theta amplitude",
                    "rad",
                    0.5,
                    0.5,
                    Class::Unchanged,
                ),
            ],
        );
        a.old_build = Some(Build {
            version: "0.1.0".into(),
            commit: Some("abc".into()),
        });
        a.new_build = Some(Build {
            version: "0.1.0".into(),
            commit: Some("def".into()),
        });
        a.content = vec![ContentChange {
            key: "solvers[rapier-rope].substeps".into(),
            old: "4".into(),
            new: "8".into(),
        }];
        a.figures = vec![FigurePair {
            name: "errors.svg".into(),
            old: PathBuf::from("old/fixed-anchor/errors.svg"),
            new: PathBuf::from("new/fixed-anchor/errors.svg"),
        }];
        let b = doc(
            "quiet",
            vec![num(
                "rk4",
                "phi rms error",
                "rad",
                2.0,
                2.0,
                Class::Unchanged,
            )],
        );
        Diff {
            old: "old".into(),
            new: "new".into(),
            tolerance: DEFAULT_TOLERANCE,
            docs: vec![a, b],
        }
    }

    #[test]
    fn the_summary_names_the_regression_with_its_numbers() {
        let d = sample();
        let s = summary(&d);
        assert!(s.starts_with("1 of 6 values regressed: "), "{s}");
        assert!(
            s.contains(
                "rapier-rope on fixed-anchor, theta max-abs error 0.373 -> 0.410 rad (+9.92%)"
            ),
            "{s}"
        );
        assert!(
            s.contains("1 improved, 1 changed, 0 new, 0 gone; 3 unchanged"),
            "{s}"
        );
        assert!(
            s.contains("The inputs differ in scenario fixed-anchor"),
            "{s}"
        );
        // The text leads with it.
        assert!(text(&d).starts_with("1 of 6 values regressed"));
    }

    #[test]
    fn without_regressions_the_summary_leads_with_the_improvements() {
        let mut d = sample();
        d.docs[0].entries.retain(|e| e.class != Class::Regressed);
        let s = summary(&d);
        assert!(s.starts_with("No value regressed; 1 of 5 values improved: rapier-rope on fixed-anchor, phi rms error 0.0200 -> 0.0100 rad (-50.0%). 1 changed"), "{s}");
        for e in &mut d.docs[0].entries {
            e.class = Class::Unchanged;
        }
        d.docs[0].content.clear();
        assert_eq!(
            summary(&d),
            "No value moved: all 5 values unchanged (tolerance 1e-6 relative, or below the \
             reference's resolution)."
        );
    }

    #[test]
    fn the_text_table_lists_the_moved_values_only_and_words_too() {
        let t = text(&sample());
        let rows: Vec<&str> = t.lines().filter(|l| l.starts_with("  ")).collect();
        assert!(
            rows.iter().any(|l| l.contains("paper-ode")
                && l.contains("agrees")
                && l.contains("approximates")
                && l.contains("changed")),
            "{t}"
        );
        let verdict = rows.iter().find(|l| l.contains("paper-ode")).unwrap();
        assert!(verdict.split_whitespace().any(|w| w == "-"), "{verdict}");
        // The unchanged values are not in any table, nor is the quiet document's section.
        assert!(
            !rows
                .iter()
                .any(|l| l.contains("rk4") || l.contains("reference")),
            "{t}"
        );
        assert!(!t.contains("\nscenario quiet ("), "{t}");
        assert!(
            t.contains("Nothing moved in: scenario quiet (1 value)."),
            "{t}"
        );
        // Regressions first, and the percent with its sign.
        let rr = rows
            .iter()
            .position(|l| l.contains("theta max-abs"))
            .unwrap();
        let im = rows.iter().position(|l| l.contains("phi rms")).unwrap();
        assert!(rr < im, "{t}");
        assert!(
            rows[rr].contains("+9.92%") && rows[im].contains("-50.0%"),
            "{t}"
        );
        assert!(
            t.contains("Built by solidpend 0.1.0 (commit abc) -> solidpend 0.1.0 (commit def).")
        );
        assert!(t.contains("The scenario differs, so the values below compare two different inputs:\n    solvers[rapier-rope].substeps: 4 -> 8"), "{t}");
        assert!(t.replace('\n', " ").contains(RESOLUTION_RULE), "{t}");
    }

    #[test]
    fn close_values_print_with_the_digits_that_tell_them_apart() {
        let d = Diff {
            old: "o".into(),
            new: "n".into(),
            tolerance: 1e-9,
            docs: vec![doc(
                "x",
                vec![num(
                    "rk4",
                    "theta rms error",
                    "rad",
                    1.0001,
                    1.0002,
                    Class::Regressed,
                )],
            )],
        };
        let t = text(&d);
        assert!(t.contains("1.0001") && t.contains("1.0002"), "{t}");
        let m = markdown(&d);
        assert!(
            m.contains("| rk4 | theta rms error (rad) | 1.0001 | 1.0002 | +0.0100% | regressed |"),
            "{m}"
        );
    }

    #[test]
    fn one_sided_documents_are_stated_not_tabled() {
        let mut d = sample();
        let mut only = doc(
            "extra",
            vec![num("rk4", "theta rms error", "rad", 1.0, 1.0, Class::New)],
        );
        only.old_path = None;
        only.entries[0].old = None;
        d.docs.push(only);
        let t = text(&d);
        assert!(
            t.contains("Only in NEW, not compared: scenario extra (its 1 value counts as new)."),
            "{t}"
        );
        assert!(
            t.contains(
                "scenario extra (only in NEW: new/extra; not compared, its 1 value counts as new)"
            ),
            "{t}"
        );
        assert_eq!(t.matches("theta rms error").count(), 0, "{t}");
        assert!(
            markdown(&d).contains("\n## scenario extra\n\nOnly in NEW: new/extra; not compared"),
            "{}",
            markdown(&d)
        );
    }

    /// Each `<failure>`'s message, and the `<testsuites>`' attributes, by walking the XML.
    fn failures(xml: &str) -> (Vec<String>, usize, usize) {
        let mut reader = Reader::from_str(xml);
        let (mut messages, mut tests, mut failures) = (Vec::new(), 0, 0);
        let attr = |e: &quick_xml::events::BytesStart, k: &[u8]| {
            e.attributes()
                .map(|a| a.expect("an attribute"))
                .find(|a| a.key.as_ref() == k)
                .map(|a| a.unescape_value().expect("escaped").into_owned())
        };
        loop {
            match reader.read_event().expect("well-formed XML") {
                Event::Eof => break,
                Event::Start(e) | Event::Empty(e) => match e.name().as_ref() {
                    b"failure" => messages.push(attr(&e, b"message").expect("a message")),
                    b"testsuites" => {
                        tests = attr(&e, b"tests").unwrap().parse().unwrap();
                        failures = attr(&e, b"failures").unwrap().parse().unwrap();
                    }
                    _ => {}
                },
                _ => {}
            }
        }
        (messages, tests, failures)
    }

    #[test]
    fn junit_fails_once_per_regression_and_parses() {
        let mut d = sample();
        d.docs[1].entries.push(word(
            "check",
            "check theta max-abs <= 1",
            "pass",
            "fail",
            Class::Regressed,
        ));
        d.docs[1].entries[0].subject = "a & <b>".into();
        let x = junit(&d);
        let (messages, tests, fails) = failures(&x);
        assert_eq!(messages.len(), d.counts().regressed);
        assert_eq!(fails, 2);
        // 3 + 1 moved values, and one "unchanged values" case per document.
        assert_eq!(tests, 4 + 2);
        assert!(
            messages.contains(&"0.373 -> 0.410 rad (+9.92%)".to_string()),
            "{messages:?}"
        );
        assert!(
            messages.contains(&"pass -> fail".to_string()),
            "{messages:?}"
        );
        assert_eq!(x.matches("name=\"unchanged values\"").count(), 2);
    }

    #[test]
    fn junit_of_nothing_moved_still_has_passing_tests() {
        let mut d = sample();
        d.docs.truncate(1);
        d.docs[0]
            .entries
            .iter_mut()
            .for_each(|e| e.class = Class::Unchanged);
        let (messages, tests, fails) = failures(&junit(&d));
        assert!(messages.is_empty());
        assert_eq!((tests, fails), (1, 0));
    }

    #[test]
    fn percentages_keep_three_figures() {
        assert_eq!(percent(0.1), "+10.0%");
        assert_eq!(percent(-0.999), "-99.9%");
        assert_eq!(percent(1e-4), "+0.0100%");
        assert_eq!(percent(1.2e-5), "+0.00120%");
        assert_eq!(percent(-1.2e-7), "-1.20e-5%");
        assert_eq!(percent(2.5e4), "+2.50e6%");
        assert_eq!(percent(9.999e-5), "+0.0100%");
        assert_eq!(percent(0.09999), "+10.0%");
    }

    #[test]
    fn base64_matches_rfc_4648() {
        for (raw, enc) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(raw.as_bytes()), enc);
        }
        assert_eq!(base64(&[0xff, 0xfe, 0x00]), "//4A");
    }

    #[test]
    fn html_embeds_both_figures_and_is_well_formed() {
        let d = sample();
        let old_svg = b"<svg xmlns=\"http://www.w3.org/2000/svg\"><!--old--></svg>".to_vec();
        let new_svg = b"<svg xmlns=\"http://www.w3.org/2000/svg\"><!--new--></svg>".to_vec();
        let (o, n) = (old_svg.clone(), new_svg.clone());
        let h = html(&d, &move |p: &Path| {
            if p.starts_with("old") {
                Some(o.clone())
            } else {
                Some(n.clone())
            }
        });
        assert!(h.contains(&format!("data:image/svg+xml;base64,{}", base64(&old_svg))));
        assert!(h.contains(&format!("data:image/svg+xml;base64,{}", base64(&new_svg))));
        assert!(h.contains("<b>OLD</b> old/fixed-anchor/errors.svg"));
        assert!(h.contains("<b>NEW</b> new/fixed-anchor/errors.svg"));
        assert!(h.contains("<td class=\"regressed\">+9.92%</td>"), "{h}");
        assert!(!h.contains("src=\"http"), "self-contained");
        let mut reader = Reader::from_str(&h);
        while reader.read_event().expect("well-formed") != Event::Eof {}
        // Unreadable figures are said to be.
        let h = html(&d, &|_: &Path| None);
        assert_eq!(h.matches("figure absent or unreadable").count(), 2);
        assert!(!h.contains("base64,"));
    }

    #[test]
    fn json_keeps_every_entry_and_adds_the_summary() {
        let d = sample();
        let v = json(&d);
        assert_eq!(v["docs"][0]["entries"].as_array().unwrap().len(), 5);
        assert_eq!(v["docs"][0]["entries"][1]["class"], "regressed");
        assert_eq!(v["docs"][0]["entries"][1]["old"], 0.373);
        assert_eq!(v["docs"][0]["entries"][3]["new"], "approximates");
        assert_eq!(v["counts"]["regressed"], 1);
        assert_eq!(v["counts"]["unchanged"], 3);
        assert_eq!(v["regressed"], true);
        assert_eq!(v["summary"], summary(&d));
        assert_eq!(v["resolution_rule"], RESOLUTION_RULE);
        assert_eq!(v["tolerance"], DEFAULT_TOLERANCE);
    }
}
