//! The report's figures: the setup drawn to scale (like the paper's Figure 1), the four
//! quantities against tau with every solver overlaid (Figs 2-5), phase portraits (Figs 6-11),
//! each solver's error against the reference on a log scale, and the diagnostics (the model's
//! tension with T = 0 marked, the engine's own tension against it, energy-work residual, joint
//! drift).

use super::plot::{Curve, Panel, svg};
use crate::analysis::{Analysis, Row};
use crate::model::Params;
use crate::render::style;
use crate::spec::{Body, Quantity, ShapeKind, SolverSpec};

/// Axis labels of the four quantities (' = d/dt).
const LABELS: [&str; 4] = ["theta [rad]", "phi [rad]", "theta' [rad/s]", "phi' [rad/s]"];

/// Every figure: (file name, SVG text).
pub fn all(a: &Analysis) -> Vec<(String, String)> {
    let mut figures = vec![
        ("setup.svg".to_string(), setup(a)),
        ("timeseries.svg".to_string(), timeseries(a)),
        ("phase.svg".to_string(), phase(a)),
        ("errors.svg".to_string(), errors(a)),
    ];
    if let Some(d) = diagnostics(a) {
        figures.push(("diagnostics.svg".to_string(), d));
    }
    if let Some(c) = convergence(a) {
        figures.push(("convergence.svg".to_string(), c));
    }
    figures
}

fn tau(a: &Analysis, t: f64) -> f64 {
    a.scenario.params.omega * t
}

fn per_solver(a: &Analysis, f: impl Fn(&Row) -> (f64, f64)) -> Vec<Curve> {
    a.runs()
        .map(|r| Curve {
            name: r.id().to_string(),
            style: style::of(r.id()),
            points: r.shown.rows.iter().map(&f).collect(),
        })
        .collect()
}

fn timeseries(a: &Analysis) -> String {
    let panels: Vec<Panel> = (0..4)
        .map(|q| {
            let curves = per_solver(a, |r| (tau(a, r.t), r.state[q]));
            Panel::new(
                &format!("{} against tau = w t", Quantity::ALL[q]),
                "tau",
                LABELS[q],
                curves,
            )
        })
        .collect();
    svg(&panels, 2, (1200, 800))
}

fn phase(a: &Analysis) -> String {
    let panels: Vec<Panel> = (0..2)
        .map(|q| {
            let curves = per_solver(a, |r| (r.state[q], r.state[q + 2]));
            Panel::new(
                &format!("phase portrait of {}", Quantity::ALL[q]),
                LABELS[q],
                LABELS[q + 2],
                curves,
            )
        })
        .collect();
    svg(&panels, 2, (1200, 500))
}

fn errors(a: &Analysis) -> String {
    let panels: Vec<Panel> = (0..4)
        .map(|q| {
            let curves = a
                .compared
                .iter()
                .map(|c| Curve {
                    name: c.run.id().to_string(),
                    style: style::of(c.run.id()),
                    points: c
                        .run
                        .shown
                        .rows
                        .iter()
                        .map(|r| (tau(a, r.t), r.error[q]))
                        .collect(),
                })
                .collect();
            let mut p = Panel::new(
                &format!("|{} - reference|", Quantity::ALL[q]),
                "tau",
                &format!(
                    "|{} - reference| [{}]",
                    Quantity::ALL[q],
                    Quantity::ALL[q].unit()
                ),
                curves,
            );
            p.log_y = true;
            p
        })
        .collect();
    svg(&panels, 2, (1200, 800))
}

fn diagnostics(a: &Analysis) -> Option<String> {
    let column = |pick: fn(&Row) -> Option<f64>, engine: bool| -> Vec<Curve> {
        a.runs()
            .filter(|r| matches!(r.spec, SolverSpec::Engine(_)) == engine)
            .filter_map(|r| {
                let points: Option<Vec<(f64, f64)>> = r
                    .shown
                    .rows
                    .iter()
                    .map(|row| pick(row).map(|v| (tau(a, row.t), v)))
                    .collect();
                Some(Curve {
                    name: r.id().to_string(),
                    style: style::of(r.id()),
                    points: points.filter(|p| !p.is_empty())?,
                })
            })
            .collect()
    };
    let mut panels = Vec::new();
    // The taut-string model's tension, as each ODE solver's state gives it.
    let tension = column(|r| r.tension, false);
    if !tension.is_empty() {
        let mut p = Panel::new("model tension (T = 0 marked)", "tau", "T [N]", tension);
        p.hline = Some(0.0);
        panels.push(p);
    }
    // The engine's own tension, from its joint's impulse, against the model's.
    let engine = column(|r| r.tension_error, true);
    if !engine.is_empty() {
        let mut p = Panel::new("|engine tension - model tension|", "tau", "T [N]", engine);
        p.log_y = true;
        panels.push(p);
    }
    let energy = column(|r| r.energy_residual, false);
    if !energy.is_empty() {
        let mut p = Panel::new("|E - E0 - W|", "tau", "residual [J]", energy);
        p.log_y = true;
        panels.push(p);
    }
    let drift = column(|r| r.drift, true);
    if !drift.is_empty() {
        let mut p = Panel::new("joint drift ||O1 O2| - l|", "tau", "drift [m]", drift);
        p.log_y = true;
        panels.push(p);
    }
    let cols = if panels.len() > 3 {
        2
    } else {
        panels.len().max(1)
    };
    let rows = panels.len().div_ceil(cols) as u32;
    (!panels.is_empty()).then(|| svg(&panels, cols, (1200, 420 * rows)))
}

/// The convergence studies: each fixed-step solver's error against dt and against its work
/// (right-hand-side evaluations for the RK4 solvers, steps for the engine), one marker per
/// level, with slope guides of orders 1, 2 and 4; `None` without studies. Wall time is not a
/// function of the inputs, so it stays out of the report (`solidpend convergence` plots it).
/// Each level of a study at its work: (right-hand-side evaluations for the RK4 solvers or steps
/// for the engine, error); the work doubles from level to level.
fn by_work(c: &crate::analysis::Compared, s: &crate::analysis::Convergence) -> Vec<(f64, f64)> {
    let cost = c.run.cost;
    let base = cost.rhs_evals.unwrap_or(cost.steps) as f64;
    s.levels
        .iter()
        .enumerate()
        .map(|(k, l)| (base * 2f64.powi(k as i32), l.error))
        .collect()
}

fn convergence(a: &Analysis) -> Option<String> {
    let studies: Vec<_> = a
        .compared
        .iter()
        .filter_map(|c| Some((c, c.convergence.as_ref()?)))
        .collect();
    let first = studies.first()?;
    let curve = |c: &crate::analysis::Compared, points: Vec<(f64, f64)>| Curve {
        name: c.run.id().to_string(),
        style: style::of(c.run.id()),
        points,
    };
    let mut by_dt: Vec<Curve> = studies
        .iter()
        .map(|(c, s)| curve(c, s.levels.iter().map(|l| (l.dt_s, l.error)).collect()))
        .collect();
    // Slope guides through the coarsest level of the largest base error.
    let (dt0, e0) = studies
        .iter()
        .map(|(_, s)| (s.levels[0].dt_s, s.levels[0].error))
        .fold((first.1.levels[0].dt_s, 0.0_f64), |m, p| {
            if p.1 > m.1 { p } else { m }
        });
    let finest = first.1.levels.last().map_or(dt0, |l| l.dt_s);
    for (i, order) in [1, 2, 4].into_iter().enumerate() {
        by_dt.push(Curve {
            name: format!("slope {order}"),
            points: vec![(dt0, e0), (finest, e0 * (finest / dt0).powi(order))],
            style: style::Style {
                dash: Some("2 6"),
                ..style::plain(i + 1)
            },
        });
    }
    let work_curves: Vec<Curve> = studies
        .iter()
        .map(|(c, s)| curve(c, by_work(c, s)))
        .collect();
    let mut dt_panel = Panel::new("error against dt", "dt [s]", "max angle error [rad]", by_dt);
    let mut work_panel = Panel::new(
        "error against work (labels: dt)",
        "RHS evaluations (RK4) or steps (engine)",
        "max angle error [rad]",
        work_curves,
    );
    for p in [&mut dt_panel, &mut work_panel] {
        p.log_x = true;
        p.log_y = true;
        p.markers = true;
    }
    // Label the levels with their dt: those of the first study that converges to the exact
    // equations (mid-panel, unlike rk4's at the rounding floor), alternately above and below
    // its markers so that neighbouring labels do not overlap.
    let (c, s) = studies
        .iter()
        .find(|(_, s)| matches!(s.finding, crate::analysis::Finding::ToExact { .. }))
        .unwrap_or(first);
    work_panel.labels = s
        .levels
        .iter()
        .zip(by_work(c, s))
        .enumerate()
        .map(|(k, (l, (x, y)))| {
            let y = if k % 2 == 0 { y * 3.0 } else { y / 6.0 };
            (format!("dt {}", crate::render::sig(l.dt_s)), (x, y))
        })
        .collect();
    Some(svg(&[dt_panel, work_panel], 2, (1300, 520)))
}

/// The body's outline in world coordinates (Y up) at angle `phi` with O2 at `o2`.
pub fn outline(p: &Params, body: &Body, o2: [f64; 2], phi: f64) -> Vec<(f64, f64)> {
    // Body frame: O2 at the origin, C at (0, -h) at phi = 0; rotate by phi (counter-clockwise).
    let place = |x: f64, y: f64| {
        let (s, c) = phi.sin_cos();
        (o2[0] + c * x - s * y, o2[1] + s * x + c * y)
    };
    match body {
        Body::MassProperties => vec![place(0.0, 0.0), place(0.0, -2.0 * p.h)],
        Body::Shape(shape) => {
            // Shape frame -> body frame: attach to the origin, C - attach along -Y.
            let (ax, ay) = (shape.attach[0], shape.attach[1]);
            let (cx, cy) = (shape.com[0] - ax, shape.com[1] - ay);
            let beta = (-cx).atan2(-cy);
            let (sb, cb) = beta.sin_cos();
            let to_body = |x: f64, y: f64| {
                let (x, y) = (x - ax, y - ay);
                place(cb * x - sb * y, sb * x + cb * y)
            };
            let pts: Vec<[f64; 2]> = match &shape.kind {
                ShapeKind::Ball { radius } => (0..=48)
                    .map(|k| {
                        let a = k as f64 * std::f64::consts::TAU / 48.0;
                        [radius * a.cos(), radius * a.sin()]
                    })
                    .collect(),
                ShapeKind::Cuboid {
                    half_extents: [hx, hy],
                } => {
                    vec![[-hx, -hy], [*hx, -hy], [*hx, *hy], [-hx, *hy], [-hx, -hy]]
                }
                ShapeKind::Polygon { points } => {
                    let mut v = points.clone();
                    v.push(points[0]);
                    v
                }
            };
            pts.iter().map(|q| to_body(q[0], q[1])).collect()
        }
    }
}

fn setup(a: &Analysis) -> String {
    let sc = &a.scenario;
    let p = &sc.params;
    let x0 = a.initial;
    let ellipse: Vec<(f64, f64)> = (0..=96)
        .map(|k| {
            let [x, y] = p.anchor_position(k as f64 * p.period() / 96.0);
            (x, -y)
        })
        .collect();
    let [ox, oy] = p.anchor_position(0.0);
    let o1 = [ox, -oy];
    let o2 = [o1[0] + p.l * x0[0].sin(), o1[1] - p.l * x0[0].cos()];
    let c = (o2[0] + p.h * x0[1].sin(), o2[1] - p.h * x0[1].cos());
    let curves = vec![
        Curve {
            name: "anchor path (ellipse)".into(),
            points: ellipse,
            style: style::plain(0),
        },
        Curve {
            name: "string O1-O2".into(),
            points: vec![(o1[0], o1[1]), (o2[0], o2[1])],
            style: style::plain(1),
        },
        Curve {
            name: "body".into(),
            points: outline(p, &sc.body, o2, x0[1]),
            style: style::plain(2),
        },
        Curve {
            name: "O2 to C".into(),
            points: vec![(o2[0], o2[1]), c],
            style: style::plain(3),
        },
    ];
    // The downward verticals at O1 and O2, from which theta and phi are measured (Fig. 1).
    let vertical = |at: [f64; 2]| Curve {
        name: "downward verticals".into(),
        points: vec![(at[0], at[1]), (at[0], at[1] - 0.9 * p.l)],
        style: style::plain(4),
    };
    let mut zoomed = curves
        .iter()
        .map(|c| Curve {
            name: c.name.clone(),
            points: c.points.clone(),
            style: c.style,
        })
        .collect::<Vec<_>>();
    zoomed.push(vertical(o1));
    zoomed.push(vertical(o2));
    let mut overview = Panel::new(
        "overview at t = 0, to scale (Y up)",
        "x [m]",
        "y [m]",
        curves,
    );
    overview.equal_aspect = true;
    // Around the anchor: a box 3 (l + max(a, b)) across, centred half a string below O1's path.
    let r = 1.5 * (p.l + p.a.max(p.b));
    let mut zoom = Panel::new(
        "around the anchor, to scale (zoomed)",
        "x [m]",
        "y [m]",
        zoomed,
    );
    zoom.range = Some((-r, r, -0.5 * p.l - r, -0.5 * p.l + r));
    zoom.equal_aspect = true;
    zoom.labels = vec![
        ("O1".into(), (o1[0] + 0.05 * r, o1[1] + 0.08 * r)),
        ("O2".into(), (o2[0] + 0.05 * r, o2[1] + 0.02 * r)),
        (
            "theta: O1-O2 from the vertical".into(),
            (o1[0] + 0.08 * r, o1[1] - 0.45 * p.l),
        ),
        (
            "phi: O2-C from the vertical".into(),
            (o2[0] + 0.08 * r, o2[1] - 0.45 * p.l),
        ),
    ];
    svg(&[overview, zoom], 2, (1300, 650))
}
