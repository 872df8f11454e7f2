//! The comparison report written beside each scenario's CSV and summary.json: `report.md`,
//! `report.html` (the figures are the SVG files beside it, referenced, not copied; the
//! animation is plain inline JavaScript; nothing is fetched from elsewhere) and the figures
//! themselves. Every renderer here is pure and reads only the [`Analysis`].

pub mod engines;
mod figures;
mod html;
pub mod plot;
pub mod verdict;

use std::fmt::Write as _;

use super::tables;
use crate::analysis::Analysis;

pub use figures::outline;

/// The report's files: (name, bytes). `data` names the other files of the folder (CSV,
/// summary.json, run.json), which the report links.
pub fn render(a: &Analysis, data: &[String]) -> Vec<(String, Vec<u8>)> {
    let figures = figures::all(a);
    let md = markdown(a, &figures, data);
    let html = html::render(a, &figures, data);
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

/// The sections, in order: (anchor, title).
const SECTIONS: [(&str, &str); 11] = [
    ("verdict", "Verdict"),
    ("errata", "The paper's errata, measured"),
    ("inputs", "Inputs and derived groups"),
    ("initial", "Initial state and solvers"),
    ("errors", "Errors against the reference"),
    ("engines", "Engines against each other"),
    ("convergence", "Convergence"),
    ("cost", "Cost"),
    ("checks", "Checks"),
    ("figures", "Figures"),
    ("files", "Files"),
];

/// Whether the optional section `anchor` has content in this report.
fn shown(a: &Analysis, anchor: &str) -> bool {
    match anchor {
        "convergence" => tables::convergence(a).is_some(),
        "errata" => !verdict::errata(a).is_empty(),
        // Shown whenever an engine ran, if only to say it had no partner: a missing section
        // would hide that the cross-check did not happen. Without engines it says nothing.
        "engines" => !a.engines.solvers.is_empty(),
        _ => true,
    }
}

/// What each figure shows, and which figure of the paper it corresponds to.
pub fn caption(file: &str) -> &'static str {
    match file {
        "setup.svg" => {
            "The setup at t = 0 in metres (Y up), like the paper's Fig. 1. Left, the whole pendulum to scale (where h is much larger than l, a and b, the string and the ellipse are too small to see there); right, the region around the anchor, also to scale: the ellipse, the string O1-O2, the top of the body, and the downward verticals at O1 and O2 from which theta and phi are measured."
        }
        "timeseries.svg" => {
            "theta, phi, theta' and phi' against tau = w t, every solver overlaid: the quantities of the paper's Figs 2-5."
        }
        "phase.svg" => {
            "Phase portraits, theta' against theta and phi' against phi: the paper's Figs 6-11."
        }
        "errors.svg" => {
            "Each solver's |difference| from the reference in each quantity, on decades; exact zeros (at t = 0) are left out."
        }
        "diagnostics.svg" => {
            "The taut-string model's tension at each ODE solver's state (T = 0 marked), the engine's own tension against the model's, the energy-work residual |E - E0 - W|, and the engine's string-length drift."
        }
        "convergence.svg" => {
            "Each convergence study's levels: the error against dt, with slope guides of orders 1, 2 and 4, and against the work (right-hand-side evaluations for the RK4 solvers, steps for the engine), one marker per level. Wall times stay out of the report (they are in run.json; solidpend convergence plots them)."
        }
        _ => "",
    }
}

fn markdown(a: &Analysis, figures: &[(String, String)], data: &[String]) -> String {
    let sc = &a.scenario;
    let mut s = format!("# solidpend report: {}\n\n", sc.name);
    if let Some(d) = &sc.description {
        let _ = writeln!(s, "{d}\n");
    }
    let _ = writeln!(
        s,
        "solidpend {}. The command, date and wall times of this run are in run.json.\n",
        env!("CARGO_PKG_VERSION")
    );
    for (anchor, title) in SECTIONS {
        if shown(a, anchor) {
            let slug: String = title
                .to_lowercase()
                .chars()
                .filter(|c| c.is_alphanumeric() || *c == ' ' || *c == '-')
                .collect();
            let _ = writeln!(s, "- [{title}](#{})", slug.replace(' ', "-"));
        }
    }
    s.push('\n');
    let _ = write!(s, "## Verdict\n\n{}\n\n", verdict::THRESHOLDS);
    for v in verdict::sentences(a) {
        let _ = writeln!(s, "- {v}");
    }
    let errata = verdict::errata(a);
    if !errata.is_empty() {
        s.push_str("\n## The paper's errata, measured\n\n");
        for e in &errata {
            let _ = writeln!(s, "- {e}");
        }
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
    s.push_str("\n## Initial state and solvers\n\n");
    s.push_str(&tables::initial(a).markdown());
    s.push('\n');
    s.push_str(&tables::settings(a).markdown());
    let _ = write!(s, "\n## Errors against the reference\n\n{RELATIVE}\n\n");
    s.push_str(&tables::errors(a).markdown());
    if shown(a, "engines") {
        let _ = write!(
            s,
            "\n## Engines against each other\n\n{}\n\n",
            engines::INTRO
        );
        if let Some(t) = engines::table(&a.engines) {
            s.push_str(&t.markdown());
            s.push('\n');
        }
        for v in engines::sentences(&a.engines) {
            let _ = writeln!(s, "- {v}");
        }
        if let Some(t) = engines::energy_table(&a.engines) {
            let _ = write!(s, "\n{}\n\n", engines::ENERGY);
            s.push_str(&t.markdown());
        }
    }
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
        let _ = writeln!(s, "![{name}]({name})\n\n{name}: {}\n", caption(name));
    }
    s.push_str("## Files\n\n");
    for name in data.iter().chain(figures.iter().map(|(n, _)| n)) {
        let _ = writeln!(s, "- [{name}]({name})");
    }
    s
}
