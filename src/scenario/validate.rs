//! Validation: raw scenario -> [`Scenario`], all checks in one pass before anything runs.
//! Every rule produces an [`InputError::Invalid`] naming the file, the key path, the value and
//! the rule, so a user can fix the file without reading code.

use std::fmt::Display;

use super::raw::{RawBody, RawFixedStep, RawInitial, RawScenario, RawSolvers};
use super::shape::{self, Shape, ShapeKind};
use super::{Body, Initial, Scenario};
use crate::error::InputError;
use crate::model::{Groups, Params};
use crate::solvers::{SolverSpec, TimeGrid, Tolerances};

/// Gravity when the file gives none, m/s^2.
pub const DEFAULT_G: f64 = 9.81;
/// The reference's tolerances when `[solvers].reference` is absent.
pub const DEFAULT_REFERENCE: Tolerances = Tolerances {
    rtol: 1e-12,
    atol: 1e-14,
};
/// At most this many output samples per solver.
pub const MAX_SAMPLES: f64 = 1e7;
/// At most this many fixed steps per solver.
pub const MAX_STEPS: f64 = 1e9;
/// How close to an integer sample/dt and duration/sample must be, relative.
pub const MULTIPLE_TOL: f64 = 1e-9;

struct Check<'a> {
    file: &'a str,
}

impl Check<'_> {
    fn invalid(&self, key: &str, value: impl Display, rule: impl Into<String>) -> InputError {
        InputError::Invalid {
            file: self.file.to_string(),
            key: key.to_string(),
            value: value.to_string(),
            rule: rule.into(),
        }
    }

    fn finite(&self, key: &str, v: f64) -> Result<f64, InputError> {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.invalid(key, v, "must be a finite number"))
        }
    }

    fn positive(&self, key: &str, v: f64) -> Result<f64, InputError> {
        if self.finite(key, v)? > 0.0 {
            Ok(v)
        } else {
            Err(self.invalid(key, v, "must be > 0"))
        }
    }

    fn non_negative(&self, key: &str, v: f64) -> Result<f64, InputError> {
        if self.finite(key, v)? >= 0.0 {
            Ok(v)
        } else {
            Err(self.invalid(key, v, "must be >= 0"))
        }
    }

    fn point(&self, key: &str, p: [f64; 2]) -> Result<[f64; 2], InputError> {
        for v in p {
            if !v.is_finite() {
                return Err(self.invalid(key, format!("[{}, {}]", p[0], p[1]), "must be finite"));
            }
        }
        Ok(p)
    }

    /// `n` when `numerator / denominator` is a whole number n >= 1 to MULTIPLE_TOL.
    fn whole_ratio(&self, numerator: f64, denominator: f64) -> Option<f64> {
        let r = numerator / denominator;
        let n = r.round();
        (n >= 1.0 && (r - n).abs() <= MULTIPLE_TOL * r).then_some(n)
    }
}

pub(super) fn validate(
    raw: RawScenario,
    file: &str,
    stem: Option<&str>,
) -> Result<Scenario, InputError> {
    let c = Check { file };
    let name = name(&c, raw.name, stem)?;
    let g = c.positive("g", raw.g.unwrap_or(DEFAULT_G))?;
    let l = c.positive("string.length", raw.string.length)?;
    let (body, m, j, h) = body(&c, raw.body)?;
    let a = c.non_negative("anchor.a", raw.anchor.a)?;
    let b = c.non_negative("anchor.b", raw.anchor.b)?;
    let omega = c.positive("anchor.omega", raw.anchor.omega)?;
    let initial = initial(&c, raw.initial)?;

    let duration = c.positive("time.duration", raw.time.duration)?;
    let sample = c.positive("time.sample", raw.time.sample)?;
    if sample > duration {
        return Err(c.invalid(
            "time.sample",
            sample,
            format!("must be <= time.duration = {duration}"),
        ));
    }
    let n_intervals = c.whole_ratio(duration, sample).ok_or_else(|| {
        c.invalid(
            "time.duration",
            duration,
            format!(
                "must be a whole multiple of time.sample = {sample} (duration/sample = {})",
                duration / sample
            ),
        )
    })?;
    if n_intervals + 1.0 > MAX_SAMPLES {
        return Err(c.invalid(
            "time.sample",
            sample,
            format!(
                "gives {} samples over time.duration = {duration}; at most {MAX_SAMPLES:e} are allowed",
                n_intervals + 1.0
            ),
        ));
    }
    let time = TimeGrid {
        sample_s: sample,
        n_intervals: n_intervals as usize,
    };
    let solvers = solvers(&c, raw.solvers, time)?;

    let params = Params {
        g,
        l,
        h,
        m,
        j,
        a,
        b,
        omega,
    };
    Ok(Scenario {
        name,
        description: raw.description,
        source: file.to_string(),
        groups: Groups::new(&params),
        params,
        body,
        initial,
        time,
        solvers,
    })
}

fn name(c: &Check, name: Option<String>, stem: Option<&str>) -> Result<String, InputError> {
    let valid = |s: &str| {
        !s.is_empty()
            && s.chars()
                .all(|ch| ch.is_ascii_alphanumeric() || ch == '_' || ch == '-')
    };
    match (name, stem) {
        (Some(n), _) if valid(&n) => Ok(n),
        (Some(n), _) => Err(c.invalid("name", format!("{n:?}"), "must match [A-Za-z0-9_-]+")),
        (None, Some(s)) if valid(s) => Ok(s.to_string()),
        (None, s) => Err(c.invalid(
            "name",
            format!("{:?} (the file stem)", s.unwrap_or("")),
            "must match [A-Za-z0-9_-]+; set `name` in the file",
        )),
    }
}

/// The body's kind of description and (m, J, h).
fn body(c: &Check, raw: RawBody) -> Result<(Body, f64, f64, f64), InputError> {
    let direct = [
        ("body.mass", raw.mass),
        ("body.inertia", raw.inertia),
        ("body.com_distance", raw.com_distance),
    ];
    match raw.shape {
        Some(s) => {
            if let Some((key, Some(v))) = direct.iter().find(|(_, v)| v.is_some()) {
                return Err(c.invalid(
                    key,
                    v,
                    "cannot be given together with [body.shape]: give either mass, inertia and \
                     com_distance, or a shape",
                ));
            }
            let kind = shape_kind(c, &s.kind, s.radius, s.half_extents, s.points)?;
            let density = c.positive("body.shape.density", s.density)?;
            let attach = c.point("body.shape.attach", s.attach)?;
            let shape = Shape::new(kind, density, attach);
            let h = shape.com_distance();
            if h <= 1e-9 * shape_size(&shape) {
                return Err(c.invalid(
                    "body.shape.attach",
                    format!("[{}, {}]", attach[0], attach[1]),
                    format!(
                        "must differ from the centre of mass [{}, {}]: h = |attach - C| must be > 0",
                        shape.com[0], shape.com[1]
                    ),
                ));
            }
            Ok((Body::Shape(shape.clone()), shape.mass, shape.inertia, h))
        }
        None => {
            for (key, v) in direct {
                if v.is_none() {
                    return Err(c.invalid(
                        key,
                        "(missing)",
                        "is required: give body.mass, body.inertia and body.com_distance, or a \
                         [body.shape]",
                    ));
                }
            }
            let m = c.positive("body.mass", raw.mass.unwrap_or_default())?;
            let j = c.finite("body.inertia", raw.inertia.unwrap_or_default())?;
            if j <= 0.0 {
                return Err(c.invalid(
                    "body.inertia",
                    j,
                    "must be > 0: J = 0 (a point mass at C) makes the two-degree-of-freedom \
                     model degenerate",
                ));
            }
            let h = c.positive("body.com_distance", raw.com_distance.unwrap_or_default())?;
            Ok((Body::MassProperties, m, j, h))
        }
    }
}

fn shape_size(shape: &Shape) -> f64 {
    match &shape.kind {
        ShapeKind::Ball { radius } => *radius,
        ShapeKind::Cuboid { half_extents } => half_extents[0].max(half_extents[1]),
        ShapeKind::Polygon { points } => points
            .iter()
            .map(|p| p[0].abs().max(p[1].abs()))
            .fold(0.0, f64::max),
    }
}

fn shape_kind(
    c: &Check,
    kind: &str,
    radius: Option<f64>,
    half_extents: Option<[f64; 2]>,
    points: Option<Vec<[f64; 2]>>,
) -> Result<ShapeKind, InputError> {
    let unused = |key: &str, present: bool| -> Result<(), InputError> {
        if present {
            Err(c.invalid(key, "(given)", format!("is not used by kind = {kind:?}")))
        } else {
            Ok(())
        }
    };
    let required =
        |key: &str| c.invalid(key, "(missing)", format!("is required by kind = {kind:?}"));
    match kind {
        "ball" => {
            unused("body.shape.half_extents", half_extents.is_some())?;
            unused("body.shape.points", points.is_some())?;
            let r = radius.ok_or_else(|| required("body.shape.radius"))?;
            Ok(ShapeKind::Ball {
                radius: c.positive("body.shape.radius", r)?,
            })
        }
        "cuboid" => {
            unused("body.shape.radius", radius.is_some())?;
            unused("body.shape.points", points.is_some())?;
            let [hx, hy] = half_extents.ok_or_else(|| required("body.shape.half_extents"))?;
            Ok(ShapeKind::Cuboid {
                half_extents: [
                    c.positive("body.shape.half_extents[0]", hx)?,
                    c.positive("body.shape.half_extents[1]", hy)?,
                ],
            })
        }
        "polygon" => {
            unused("body.shape.radius", radius.is_some())?;
            unused("body.shape.half_extents", half_extents.is_some())?;
            let mut pts = points.ok_or_else(|| required("body.shape.points"))?;
            if pts.len() < 3 {
                return Err(c.invalid(
                    "body.shape.points",
                    format!("{} points", pts.len()),
                    "must list at least 3 vertices",
                ));
            }
            for (i, p) in pts.iter().enumerate() {
                c.point(&format!("body.shape.points[{i}]"), *p)?;
            }
            if shape::signed_area2(&pts) < 0.0 {
                pts.reverse();
            }
            if !shape::is_strictly_convex_ccw(&pts) {
                return Err(c.invalid(
                    "body.shape.points",
                    format!("{pts:?}"),
                    "must be the vertices of a strictly convex polygon, in order",
                ));
            }
            Ok(ShapeKind::Polygon { points: pts })
        }
        other => Err(c.invalid(
            "body.shape.kind",
            format!("{other:?}"),
            "must be one of \"ball\", \"cuboid\", \"polygon\"",
        )),
    }
}

fn initial(c: &Check, raw: Option<RawInitial>) -> Result<Initial, InputError> {
    let Some(raw) = raw else {
        return Ok(Initial::State { state: [0.0; 4] });
    };
    let values = [
        ("initial.theta", raw.theta),
        ("initial.phi", raw.phi),
        ("initial.theta_dot", raw.theta_dot),
        ("initial.phi_dot", raw.phi_dot),
    ];
    match raw.from.as_deref().unwrap_or("state") {
        "state" => {
            let mut state = [0.0; 4];
            for (slot, (key, v)) in state.iter_mut().zip(values) {
                *slot = c.finite(key, v.unwrap_or(0.0))?;
            }
            Ok(Initial::State { state })
        }
        "periodic" => {
            if let Some((key, Some(v))) = values.iter().find(|(_, v)| v.is_some()) {
                return Err(c.invalid(
                    key,
                    v,
                    "cannot be given with initial.from = \"periodic\": the orbit fixes the state",
                ));
            }
            Ok(Initial::Periodic)
        }
        other => Err(c.invalid(
            "initial.from",
            format!("{other:?}"),
            "must be one of \"state\", \"periodic\"",
        )),
    }
}

fn solvers(
    c: &Check,
    raw: Option<RawSolvers>,
    time: TimeGrid,
) -> Result<Vec<SolverSpec>, InputError> {
    let raw = raw.unwrap_or(RawSolvers {
        reference: None,
        rk4: None,
        paper_ode: None,
    });
    let reference = match raw.reference {
        Some(t) => Tolerances {
            rtol: c.positive("solvers.reference.rtol", t.rtol)?,
            atol: c.positive("solvers.reference.atol", t.atol)?,
        },
        None => DEFAULT_REFERENCE,
    };
    let mut specs = vec![SolverSpec::Reference(reference)];
    let fixed = |key: &str, step: &RawFixedStep| -> Result<f64, InputError> {
        let dt = c.positive(key, step.dt)?;
        let per_sample = c.whole_ratio(time.sample_s, dt).ok_or_else(|| {
            c.invalid(
                key,
                dt,
                format!(
                    "must divide time.sample = {} a whole number of times (sample/dt = {})",
                    time.sample_s,
                    time.sample_s / dt
                ),
            )
        })?;
        let steps = per_sample * time.n_intervals as f64;
        if steps > MAX_STEPS {
            return Err(c.invalid(
                key,
                dt,
                format!("gives {steps:e} steps; at most {MAX_STEPS:e} are allowed"),
            ));
        }
        Ok(dt)
    };
    if let Some(s) = &raw.rk4 {
        specs.push(SolverSpec::Rk4 {
            dt_s: fixed("solvers.rk4.dt", s)?,
        });
    }
    if let Some(s) = &raw.paper_ode {
        specs.push(SolverSpec::PaperOde {
            dt_s: fixed("solvers.paper-ode.dt", s)?,
        });
    }
    Ok(specs)
}
