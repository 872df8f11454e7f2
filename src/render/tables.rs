//! The tables every format shows, each built once from an [`Analysis`]: inputs and groups,
//! errors against the reference, cost, and the `[check]` results.

use super::sig;
use super::table::{Cell, Table};
use crate::analysis::{Analysis, CheckResult, CheckStatus, Finding};
use crate::spec::{FormulaSpec, Interpolation, Quantity, SolverSpec};

/// The inputs at full precision (the shortest decimal that reads back to the same number),
/// then the derived groups, mode frequencies and resonance distances with their definitions
/// and units.
pub fn inputs(a: &Analysis) -> Table {
    let sc = &a.scenario;
    let p = &sc.params;
    let g = &sc.groups;
    let mut t = Table::new(&["quantity", "value", "unit", "definition"]);
    let exact = |v: f64| ryu::Buffer::new().format(v).to_string();
    let inputs = [
        ("g", p.g, "m/s^2", "gravity"),
        ("l", p.l, "m", "string length |O1 O2|"),
        ("h", p.h, "m", "|O2 C|, string end to centre of mass"),
        ("m", p.m, "kg", "body mass"),
        ("J", p.j, "kg m^2", "moment of inertia about C"),
        (
            "a",
            p.a,
            "m",
            "horizontal semi-axis of the anchor's ellipse",
        ),
        ("b", p.b, "m", "vertical semi-axis"),
        ("w", p.omega, "rad/s", "the anchor's angular rate"),
    ];
    for (k, v, unit, what) in inputs {
        t.row(vec![k.into(), exact(v).into(), unit.into(), what.into()]);
    }
    let groups = [
        ("eps", g.eps, "h/l: the paper's large parameter"),
        ("delta", g.delta, "a/h: horizontal forcing"),
        ("sigma", g.sigma, "b/h: vertical forcing"),
        ("mu", g.mu, "h^2/(h^2 + J/m), in (0, 1)"),
        ("gamma", g.gamma, "l^2/(h^2 + J/m) = mu/eps^2"),
        (
            "omega_n",
            g.omega_n(),
            "sqrt(g/l)/w: string pendulum over forcing frequency",
        ),
        (
            "Omega",
            g.big_omega(),
            "sqrt(g h/(h^2 + J/m))/w: body pendulum over forcing",
        ),
        ("nu_slow", g.nu_slow, "slow linear mode frequency over w"),
        ("nu_fast", g.nu_fast, "fast linear mode frequency over w"),
        (
            "D1",
            g.resonance[0],
            "(omega_n^2 - 1)(Omega^2 - 1) - mu: 0 at resonance with n = 1",
        ),
        ("D2", g.resonance[1], "(omega_n^2 - 4)(Omega^2 - 4) - 16 mu"),
        ("D3", g.resonance[2], "(omega_n^2 - 9)(Omega^2 - 9) - 81 mu"),
    ];
    for (k, v, what) in groups {
        t.row(vec![k.into(), sig(v).into(), "1".into(), what.into()]);
    }
    t
}

/// A formula as one line: theta, phi, the rates when given, then every `let`.
pub fn formula_text(f: &FormulaSpec) -> String {
    let mut parts = vec![format!("theta = {}", f.theta), format!("phi = {}", f.phi)];
    if let Some(d) = &f.theta_dot {
        parts.push(format!("theta_dot = {d}"));
    }
    if let Some(d) = &f.phi_dot {
        parts.push(format!("phi_dot = {d}"));
    }
    parts.extend(
        f.lets
            .iter()
            .map(|l| format!("{} = {}", l.name, l.expression)),
    );
    parts.join("; ")
}

/// Every solver's settings.
pub fn settings(a: &Analysis) -> Table {
    let mut t = Table::new(&["solver", "kind", "settings"]);
    for r in a.runs() {
        let (kind, what) = match &r.spec {
            SolverSpec::Reference(tol) => (
                "DOP853, adaptive",
                format!("rtol {:e}, atol {:e}", tol.rtol, tol.atol),
            ),
            SolverSpec::FixedStep { dt_s, .. } => ("RK4, fixed step", format!("dt {dt_s:e} s")),
            SolverSpec::Engine(c) => (
                c.engine.kind(),
                match c.engine {
                    crate::spec::EngineName::Mujoco => format!(
                        "dt {:e} s, {} integrator, generalized coordinates",
                        c.dt_s, c.integrator
                    ),
                    // `double-precision` Box2D: f64 world positions, everything else f32.
                    crate::spec::EngineName::Box2d => format!(
                        "dt {:e} s, {} substeps, {} string, f32 velocities and rotations \
                         (f64 positions)",
                        c.dt_s, c.substeps, c.string
                    ),
                    _ => format!(
                        "dt {:e} s, {} substeps, {} string, {} precision",
                        c.dt_s, c.substeps, c.string, c.precision
                    ),
                },
            ),
            SolverSpec::Series(s) => (
                "closed-form series",
                match s.variant {
                    crate::spec::SeriesVariant::SmallForcing => format!("order {}", s.order),
                    _ => "as in docs/series.md".into(),
                },
            ),
            SolverSpec::Formula(f) => ("formula (the scenario's)", formula_text(f.as_ref())),
            SolverSpec::Imported(i) => (
                "imported trajectory",
                format!(
                    "{} (SHA-256 {}), {} rows, time {}, angles in {}, {}",
                    i.file,
                    i.sha256,
                    i.rows,
                    i.time,
                    i.angles,
                    match i.interpolation {
                        Interpolation::Exact => "on the sample grid as given".to_string(),
                        m => format!("interpolated: {}", m.describe()),
                    }
                ),
            ),
        };
        t.row(vec![r.id().as_str().into(), kind.into(), what.into()]);
    }
    t
}

/// The state every numerical solver starts from, at full precision, and the periodic orbit's
/// residual, Newton iterations and Floquet multipliers when it is the start.
pub fn initial(a: &Analysis) -> Table {
    let exact = |v: f64| ryu::Buffer::new().format(v).to_string();
    let mut t = Table::new(&["quantity", "value"]);
    for q in Quantity::ALL {
        t.row(vec![
            format!("{q} [{}]", q.unit()).into(),
            exact(a.initial[q.index()]).into(),
        ]);
    }
    if let Some(o) = &a.orbit {
        t.row(vec![
            "orbit residual".into(),
            format!("{:.2e}", o.residual).into(),
        ]);
        t.row(vec![
            "Newton iterations".into(),
            o.iterations.to_string().into(),
        ]);
        let m: Vec<String> = o
            .multipliers
            .iter()
            .map(|[re, im]| {
                format!(
                    "{re:.6} {} {:.6}i",
                    if *im < 0.0 { "-" } else { "+" },
                    im.abs()
                )
            })
            .collect();
        t.row(vec!["Floquet multipliers".into(), m.join(", ").into()]);
        t.row(vec![
            "max |multiplier|".into(),
            format!("{:.9} ({:?})", o.max_modulus, o.stability).into(),
        ]);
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
        let c = r.cost;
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
        CheckStatus::Undefined => "UNDEFINED",
        CheckStatus::CannotFail => "CANNOT FAIL",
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
            CheckStatus::Undefined | CheckStatus::CannotFail => "fail",
        };
        let mut row: Vec<Cell> = vec![
            r.bound.solver.as_str().into(),
            r.bound.quantity.name().into(),
            r.bound.metric.name().into(),
            r.note()
                .unwrap_or_else(|| r.measured.map_or("-".to_string(), sig))
                .into(),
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
