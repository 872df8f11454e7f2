//! The claims ledger `claims-<name>/`: `claims.json` (every claim's values and verdict per
//! world), `claims.md` and `claims.html` (a table: the claim, what the paper says, then per
//! world its values and holds / fails; one sentence per claim made from the numbers; the
//! statements left unchecked and why) and one figure per trend claim (the measure against h,
//! one line per world). Pure: the caller writes the files.

use std::fmt::Write as _;

use serde_json::{Value, json};

use super::report::plot::{Curve, Panel, svg};
use super::table::{Cell, Table};
use super::{html_head, sig, style, xml};
use crate::claims::{InWorld, Judged, Ledger, Measure, Test, Trend, measure};
use crate::spec::SolverId;

/// A world in words.
pub fn world_name(id: SolverId) -> String {
    match id {
        SolverId::Reference => "the physics".into(),
        SolverId::PaperOde => "the paper's ODE".into(),
        SolverId::SeriesPrinted => "the printed series".into(),
        other => other.to_string(),
    }
}

/// What a claim measures, in words.
fn measure_label(m: &Measure) -> String {
    match *m {
        Measure::Amplitude { quantity } => format!("max |{quantity}| [{}]", quantity.unit()),
        Measure::Waves { quantity } => format!("number of waves of {quantity}"),
        Measure::Error { quantity, against } => {
            format!("relative error of {quantity} against {against}")
        }
        Measure::Floquet => "largest Floquet multiplier modulus".into(),
        Measure::Group { group } => group.to_string(),
    }
}

/// A value as the ledger shows it: Floquet moduli to 1e-9 (their distance from 1 is the
/// point), everything else to 3 significant digits.
fn value(m: &Measure, v: Option<f64>) -> String {
    match (m, v) {
        (_, None) => "n/a".into(),
        (Measure::Floquet, Some(v)) => format!("{v:.9}"),
        (_, Some(v)) => sig(v),
    }
}

fn values(m: &Measure, r: &InWorld) -> String {
    r.values
        .iter()
        .map(|&v| value(m, v))
        .collect::<Vec<_>>()
        .join(", ")
}

fn verdict(holds: Option<bool>) -> (&'static str, &'static str) {
    match holds {
        Some(true) => ("holds", "pass"),
        Some(false) => ("fails", "fail"),
        None => ("n/a", "skip"),
    }
}

/// What the claim asks, in words.
fn asks(test: &Test) -> String {
    match *test {
        Test::Trend { trend, tolerance } => match trend {
            Trend::Increasing => "rises with h".into(),
            Trend::Decreasing => "falls with h".into(),
            Trend::Constant => format!("stays within {:.0} % as h changes", 100.0 * tolerance),
        },
        Test::Bound { min, max } => match (min, max) {
            (Some(lo), Some(hi)) => format!("within [{lo}, {hi}]"),
            (Some(lo), None) => format!(">= {lo}"),
            (None, Some(hi)) => format!("<= {hi}"),
            (None, None) => unreachable!("validation requires min or max"),
        },
    }
}

/// One plain sentence per claim, from the numbers.
pub fn sentence(ledger: &Ledger, j: &Judged) -> String {
    let m = &j.claim.measure;
    let hs: Vec<String> = ledger.scenarios.iter().map(|s| s.h_m.to_string()).collect();
    let label = measure_label(m);
    let same = j.worlds.windows(2).all(|w| w[0].1.values == w[1].1.values);
    let mut parts: Vec<String> = Vec::new();
    if same && let Some((_, r)) = j.worlds.first() {
        parts.push(format!("{} in every world", values(m, r)));
    } else {
        for (w, r) in &j.worlds {
            let how = match (
                &j.claim.test,
                r.values.iter().copied().collect::<Option<Vec<_>>>(),
            ) {
                (Test::Trend { tolerance, .. }, Some(v)) => {
                    format!("{} ", measure::describe(&v, tolerance.max(0.1)))
                }
                _ => String::new(),
            };
            parts.push(format!("{how}in {} ({})", world_name(*w), values(m, r)));
        }
    }
    let by = |want: Option<bool>| -> Vec<String> {
        j.worlds
            .iter()
            .filter(|(_, r)| r.holds == want)
            .map(|(w, _)| world_name(*w))
            .collect()
    };
    let list = |v: Vec<String>| -> String {
        match v.len() {
            0 => String::new(),
            1 => v[0].clone(),
            _ => format!("{} and {}", v[..v.len() - 1].join(", "), v[v.len() - 1]),
        }
    };
    let (holds, fails, undecided) = (by(Some(true)), by(Some(false)), by(None));
    let mut verdicts = Vec::new();
    if !holds.is_empty() {
        verdicts.push(if holds.len() == j.worlds.len() {
            "holds in every world".to_string()
        } else {
            format!("holds in {}", list(holds))
        });
    }
    if !fails.is_empty() {
        verdicts.push(if fails.len() == j.worlds.len() {
            "fails in every world".to_string()
        } else {
            format!("fails in {}", list(fails))
        });
    }
    if !undecided.is_empty() {
        // Each reason once, however many worlds give it.
        let mut why: Vec<String> = Vec::new();
        for note in j
            .worlds
            .iter()
            .filter(|(_, r)| r.holds.is_none())
            .filter_map(|(_, r)| r.note.clone())
        {
            if !why.contains(&note) {
                why.push(note);
            }
        }
        let why = if why.is_empty() {
            String::new()
        } else {
            format!(" ({})", why.join("; "))
        };
        verdicts.push(format!("cannot be judged in {}{why}", list(undecided)));
    }
    format!(
        "{}: {label} {} at h = {} m; the claim ({}) {}.",
        j.claim.id,
        parts.join(", "),
        hs.join(", "),
        asks(&j.claim.test),
        verdicts.join("; ")
    )
}

/// The headline: how many claims hold in each world ("Of the 19 checked claims, 7
/// hold in the physics, 12 in the paper's ODE and 9 in the printed series.").
pub fn headline(ledger: &Ledger) -> String {
    let per: Vec<String> = ledger
        .worlds
        .iter()
        .enumerate()
        .map(|(i, &w)| {
            let (h, _, u) = ledger.count(w);
            let verb = if i == 0 { " hold" } else { "" };
            let undecided = if u > 0 {
                format!(" ({u} cannot be judged there)")
            } else {
                String::new()
            };
            format!("{h}{verb} in {}{undecided}", world_name(w))
        })
        .collect();
    let list = match per.len() {
        1 => per[0].clone(),
        n => format!("{} and {}", per[..n - 1].join(", "), per[n - 1]),
    };
    format!("Of the {} checked claims, {list}.", ledger.judged.len())
}

fn table(ledger: &Ledger) -> Table {
    let mut header: Vec<String> = vec!["claim".into(), "the paper says".into(), "test".into()];
    for &w in &ledger.worlds {
        header.push(format!("{}: values", world_name(w)));
        header.push(world_name(w));
    }
    let refs: Vec<&str> = header.iter().map(String::as_str).collect();
    let mut t = Table::new(&refs);
    for j in &ledger.judged {
        let mut row: Vec<Cell> = vec![
            j.claim.id.clone().into(),
            format!("\"{}\"", j.claim.text).into(),
            format!(
                "{} {}",
                measure_label(&j.claim.measure),
                asks(&j.claim.test)
            )
            .into(),
        ];
        for (_, r) in &j.worlds {
            row.push(values(&j.claim.measure, r).into());
            let (text, class) = verdict(r.holds);
            row.push(Cell::with_class(text, class));
        }
        t.row(row);
    }
    t
}

/// Whether a claim gets a figure: every trend claim.
fn has_figure(j: &Judged) -> bool {
    matches!(j.claim.test, Test::Trend { .. })
}

/// The figure of a trend claim: the measure against h, one line (with markers) per world.
fn figure(ledger: &Ledger, j: &Judged) -> String {
    // A world whose values equal an earlier one's is drawn under it: the legend says so. The
    // legend strip holds about 30 characters: the names without their article.
    let short = |w: SolverId| world_name(w).trim_start_matches("the ").to_string();
    let name = |i: usize| -> String {
        let (w, r) = &j.worlds[i];
        match j.worlds[..i].iter().find(|(_, e)| e.values == r.values) {
            Some((twin, _)) => format!("{} = {}", short(*w), short(*twin)),
            None => short(*w),
        }
    };
    let curves: Vec<Curve> = j
        .worlds
        .iter()
        .enumerate()
        .map(|(i, (w, r))| Curve {
            name: name(i),
            style: style::of(*w),
            points: ledger
                .scenarios
                .iter()
                .zip(&r.values)
                .filter_map(|(s, v)| v.map(|v| (s.h_m, v)))
                .collect(),
        })
        .collect();
    let mut p = Panel::new(
        &format!("{}: {}", j.claim.id, asks(&j.claim.test)),
        "h [m]",
        &measure_label(&j.claim.measure),
        curves,
    );
    p.markers = true;
    p.log_y = matches!(j.claim.measure, Measure::Amplitude { .. })
        && j.worlds
            .iter()
            .flat_map(|(_, r)| &r.values)
            .all(|v| v.is_some_and(|v| v > 0.0));
    svg(&[p], 1, (760, 420))
}

/// claims.json.
pub fn json(ledger: &Ledger) -> Value {
    let claims: Vec<Value> = ledger
        .judged
        .iter()
        .map(|j| {
            let mut worlds = serde_json::Map::new();
            for (w, r) in &j.worlds {
                worlds.insert(w.to_string(), json!(r));
            }
            json!({
                "id": j.claim.id,
                "text": j.claim.text,
                "section": j.claim.section,
                "measure": j.claim.measure,
                "test": j.claim.test,
                "worlds": worlds,
                "sentence": sentence(ledger, j),
            })
        })
        .collect();
    let summary: serde_json::Map<String, Value> = ledger
        .worlds
        .iter()
        .map(|&w| {
            let (h, f, u) = ledger.count(w);
            (
                w.to_string(),
                json!({"holds": h, "fails": f, "undecided": u}),
            )
        })
        .collect();
    json!({
        "name": ledger.name,
        "file": ledger.file,
        "source": ledger.source,
        "description": ledger.description,
        "scenarios": ledger.scenarios,
        "worlds": ledger.worlds,
        "summary": summary,
        "headline": headline(ledger),
        "claims": claims,
        "unchecked": ledger.unchecked,
    })
}

fn figures(ledger: &Ledger) -> Vec<(String, String)> {
    ledger
        .judged
        .iter()
        .filter(|j| has_figure(j))
        .map(|j| (format!("{}.svg", j.claim.id), figure(ledger, j)))
        .collect()
}

/// An unchecked statement and why, in one line.
fn unchecked(u: &crate::claims::spec::Unchecked) -> String {
    let at = u
        .section
        .as_deref()
        .map(|x| format!(" (Section {x})"))
        .unwrap_or_default();
    format!("\"{}\"{at}: {}", u.text, u.why)
}

/// "paper-h50 (h = 50 m), paper-h200 (h = 200 m), ...".
fn scenario_list(ledger: &Ledger) -> String {
    ledger
        .scenarios
        .iter()
        .map(|sc| format!("{} (h = {} m)", sc.name, sc.h_m))
        .collect::<Vec<_>>()
        .join(", ")
}

fn markdown(ledger: &Ledger, figs: &[(String, String)]) -> String {
    let mut s = format!("# Claims ledger: {}\n\n", ledger.name);
    if let Some(d) = &ledger.description {
        let _ = writeln!(s, "{d}\n");
    }
    let _ = writeln!(
        s,
        "Source: {}. Claims file: `{}`. Scenarios, in the order trends are judged: {}.\n",
        ledger.source,
        ledger.file,
        scenario_list(ledger)
    );
    let _ = writeln!(s, "**{}**\n", headline(ledger));
    s.push_str("## Claims\n\n");
    s.push_str(&table(ledger).markdown());
    s.push_str("\n## In words\n\n");
    for j in &ledger.judged {
        let _ = writeln!(s, "- {}", sentence(ledger, j));
    }
    if !ledger.unchecked.is_empty() {
        s.push_str("\n## Not checked\n\n");
        for u in &ledger.unchecked {
            let _ = writeln!(s, "- {}", unchecked(u));
        }
    }
    // Only a trend across scenarios has a figure: a ledger of one scenario has none.
    if !figs.is_empty() {
        s.push_str("\n## Figures\n\n");
    }
    for (name, _) in figs {
        let _ = writeln!(s, "![{name}]({name})");
    }
    s
}

fn html(ledger: &Ledger, figs: &[(String, String)]) -> String {
    let mut s = html_head(&format!("solidpend claims: {}", ledger.name), "");
    let _ = writeln!(s, "<h1>Claims ledger: {}</h1>", xml(&ledger.name));
    if let Some(d) = &ledger.description {
        let _ = writeln!(s, "<p>{}</p>", xml(d));
    }
    let _ = writeln!(
        s,
        "<p>Source: {}. Claims file: <code>{}</code>. Scenarios, in the order trends are \
         judged: {}. Data: <a href=\"claims.json\">claims.json</a>.</p>",
        xml(&ledger.source),
        xml(&ledger.file),
        xml(&scenario_list(ledger))
    );
    let _ = writeln!(s, "<p><strong>{}</strong></p>", xml(&headline(ledger)));
    s.push_str("<h2 id=\"claims\">Claims</h2>\n");
    s.push_str(&table(ledger).html());
    s.push_str("<h2 id=\"in-words\">In words</h2>\n<ul>\n");
    for j in &ledger.judged {
        let _ = writeln!(s, "<li>{}</li>", xml(&sentence(ledger, j)));
    }
    s.push_str("</ul>\n");
    if !ledger.unchecked.is_empty() {
        s.push_str("<h2 id=\"not-checked\">Not checked</h2>\n<ul>\n");
        for u in &ledger.unchecked {
            let _ = writeln!(s, "<li>{}</li>", xml(&unchecked(u)));
        }
        s.push_str("</ul>\n");
    }
    if !figs.is_empty() {
        s.push_str("<h2 id=\"figures\">Figures</h2>\n");
    }
    for (name, _) in figs {
        let _ = writeln!(
            s,
            "<p><img src=\"{0}\" alt=\"{0}\" width=\"760\" height=\"420\"/></p>",
            xml(name)
        );
    }
    s.push_str("</body>\n</html>\n");
    s
}

/// Every file of the ledger folder, name and contents.
pub fn files(ledger: &Ledger) -> Vec<(String, Vec<u8>)> {
    let figs = figures(ledger);
    let mut out = vec![
        (
            "claims.json".to_string(),
            (serde_json::to_string_pretty(&json(ledger)).expect("serializable") + "\n")
                .into_bytes(),
        ),
        (
            "claims.md".to_string(),
            markdown(ledger, &figs).into_bytes(),
        ),
        ("claims.html".to_string(), html(ledger, &figs).into_bytes()),
    ];
    out.extend(figs.into_iter().map(|(n, s)| (n, s.into_bytes())));
    out
}
