//! The report's figures: the setup drawn to scale (like the paper's Figure 1), the four
//! quantities against tau with every solver overlaid (Figs 2-5), phase portraits (Figs 6-11),
//! each solver's error against the reference on a log scale, and the diagnostics (tension with
//! T = 0 marked, energy-work residual, joint drift).

use super::plot::{Curve, Panel, svg};
use crate::compare::QUANTITIES;
use crate::model::Params;
use crate::run::Outcome;
use crate::scenario::{Body, ShapeKind};

/// Axis labels of the four quantities (' = d/dt).
const LABELS: [&str; 4] = ["theta [rad]", "phi [rad]", "theta' [rad/s]", "phi' [rad/s]"];

/// Every figure: (file name, SVG text).
pub fn all(outcome: &Outcome) -> Vec<(String, String)> {
    let mut figures = vec![
        ("setup.svg".to_string(), setup(outcome)),
        ("timeseries.svg".to_string(), timeseries(outcome)),
        ("phase.svg".to_string(), phase(outcome)),
        ("errors.svg".to_string(), errors(outcome)),
    ];
    if let Some(d) = diagnostics(outcome) {
        figures.push(("diagnostics.svg".to_string(), d));
    }
    figures
}

fn tau(outcome: &Outcome, t: f64) -> f64 {
    outcome.prepared.scenario.params.omega * t
}

fn per_solver(outcome: &Outcome, f: impl Fn(usize, &[f64; 4]) -> (f64, f64)) -> Vec<Curve> {
    outcome
        .runs
        .iter()
        .map(|r| Curve {
            name: r.spec.id().to_string(),
            points: r
                .trajectory
                .states
                .iter()
                .enumerate()
                .map(|(k, x)| f(k, x))
                .collect(),
        })
        .collect()
}

fn timeseries(outcome: &Outcome) -> String {
    let t = &outcome.runs[0].trajectory.t;
    let panels: Vec<Panel> = (0..4)
        .map(|q| {
            let curves = per_solver(outcome, |k, x| (tau(outcome, t[k]), x[q]));
            Panel::new(
                &format!("{} against tau = w t", QUANTITIES[q]),
                "tau",
                LABELS[q],
                curves,
            )
        })
        .collect();
    svg(&panels, 2, (1200, 800))
}

fn phase(outcome: &Outcome) -> String {
    let panels: Vec<Panel> = (0..2)
        .map(|q| {
            let curves = per_solver(outcome, |_, x| (x[q], x[q + 2]));
            Panel::new(
                &format!("phase portrait of {}", QUANTITIES[q]),
                LABELS[q],
                LABELS[q + 2],
                curves,
            )
        })
        .collect();
    svg(&panels, 2, (1200, 500))
}

fn errors(outcome: &Outcome) -> String {
    let reference = &outcome.runs[0].trajectory;
    let panels: Vec<Panel> = (0..4)
        .map(|q| {
            let curves = outcome.runs[1..]
                .iter()
                .map(|r| Curve {
                    name: r.spec.id().to_string(),
                    points: r
                        .trajectory
                        .states
                        .iter()
                        .zip(&reference.states)
                        .zip(&reference.t)
                        .map(|((x, y), &t)| (tau(outcome, t), x[q] - y[q]))
                        .collect(),
                })
                .collect();
            let mut p = Panel::new(
                &format!("|{} - reference|", QUANTITIES[q]),
                "tau",
                LABELS[q],
                curves,
            );
            p.log_y = true;
            p
        })
        .collect();
    svg(&panels, 2, (1200, 800))
}

fn diagnostics(outcome: &Outcome) -> Option<String> {
    let column = |name: &str| -> Vec<Curve> {
        outcome
            .runs
            .iter()
            .filter_map(|r| {
                let c = r.trajectory.columns.iter().find(|c| c.name == name)?;
                Some(Curve {
                    name: r.spec.id().to_string(),
                    points: r
                        .trajectory
                        .t
                        .iter()
                        .zip(&c.values)
                        .map(|(&t, &v)| (tau(outcome, t), v))
                        .collect(),
                })
            })
            .collect()
    };
    let mut panels = Vec::new();
    let tension = column("tension");
    if !tension.is_empty() {
        let mut p = Panel::new("string tension (T = 0 marked)", "tau", "T [N]", tension);
        p.hline = Some(0.0);
        panels.push(p);
    }
    let energy = column("energy_residual");
    if !energy.is_empty() {
        let mut p = Panel::new("|E - E0 - W|", "tau", "residual [J]", energy);
        p.log_y = true;
        panels.push(p);
    }
    let drift = column("drift");
    if !drift.is_empty() {
        let mut p = Panel::new("joint drift ||O1 O2| - l|", "tau", "drift [m]", drift);
        p.log_y = true;
        panels.push(p);
    }
    (!panels.is_empty()).then(|| svg(&panels, panels.len().min(3), (1200, 420)))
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

fn setup(outcome: &Outcome) -> String {
    let sc = &outcome.prepared.scenario;
    let p = &sc.params;
    let x0 = outcome.prepared.initial;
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
        },
        Curve {
            name: "string O1-O2".into(),
            points: vec![(o1[0], o1[1]), (o2[0], o2[1])],
        },
        Curve {
            name: "body".into(),
            points: outline(p, &sc.body, o2, x0[1]),
        },
        Curve {
            name: "O2 to C".into(),
            points: vec![(o2[0], o2[1]), c],
        },
    ];
    let mut panel = Panel::new("setup at t = 0, to scale (Y up)", "x [m]", "y [m]", curves);
    panel.equal_aspect = true;
    svg(&[panel], 1, (700, 700))
}
