//! The index across scenarios, written beside their folders when `run` is given several:
//! `index.md` and `index.html` with, per scenario, a solver x quantity grid coloured by
//! verdict (the relative error, and the `[check]` bound where one is set) and a link to its
//! report; and, for the paper's rods (scenarios named `paper-h<N>`), the overlays the paper
//! draws across h: theta(tau) and phi(tau) (its Figs 2-5) and the phase portraits (its Figs
//! 6-11), the physics beside the paper's own ODE.

use std::fmt::Write as _;

use super::report::plot::{Curve, Panel, svg};
use super::style::{self, Style};
use super::table::{Cell, Table};
use super::tables;
use super::{sig, xml};
use crate::analysis::{Analysis, CheckStatus, Class};
use crate::spec::{Quantity, SolverId};

/// The index's files: (name, bytes).
pub fn render(analyses: &[&Analysis]) -> Vec<(String, Vec<u8>)> {
    let rods = paper_rods(analyses);
    let mut figures = Vec::new();
    if rods.len() >= 2 {
        figures.push(("index-overlay.svg".to_string(), overlay(&rods, false)));
        figures.push(("index-phase.svg".to_string(), overlay(&rods, true)));
    }
    let grids: Vec<(&Analysis, Table)> = analyses.iter().map(|a| (*a, grid(a))).collect();
    let mut md = String::from("# solidpend: every scenario\n\n");
    let _ = writeln!(md, "{LEGEND}\n");
    let mut html = String::from(
        "<!DOCTYPE html>\n<html xmlns=\"http://www.w3.org/1999/xhtml\" lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n\
         <title>solidpend: every scenario</title>\n<style>body{font-family:sans-serif;max-width:1250px;margin:1em auto;padding:0 1em}\
         table{border-collapse:collapse;margin:.5em 0}td,th{border:1px solid #bbb;padding:2px 8px;text-align:right}\
         td.text,th.text{text-align:left}td.agrees{background:#d9f0d9}td.approximates{background:#fbefc9}\
         td.disagrees{background:#f6d0d0}img{max-width:100%;height:auto}</style>\n</head>\n<body>\n\
         <h1>solidpend: every scenario</h1>\n",
    );
    let _ = writeln!(html, "<p>{}</p>", xml(LEGEND));
    for (a, t) in &grids {
        let name = &a.scenario.name;
        let _ = writeln!(md, "## [{name}]({name}/report.md)\n");
        let _ = writeln!(
            html,
            "<h2><a href=\"{0}/report.html\">{0}</a></h2>",
            xml(name)
        );
        if let Some(d) = &a.scenario.description {
            let _ = writeln!(md, "{d}\n");
            let _ = writeln!(html, "<p>{}</p>", xml(d));
        }
        md.push_str(&t.markdown());
        md.push('\n');
        html.push_str(&t.html());
    }
    if !figures.is_empty() {
        let names: Vec<&str> = rods.iter().map(|a| a.scenario.name.as_str()).collect();
        let text = format!(
            "The paper's rods ({}) overlaid: the physics (the reference, solid) and the paper's \
             own ODE (dashed), one colour per h. index-overlay.svg: theta and phi against \
             tau, as the paper's Figs 2-5; index-phase.svg: the phase portraits, as its Figs \
             6-11.",
            names.join(", ")
        );
        let _ = writeln!(md, "## The paper's rods across h\n\n{text}\n");
        let _ = writeln!(
            html,
            "<h2>The paper's rods across h</h2>\n<p>{}</p>",
            xml(&text)
        );
        // The claims ledger (`solidpend claims claims/paper.toml`, into the same folder).
        let ledger = "Whether the paper's statements about these rods hold, claim by claim, in \
             the physics, in its ODE and in its printed series";
        let _ = writeln!(
            md,
            "{ledger}: the claims ledger [claims-paper/claims.md](claims-paper/claims.md) \
             (`solidpend claims claims/paper.toml` writes it into the same folder).\n"
        );
        let _ = writeln!(
            html,
            "<p>{}: the claims ledger <a href=\"claims-paper/claims.html\">claims-paper</a> \
             (<code>solidpend claims claims/paper.toml</code> writes it into the same folder).</p>",
            xml(ledger)
        );
        for (f, _) in &figures {
            let _ = writeln!(md, "![{f}]({f})\n");
            let _ = writeln!(html, "<figure><img src=\"{f}\" alt=\"{f}\"/></figure>");
        }
    }
    html.push_str("</body>\n</html>\n");
    let mut files: Vec<(String, Vec<u8>)> = figures
        .into_iter()
        .map(|(n, s)| (n, s.into_bytes()))
        .collect();
    files.push(("index.md".into(), md.into_bytes()));
    files.push(("index.html".into(), html.into_bytes()));
    files
}

const LEGEND: &str = "Each cell is a solver's max-abs error relative to the reference's amplitude of that \
    quantity: green below 1e-3 (agrees), yellow below 5e-2 (approximates), red above \
    (disagrees), as in the reports' verdicts; a [check] bound on it follows in brackets, with its \
    result when it did not pass. Each \
    scenario's name links its report.";

/// The solver x quantity grid of one scenario.
fn grid(a: &Analysis) -> Table {
    let mut header = vec!["solver"];
    header.extend(Quantity::ALL.map(Quantity::name));
    let mut t = Table::new(&header);
    for c in &a.compared {
        let mut row: Vec<Cell> = vec![c.run.id().as_str().into()];
        for q in Quantity::ALL {
            let rel = c.error.get(q).relative;
            let class = Class::of(rel).name();
            // A bound that did not pass says so beside it: a grid that showed a vacuous bound
            // as if it held would hide what `check` reports.
            let bound = a
                .checks
                .iter()
                .find(|r| r.bound.solver == c.run.id() && r.bound.quantity == q)
                .map(|r| match r.status {
                    CheckStatus::Pass => format!(" [{} {}]", r.bound.metric, r.bound.text()),
                    _ => format!(
                        " [{} {}: {}]",
                        r.bound.metric,
                        r.bound.text(),
                        tables::status_text(r)
                    ),
                })
                .unwrap_or_default();
            row.push(Cell::with_class(format!("{}{bound}", sig(rel)), class));
        }
        t.row(row);
    }
    t
}

/// The scenarios named `paper-h<N>`, in increasing h.
fn paper_rods<'a>(analyses: &[&'a Analysis]) -> Vec<&'a Analysis> {
    let mut rods: Vec<&Analysis> = analyses
        .iter()
        .copied()
        .filter(|a| {
            a.scenario
                .name
                .strip_prefix("paper-h")
                .is_some_and(|n| !n.is_empty() && n.chars().all(|c| c.is_ascii_digit()))
        })
        .collect();
    rods.sort_by(|a, b| a.scenario.params.h.total_cmp(&b.scenario.params.h));
    rods
}

/// theta and phi against tau (or, with `phase`, the phase portraits) of every rod: the
/// reference solid, the paper's ODE dashed, one colour per rod.
fn overlay(rods: &[&Analysis], phase: bool) -> String {
    let panels: Vec<Panel> = Quantity::ANGLES
        .iter()
        .map(|&q| {
            let mut curves = Vec::new();
            for (i, a) in rods.iter().enumerate() {
                let w = a.scenario.params.omega;
                let colour = style::plain(i + 1).rgb;
                let mut runs = vec![(&a.reference.shown, "physics", None)];
                if let Some(c) = a.find(SolverId::PaperOde) {
                    runs.push((&c.run.shown, "paper's ODE", Some("8 4")));
                }
                for (t, what, dash) in runs {
                    let j = q.index();
                    curves.push(Curve {
                        name: format!("h = {} m, {what}", a.scenario.params.h),
                        points: t
                            .rows
                            .iter()
                            .map(|r| {
                                if phase {
                                    (r.state[j], r.state[j + 2])
                                } else {
                                    (w * r.t, r.state[j])
                                }
                            })
                            .collect(),
                        style: Style {
                            // Distinct colours for the dashed twin, so dashes attach by colour.
                            rgb: if dash.is_some() {
                                (colour.0 / 2 + 100, colour.1 / 2 + 100, colour.2 / 2 + 100)
                            } else {
                                colour
                            },
                            dash,
                            width: 2,
                            layer: u8::from(dash.is_none()),
                        },
                    });
                }
            }
            let unit = q.unit();
            if phase {
                Panel::new(
                    &format!("phase portrait of {q}"),
                    &format!("{q} [{unit}]"),
                    &format!("{q}' [rad/s]"),
                    curves,
                )
            } else {
                Panel::new(
                    &format!("{q} against tau"),
                    "tau",
                    &format!("{q} [{unit}]"),
                    curves,
                )
            }
        })
        .collect();
    svg(&panels, 2, (1300, 520))
}
