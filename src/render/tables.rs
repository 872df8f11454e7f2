//! The tables every format shows, each built once from an [`Analysis`]: inputs and groups,
//! errors against the reference, cost, and the `[check]` results.

use super::sig;
use super::table::{Cell, Table};
use crate::analysis::{Analysis, CheckResult, CheckStatus, Finding};
use crate::spec::Quantity;

/// The inputs, derived groups, mode frequencies and resonance distances.
pub fn inputs(a: &Analysis) -> Table {
    let sc = &a.scenario;
    let p = &sc.params;
    let g = &sc.groups;
    let mut t = Table::new(&["quantity", "value"]);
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
        t.row(vec![k.into(), sig(v).into()]);
    }
    t
}

/// Per solver and quantity: max-abs, RMS and relative error against the reference.
pub fn errors(a: &Analysis) -> Table {
    let mut t = Table::new(&["solver", "quantity", "max-abs", "RMS", "relative"]);
    for c in &a.compared {
        for q in Quantity::ALL {
            let e = c.error.get(q);
            t.row(vec![
                c.run.id().as_str().into(),
                q.name().into(),
                sig(e.max_abs).into(),
                sig(e.rms).into(),
                sig(e.relative).into(),
            ]);
        }
    }
    t
}

/// Per solver: steps and right-hand-side evaluations (wall times are not a function of the
/// inputs, so they stay out of the reports; see `render::RUN_FILE`).
pub fn cost(a: &Analysis) -> Table {
    let mut t = Table::new(&["solver", "steps", "rhs evaluations"]);
    for r in a.runs() {
        let c = r.trajectory.cost;
        t.row(vec![
            r.id().as_str().into(),
            c.steps.to_string().into(),
            c.rhs_evals
                .map_or("-".to_string(), |n| n.to_string())
                .into(),
        ]);
    }
    t
}

/// Every convergence study: per solver, its levels (dt, substeps, error, observed order), the
/// self-convergence order, the extrapolated error and the finding; `None` when there are none.
pub fn convergence(a: &Analysis) -> Option<Table> {
    let mut t = Table::new(&[
        "solver",
        "dt [s]",
        "substeps",
        "error [rad]",
        "order",
        "self order",
        "extrapolated [rad]",
        "finding",
    ]);
    for c in &a.compared {
        let Some(s) = &c.convergence else { continue };
        for (i, l) in s.levels.iter().enumerate() {
            let last = i + 1 == s.levels.len();
            t.row(vec![
                if i == 0 { c.run.id().as_str() } else { "" }.into(),
                sig(l.dt_s).into(),
                l.substeps.map_or("-".into(), |n| n.to_string()).into(),
                sig(l.error).into(),
                l.order.map_or("-".into(), |o| format!("{o:.2}")).into(),
                if last {
                    s.self_order.map_or("-".into(), |o| format!("{o:.2}"))
                } else {
                    String::new()
                }
                .into(),
                if last {
                    s.extrapolated.as_ref().map_or("-".into(), |e| sig(e.error))
                } else {
                    String::new()
                }
                .into(),
                if last { finding_text(&s.finding) } else { "" }.into(),
            ]);
        }
    }
    (!t.rows.is_empty()).then_some(t)
}

/// A finding in a few words.
pub fn finding_text(f: &Finding) -> &'static str {
    match f {
        Finding::ToExact { .. } => "converges to the exact equations",
        Finding::ToSomethingElse { .. } => "converges to something else",
        Finding::WithinResolution => "within the reference's resolution",
        Finding::PreAsymptotic => "not yet asymptotic",
        Finding::NoConvergence => "does not converge",
    }
}

/// The text of a check's outcome.
pub fn status_text(r: &CheckResult) -> &'static str {
    match r.status {
        CheckStatus::Pass => "pass",
        CheckStatus::Fail => "FAIL",
        CheckStatus::NotRun => "not run",
    }
}

/// The `[check]` results, one row each; `scenario` adds the scenario's name as a first column.
pub fn checks(results: &[(&str, &CheckResult)], scenario: bool) -> Table {
    let mut header = vec![
        "solver", "quantity", "metric", "measured", "bound", "guards", "result",
    ];
    if scenario {
        header.insert(0, "scenario");
    }
    let mut t = Table::new(&header);
    for (name, r) in results {
        let class = match r.status {
            CheckStatus::Pass => "pass",
            CheckStatus::Fail => "fail",
            CheckStatus::NotRun => "skip",
        };
        let mut row: Vec<Cell> = vec![
            r.bound.solver.as_str().into(),
            r.bound.quantity.name().into(),
            r.bound.metric.name().into(),
            r.measured.map_or("-".to_string(), sig).into(),
            r.bound.text().into(),
            r.guards.into(),
            Cell::with_class(status_text(r), class),
        ];
        if scenario {
            row.insert(0, (*name).into());
        }
        t.row(row);
    }
    t
}
