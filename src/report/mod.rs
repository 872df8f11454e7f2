//! The comparison report written beside each scenario's CSV and summary.json: `report.md`,
//! a self-contained `report.html` (SVG inline, an animation in plain inline JavaScript,
//! nothing fetched), and the figures as SVG files. Every renderer here is pure; the files are
//! written by `output::write_scenario`.

mod figures;
mod html;
pub mod plot;
pub mod verdict;

use std::fmt::Write as _;

use crate::check;
use crate::compare::QUANTITIES;
use crate::run::Outcome;

pub use figures::outline;

/// The report's files: (name, bytes).
pub fn render(outcome: &Outcome) -> Vec<(String, Vec<u8>)> {
    let figures = figures::all(outcome);
    let md = markdown(outcome, &figures);
    let html = html::render(outcome, &figures);
    let mut files: Vec<(String, Vec<u8>)> = figures
        .into_iter()
        .map(|(name, svg)| (name, svg.into_bytes()))
        .collect();
    files.push(("report.md".into(), md.into_bytes()));
    files.push(("report.html".into(), html.into_bytes()));
    files
}

/// A number to 3 significant digits: plain between 0.01 and 10^4, scientific outside.
pub fn sig(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if !v.is_finite() {
        "n/a".into()
    } else if (1e-2..1e4).contains(&v.abs()) {
        let decimals = (2 - v.abs().log10().floor() as i32).max(0) as usize;
        format!("{v:.decimals$}")
    } else {
        format!("{v:.2e}")
    }
}

/// The inputs, derived groups and warnings as a Markdown table and list.
pub fn inputs_table(outcome: &Outcome) -> String {
    let sc = &outcome.prepared.scenario;
    let p = &sc.params;
    let g = &sc.groups;
    let mut s = String::from("| quantity | value |\n|---|---|\n");
    let rows = [
        ("g [m/s^2]", p.g),
        ("l [m]", p.l),
        ("h [m]", p.h),
        ("m [kg]", p.m),
        ("J [kg m^2]", p.j),
        ("a [m]", p.a),
        ("b [m]", p.b),
        ("w [rad/s]", p.omega),
        ("eps = h/l", g.eps),
        ("delta = a/h", g.delta),
        ("sigma = b/h", g.sigma),
        ("mu", g.mu),
        ("gamma", g.gamma),
        ("omega_n", g.omega_n()),
        ("Omega", g.big_omega()),
        ("nu_slow", g.nu_slow),
        ("nu_fast", g.nu_fast),
        ("D1", g.resonance[0]),
        ("D2", g.resonance[1]),
        ("D3", g.resonance[2]),
    ];
    for (k, v) in rows {
        let _ = writeln!(s, "| {k} | {} |", sig(v));
    }
    s
}

/// Per solver and quantity: max-abs, RMS and relative error against the reference.
pub fn error_table(outcome: &Outcome) -> String {
    let mut s =
        String::from("| solver | quantity | max-abs | RMS | relative |\n|---|---|---|---|---|\n");
    for r in &outcome.runs[1..] {
        let e = r.error.expect("not the reference");
        for (q, name) in QUANTITIES.iter().enumerate() {
            let d = e.0[q];
            let amp = verdict::amplitude(outcome, q);
            let _ = writeln!(
                s,
                "| {} | {name} | {} | {} | {} |",
                r.spec.id(),
                sig(d.max_abs),
                sig(d.rms),
                sig(d.max_abs / amp)
            );
        }
    }
    s
}

/// Per solver: wall time, steps, right-hand-side evaluations.
pub fn cost_table(outcome: &Outcome) -> String {
    let mut s =
        String::from("| solver | wall time [s] | steps | rhs evaluations |\n|---|---|---|---|\n");
    for r in &outcome.runs {
        let c = r.trajectory.cost;
        let evals = c.rhs_evals.map_or("-".to_string(), |n| n.to_string());
        let _ = writeln!(
            s,
            "| {} | {:.4} | {} | {evals} |",
            r.spec.id(),
            c.wall_s,
            c.steps
        );
    }
    s
}

/// The `[check]` bounds and their outcome.
pub fn check_table(outcome: &Outcome) -> String {
    let results = check::evaluate(outcome);
    if results.is_empty() {
        return "No `[check]` bounds are set for this scenario.\n".into();
    }
    let mut s = String::from(
        "| solver | quantity | metric | measured | bound | result |\n|---|---|---|---|---|---|\n",
    );
    for r in results {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} |",
            r.solver,
            r.quantity,
            r.metric.name(),
            sig(r.measured),
            r.bound_text(),
            if r.pass { "pass" } else { "FAIL" }
        );
    }
    s
}

fn markdown(outcome: &Outcome, figures: &[(String, String)]) -> String {
    let sc = &outcome.prepared.scenario;
    let mut s = format!("# solidpend report: {}\n\n", sc.name);
    if let Some(d) = &sc.description {
        let _ = writeln!(s, "{d}\n");
    }
    s.push_str("## Verdict\n\n");
    for v in verdict::sentences(outcome) {
        let _ = writeln!(s, "- {v}");
    }
    s.push_str("\n## Inputs and derived groups\n\n");
    s.push_str(&inputs_table(outcome));
    s.push_str("\n### Warnings\n\n");
    if outcome.warnings.is_empty() {
        s.push_str("None.\n");
    }
    for w in &outcome.warnings {
        let _ = writeln!(s, "- {}", w.message);
    }
    s.push_str("\n## Errors against the reference\n\nRelative is max-abs over the reference's max |quantity|.\n\n");
    s.push_str(&error_table(outcome));
    s.push_str("\n## Cost\n\n");
    s.push_str(&cost_table(outcome));
    s.push_str("\n## Checks\n\n");
    s.push_str(&check_table(outcome));
    s.push_str("\n## Figures\n\n");
    for (name, _) in figures {
        let _ = writeln!(s, "![{name}]({name})\n");
    }
    s
}
