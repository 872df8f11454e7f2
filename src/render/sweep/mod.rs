//! A sweep's folder contents, as pure functions of the sweep and its sorted rows: summary.json,
//! report.md and report.html (in the scenario report's style) and the figures of
//! [`figures`]. Every number stated comes from [`crate::sweep::summary`]; nothing here is
//! timed or dated, so the same sweep renders the same bytes whether it ran whole, resumed or
//! as merged shards.

pub mod figures;

use std::fmt::Write as _;

use serde_json::{Value, json};

use crate::render::table::{Cell, Table};
use crate::render::{html_head, sig, xml};
use crate::spec::Metric;
use crate::sweep::summary::{DOMAIN_LARGE, DOMAIN_SMALL, Entry, Region, Summary, THRESHOLDS};
use crate::sweep::{Row, Status, Sweep, Target};

/// At most this many refused or failed rows are listed in a report (all are in points.csv);
/// the caller reads them again from points.csv.
pub const MAX_LISTED: usize = 30;

/// A report's input: every row's [`Entry`], sorted by point and solver, and the first
/// [`MAX_LISTED`] refused or failed rows in full.
#[derive(Clone, Copy, Debug)]
pub struct Rows<'r> {
    pub entries: &'r [Entry],
    pub listed: &'r [Row],
}

/// summary.json: the sweep, its axes, counts by status and what the summary states.
pub fn summary_value(sweep: &Sweep, summary: &Summary) -> Value {
    json!({
        "sweep": sweep,
        "set": sweep.set.iter().map(|(k, v)| (k.clone(), toml_json(v))).collect::<serde_json::Map<_, _>>(),
        "summary": summary,
        "domain_rule": domain_rule(),
        "thresholds": THRESHOLDS,
    })
}

fn toml_json(v: &toml::Value) -> Value {
    serde_json::to_value(v).unwrap_or(Value::Null)
}

fn domain_rule() -> String {
    format!(
        "eq. (25) read as eps >= {DOMAIN_LARGE}, omega_n^2 >= {DOMAIN_LARGE}, and gamma, \
         Omega^2, delta, sigma <= {DOMAIN_SMALL} (one decade from 1; mu is free)"
    )
}

/// The figures' file names and contents.
fn figure_files(sweep: &Sweep, rows: &[Entry], summary: &Summary) -> Vec<(String, String)> {
    if sweep.axes.len() == 1 {
        return vec![("errors.svg".into(), figures::curves(sweep, rows, summary))];
    }
    let range = figures::colour_range(rows);
    sweep
        .solvers
        .iter()
        .map(|&id| {
            (
                format!("map-{id}.svg"),
                figures::map(sweep, rows, id, range),
            )
        })
        .collect()
}

/// Every file of the sweep's report.
pub fn files(sweep: &Sweep, rows: Rows, summary: &Summary) -> Vec<(String, Vec<u8>)> {
    let figs = figure_files(sweep, rows.entries, summary);
    let mut out = vec![(
        "summary.json".to_string(),
        format!(
            "{}\n",
            serde_json::to_string_pretty(&summary_value(sweep, summary)).expect("serializable")
        )
        .into_bytes(),
    )];
    out.push((
        "report.md".into(),
        markdown(sweep, rows, summary, &figs).into_bytes(),
    ));
    out.push((
        "report.html".into(),
        html(sweep, rows, summary, &figs).into_bytes(),
    ));
    out.extend(figs.into_iter().map(|(n, s)| (n, s.into_bytes())));
    out
}

fn at_text(at: &[(String, f64)]) -> String {
    if at.is_empty() {
        "all points".into()
    } else {
        at.iter()
            .map(|(k, v)| format!("{k} = {}", sig(*v)))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

fn ranges_text(r: &Region) -> String {
    if r.ranges.is_empty() {
        return "nowhere".into();
    }
    r.ranges
        .iter()
        .map(|(a, b)| {
            if a == b {
                sig(*a)
            } else {
                format!("{} to {}", sig(*a), sig(*b))
            }
        })
        .collect::<Vec<_>>()
        .join("; ")
}

/// One verdict sentence per solver.
pub fn verdicts(sweep: &Sweep, summary: &Summary) -> Vec<String> {
    let x = &sweep.axes[0].name;
    summary
        .solvers
        .iter()
        .map(|s| {
            let ok = s.counts.get(&Status::Ok).copied().unwrap_or(0);
            let within: usize = s
                .regions
                .iter()
                .filter(|r| r.threshold == THRESHOLDS[0])
                .map(|r| r.within)
                .sum();
            let slopes: Vec<f64> = s.slopes.iter().filter_map(|sl| sl.slope).collect();
            let slope = match slopes.len() {
                0 => String::new(),
                1 => format!("; fitted log-log slope along {x}: {:.2}", slopes[0]),
                n => {
                    let lo = slopes.iter().copied().fold(f64::INFINITY, f64::min);
                    let hi = slopes.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                    if format!("{lo:.2}") == format!("{hi:.2}") {
                        format!("; fitted log-log slope along {x}: {lo:.2} on all its {n} lines")
                    } else {
                        format!(
                        "; fitted log-log slopes along {x} from {lo:.2} to {hi:.2} over its {n} \
                         lines (the slopes table gives each)"
                        )
                    }
                }
            };
            let range = match (s.min, s.max) {
                (Some(a), Some(b)) => format!("; error from {} to {}", sig(a), sig(b)),
                _ => String::new(),
            };
            format!(
                "{}: ok at {ok} of {} points, within {} at {within}{range}{slope}.",
                s.solver,
                summary.points,
                figures::threshold_label(sweep.metric, THRESHOLDS[0]),
            )
        })
        .collect()
}

fn axes_table(sweep: &Sweep) -> Table {
    let mut t = Table::new(&["axis", "sets", "values", "scale"]);
    for a in &sweep.axes {
        let sets = match &a.target {
            Target::Keys(ks) => ks.join(", "),
            Target::Group(g) => format!("group {g}: {}", g.keys().join(", ")),
        };
        let values: Vec<String> = a.coords.iter().map(|v| sig(*v)).collect();
        t.row(vec![
            Cell::from(a.name.clone()),
            Cell::from(sets),
            Cell::from(values.join(", ")),
            Cell::from(if a.log { "log" } else { "linear" }),
        ]);
    }
    t
}

fn counts_table(summary: &Summary) -> Table {
    let mut t = Table::new(&[
        "solver",
        "ok",
        "refused",
        "failed",
        "min error",
        "max error",
    ]);
    for s in &summary.solvers {
        let c = |st| s.counts.get(&st).copied().unwrap_or(0).to_string();
        t.row(vec![
            Cell::from(s.solver.to_string()),
            Cell::from(c(Status::Ok)),
            Cell::from(c(Status::Refused)),
            Cell::from(c(Status::Failed)),
            Cell::from(s.min.map_or("n/a".into(), sig)),
            Cell::from(s.max.map_or("n/a".into(), sig)),
        ]);
    }
    t
}

fn slopes_table(sweep: &Sweep, summary: &Summary) -> Table {
    let x = &sweep.axes[0].name;
    let mut t = Table::new(&[
        "solver",
        "at",
        &format!("slope in {x}"),
        "points fitted",
        &format!("{x} range"),
    ]);
    for s in &summary.solvers {
        for sl in &s.slopes {
            t.row(vec![
                Cell::from(s.solver.to_string()),
                Cell::from(at_text(&sl.at)),
                Cell::from(sl.slope.map_or("n/a".into(), |v| format!("{v:.3}"))),
                Cell::from(sl.points.to_string()),
                Cell::from(if sl.points == 0 {
                    "n/a".into()
                } else {
                    format!("{} to {}", sig(sl.from), sig(sl.to))
                }),
            ]);
        }
    }
    t
}

fn regions_table(sweep: &Sweep, summary: &Summary) -> Table {
    let x = &sweep.axes[0].name;
    let h: Vec<String> = THRESHOLDS
        .iter()
        .map(|t| {
            format!(
                "{x} where error <= {}",
                figures::threshold_label(sweep.metric, *t)
            )
        })
        .collect();
    let mut t = Table::new(&["solver", "at", &h[0], &h[1]]);
    for s in &summary.solvers {
        for pair in s.regions.chunks(THRESHOLDS.len()) {
            t.row(vec![
                Cell::from(s.solver.to_string()),
                Cell::from(at_text(&pair[0].at)),
                Cell::from(format!(
                    "{} ({} of {})",
                    ranges_text(&pair[0]),
                    pair[0].within,
                    pair[0].of
                )),
                Cell::from(format!(
                    "{} ({} of {})",
                    ranges_text(&pair[1]),
                    pair[1].within,
                    pair[1].of
                )),
            ]);
        }
    }
    t
}

/// The refused and failed rows, the first [`MAX_LISTED`] of them; and how many there are.
fn not_ok_table(sweep: &Sweep, rows: Rows) -> (Table, usize) {
    let mut t = Table::new(&["point", "coordinates", "solver", "status", "message"]);
    let count = rows
        .entries
        .iter()
        .filter(|r| r.status != Status::Ok)
        .count();
    for r in rows.listed.iter().take(MAX_LISTED) {
        let coords: Vec<String> = sweep
            .axes
            .iter()
            .zip(&r.coords)
            .map(|(a, v)| format!("{} = {}", a.name, sig(*v)))
            .collect();
        t.row(vec![
            Cell::from(r.point.to_string()),
            Cell::from(coords.join(", ")),
            Cell::from(r.solver.to_string()),
            Cell::with_class(r.status.to_string(), "fail"),
            Cell::from(r.message.clone()),
        ]);
    }
    (t, count)
}

fn intro(sweep: &Sweep, summary: &Summary) -> Vec<String> {
    let metric = match sweep.metric {
        Metric::Relative => {
            "relative: max |solver - reference| over the reference's amplitude max |quantity|"
        }
        Metric::MaxAbs => "max-abs: max |solver - reference|, rad",
        Metric::Rms => "rms: RMS of solver - reference over the samples, rad",
    };
    let mut v = vec![
        format!(
            "Base scenario {}, {} points, every one compared with the reference (DOP853 on \
             the exact equations) on the base's time grid.",
            sweep.base, summary.points
        ),
        format!("The value shown is the larger of the theta and phi errors, metric {metric}."),
        format!(
            "The paper's eq. (25) domain is given only as limits (eps, omega_n -> inf; gamma, \
             Omega, delta, sigma -> 0); this report reads it as {}. {} of {} points lie in it.",
            domain_rule().trim_start_matches("eq. (25) read as "),
            summary.in_domain,
            summary.points
        ),
    ];
    if !sweep.set.is_empty() {
        let set: Vec<String> = sweep
            .set
            .iter()
            .map(|(k, val)| format!("{k} = {val}"))
            .collect();
        v.push(format!("Set at every point: {}.", set.join(", ")));
    }
    v
}

fn markdown(sweep: &Sweep, rows: Rows, summary: &Summary, figs: &[(String, String)]) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# solidpend sweep: {}\n", sweep.name);
    if let Some(d) = &sweep.description {
        let _ = writeln!(s, "{d}\n");
    }
    for line in intro(sweep, summary) {
        let _ = writeln!(s, "{line}\n");
    }
    s.push_str("## Verdict\n\n");
    for v in verdicts(sweep, summary) {
        let _ = writeln!(s, "- {v}");
    }
    let _ = writeln!(s, "\n## Axes\n\n{}", axes_table(sweep).markdown());
    let _ = writeln!(
        s,
        "## Points by status\n\n{}",
        counts_table(summary).markdown()
    );
    s.push_str("## Figures\n\n");
    for (name, _) in figs {
        let _ = writeln!(s, "![{name}]({name})\n");
    }
    let _ = writeln!(
        s,
        "## Slopes\n\nLeast-squares slope of log10(error) against log10({}), over the ok points \
         of each line of the sweep (at least three).\n\n{}",
        sweep.axes[0].name,
        slopes_table(sweep, summary).markdown()
    );
    let _ = writeln!(
        s,
        "## Where the error stays small\n\n{}",
        regions_table(sweep, summary).markdown()
    );
    let (t, n) = not_ok_table(sweep, rows);
    let _ = writeln!(s, "## Refused and failed\n");
    if n == 0 {
        s.push_str("None: every solver ran at every point.\n\n");
    } else {
        let _ = writeln!(
            s,
            "{n} rows; the first {} are listed, all are in points.csv.\n\n{}",
            n.min(MAX_LISTED),
            t.markdown()
        );
    }
    s.push_str("## Files\n\n- points.csv: one row per point and solver\n- timing.csv: wall time per point and solver (not reproducible, so not in points.csv)\n- summary.json\n- sweep.json: the sweep file and base scenario this folder was made from\n");
    for (name, _) in figs {
        let _ = writeln!(s, "- {name}");
    }
    s
}

fn html(sweep: &Sweep, rows: Rows, summary: &Summary, figs: &[(String, String)]) -> String {
    let mut s = String::new();
    s.push_str(&html_head(&format!("solidpend sweep: {}", sweep.name), ""));
    let _ = writeln!(s, "<h1>solidpend sweep: {}</h1>", xml(&sweep.name));
    if let Some(d) = &sweep.description {
        let _ = writeln!(s, "<p>{}</p>", xml(d));
    }
    for line in intro(sweep, summary) {
        let _ = writeln!(s, "<p>{}</p>", xml(&line));
    }
    s.push_str("<h2 id=\"verdict\">Verdict</h2>\n<ul>\n");
    for v in verdicts(sweep, summary) {
        let _ = writeln!(s, "<li>{}</li>", xml(&v));
    }
    s.push_str("</ul>\n<h2 id=\"axes\">Axes</h2>\n");
    s.push_str(&axes_table(sweep).html());
    s.push_str("<h2 id=\"status\">Points by status</h2>\n");
    s.push_str(&counts_table(summary).html());
    s.push_str("<h2 id=\"figures\">Figures</h2>\n");
    for (name, _) in figs {
        let _ = writeln!(
            s,
            "<figure><img src=\"{0}\" alt=\"{0}\"/><figcaption><a href=\"{0}\">{0}</a></figcaption></figure>",
            xml(name)
        );
    }
    let _ = writeln!(
        s,
        "<h2 id=\"slopes\">Slopes</h2>\n<p>Least-squares slope of log10(error) against log10({}), over the ok points of each line of the sweep (at least three).</p>",
        xml(&sweep.axes[0].name)
    );
    s.push_str(&slopes_table(sweep, summary).html());
    s.push_str("<h2 id=\"regions\">Where the error stays small</h2>\n");
    s.push_str(&regions_table(sweep, summary).html());
    s.push_str("<h2 id=\"not-ok\">Refused and failed</h2>\n");
    let (t, n) = not_ok_table(sweep, rows);
    if n == 0 {
        s.push_str("<p>None: every solver ran at every point.</p>\n");
    } else {
        let _ = writeln!(
            s,
            "<p>{n} rows; the first {} are listed, all are in <a href=\"points.csv\">points.csv</a>.</p>",
            n.min(MAX_LISTED)
        );
        s.push_str(&t.html());
    }
    s.push_str("<h2 id=\"files\">Files</h2>\n<ul>\n");
    for name in ["points.csv", "timing.csv", "summary.json", "sweep.json"]
        .into_iter()
        .map(String::from)
        .chain(figs.iter().map(|(n, _)| n.clone()))
    {
        let _ = writeln!(s, "<li><a href=\"{0}\">{0}</a></li>", xml(&name));
    }
    s.push_str("</ul>\n</body>\n</html>\n");
    s
}

/// What `solidpend sweep` prints when it finishes.
pub fn console(sweep: &Sweep, summary: &Summary, folder: &str) -> String {
    let mut s = format!(
        "sweep {}: {} points, rows ok {}, refused {}, failed {}\n",
        sweep.name,
        summary.points,
        summary.counts.get(&Status::Ok).copied().unwrap_or(0),
        summary.counts.get(&Status::Refused).copied().unwrap_or(0),
        summary.counts.get(&Status::Failed).copied().unwrap_or(0),
    );
    for v in verdicts(sweep, summary) {
        let _ = writeln!(s, "  {v}");
    }
    let _ = writeln!(s, "  report: {folder}/report.html");
    s
}

#[cfg(test)]
mod tests {
    use crate::sweep::summary::fit;

    /// The slope fit recovers an exact power law.
    #[test]
    fn fit_recovers_a_power_law() {
        let pts: Vec<(f64, f64)> = [5.0, 10.0, 40.0, 300.0]
            .iter()
            .map(|&x: &f64| (x, 3.0 * x.powf(-1.5)))
            .collect();
        let s = fit(&pts).expect("four points");
        assert!((s + 1.5).abs() < 1e-12, "{s}");
    }
}
