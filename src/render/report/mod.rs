//! The comparison report written beside each scenario's CSV and summary.json: `report.md`,
//! `report.html` (the figures are the SVG files beside it, referenced, not copied; the
//! animation is plain inline JavaScript; nothing is fetched from elsewhere) and the figures
//! themselves. Every renderer here is pure and reads only the [`Analysis`].

mod figures;
mod html;
pub mod plot;
pub mod verdict;

use std::fmt::Write as _;

use super::tables;
use crate::analysis::Analysis;

pub use figures::outline;

/// The report's files: (name, bytes).
pub fn render(a: &Analysis) -> Vec<(String, Vec<u8>)> {
    let figures = figures::all(a);
    let md = markdown(a, &figures);
    let html = html::render(a, &figures);
    let mut files: Vec<(String, Vec<u8>)> = figures
        .into_iter()
        .map(|(name, svg)| (name, svg.into_bytes()))
        .collect();
    files.push(("report.md".into(), md.into_bytes()));
    files.push(("report.html".into(), html.into_bytes()));
    files
}

/// The `[check]` results of one scenario as a table, or `None` when it sets no bounds.
fn check_table(a: &Analysis) -> Option<super::table::Table> {
    let rows: Vec<(&str, &crate::analysis::CheckResult)> = a
        .checks
        .iter()
        .map(|r| (a.scenario.name.as_str(), r))
        .collect();
    (!rows.is_empty()).then(|| tables::checks(&rows, false))
}

const NO_CHECKS: &str = "No [check] bounds are set for this scenario.";
const RELATIVE: &str = "Relative is max-abs over the reference's max |quantity|.";
const CONVERGENCE: &str = "Every fixed-step solver rerun at dt/2, dt/4, ... (the engine with its substeps). \
    Error: the larger of the theta and phi max-abs errors against the reference; order: log2 of \
    the error ratio to the previous level; self order: from the differences between successive \
    levels alone, no reference needed; extrapolated: Richardson on the two finest levels at the \
    integer order nearest the self order. The reference's resolution is its own difference from \
    a rerun at 100x tighter tolerances (times 2), or 1e-11 of the angle amplitude if larger. A \
    solver converges to the exact equations when the extrapolation takes at least a factor 4 \
    off the finest level's error or reaches the resolution; converges to something else when \
    it does not, or when its levels agree with each other 1000x closer than with the \
    reference; is not yet asymptotic when its observed order still rises by more than 0.1; is \
    within the resolution when even its coarsest level is; and does not converge when the \
    differences between its levels do not shrink.";

fn markdown(a: &Analysis, figures: &[(String, String)]) -> String {
    let sc = &a.scenario;
    let mut s = format!("# solidpend report: {}\n\n", sc.name);
    if let Some(d) = &sc.description {
        let _ = writeln!(s, "{d}\n");
    }
    let _ = write!(s, "## Verdict\n\n{}\n\n", verdict::THRESHOLDS);
    for v in verdict::sentences(a) {
        let _ = writeln!(s, "- {v}");
    }
    s.push_str("\n## Inputs and derived groups\n\n");
    s.push_str(&tables::inputs(a).markdown());
    s.push_str("\n### Warnings\n\n");
    if a.warnings.is_empty() {
        s.push_str("None.\n");
    }
    for w in &a.warnings {
        let _ = writeln!(s, "- {}", w.message);
    }
    let _ = write!(s, "\n## Errors against the reference\n\n{RELATIVE}\n\n");
    s.push_str(&tables::errors(a).markdown());
    if let Some(t) = tables::convergence(a) {
        let _ = write!(s, "\n## Convergence\n\n{CONVERGENCE}\n\n");
        s.push_str(&t.markdown());
    }
    s.push_str("\n## Cost\n\n");
    s.push_str(&tables::cost(a).markdown());
    s.push_str("\n## Checks\n\n");
    match check_table(a) {
        Some(t) => s.push_str(&t.markdown()),
        None => {
            let _ = writeln!(s, "{NO_CHECKS}");
        }
    }
    s.push_str("\n## Figures\n\n");
    for (name, _) in figures {
        let _ = writeln!(s, "![{name}]({name})\n");
    }
    s
}
