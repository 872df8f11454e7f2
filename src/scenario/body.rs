//! Validation of the `[body]` table: either mass, inertia and com_distance directly, or a
//! `[body.shape]` whose outline is checked (kind, sizes, convexity, attachment point) before
//! parry2d computes its mass properties.

use super::raw::{Pair, RawBody, RawShapeKind};
use super::rules::Check;
use crate::error::InputError;
use crate::spec::{self, Body, Shape, ShapeKind};

/// The body's kind of description and (m, J, h).
pub(super) fn body(c: &Check, raw: RawBody) -> Result<(Body, f64, f64, f64), InputError> {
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
            let kind = shape_kind(c, s.kind, s.radius, s.half_extents, s.points)?;
            let density = c.positive("body.shape.density", s.density)?;
            let attach = c.point("body.shape.attach", s.attach.0)?;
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
            // parry's mass properties, checked as if given directly: a huge density or outline
            // can overflow them, a degenerate one can make them zero.
            for (key, v) in [
                ("body.shape (its mass, density x area)", shape.mass),
                ("body.shape (its moment of inertia about C)", shape.inertia),
                ("body.shape (h = |attach - C|)", h),
            ] {
                if !(v.is_finite() && v > 0.0) {
                    return Err(c.invalid(
                        key,
                        v,
                        "must be finite and > 0: the shape's size and density are out of range",
                    ));
                }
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
    kind: RawShapeKind,
    radius: Option<f64>,
    half_extents: Option<Pair>,
    points: Option<Vec<Pair>>,
) -> Result<ShapeKind, InputError> {
    let unused = |key: &str, present: bool| -> Result<(), InputError> {
        if present {
            Err(c.invalid(key, "(given)", format!("is not used by kind = \"{kind}\"")))
        } else {
            Ok(())
        }
    };
    let required = |key: &str| {
        c.invalid(
            key,
            "(missing)",
            format!("is required by kind = \"{kind}\""),
        )
    };
    match kind {
        RawShapeKind::Ball => {
            unused("body.shape.half_extents", half_extents.is_some())?;
            unused("body.shape.points", points.is_some())?;
            let r = radius.ok_or_else(|| required("body.shape.radius"))?;
            Ok(ShapeKind::Ball {
                radius: c.positive("body.shape.radius", r)?,
            })
        }
        RawShapeKind::Cuboid => {
            unused("body.shape.radius", radius.is_some())?;
            unused("body.shape.points", points.is_some())?;
            let [hx, hy] = half_extents
                .ok_or_else(|| required("body.shape.half_extents"))?
                .0;
            Ok(ShapeKind::Cuboid {
                half_extents: [
                    c.positive("body.shape.half_extents[0]", hx)?,
                    c.positive("body.shape.half_extents[1]", hy)?,
                ],
            })
        }
        RawShapeKind::Polygon => {
            unused("body.shape.radius", radius.is_some())?;
            unused("body.shape.half_extents", half_extents.is_some())?;
            let mut pts: Vec<[f64; 2]> = points
                .ok_or_else(|| required("body.shape.points"))?
                .into_iter()
                .map(|p| p.0)
                .collect();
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
            if spec::signed_area2(&pts) < 0.0 {
                pts.reverse();
            }
            if !spec::is_strictly_convex_ccw(&pts) {
                return Err(c.invalid(
                    "body.shape.points",
                    format!("{pts:?}"),
                    "must be the vertices of a strictly convex polygon, in order",
                ));
            }
            Ok(ShapeKind::Polygon { points: pts })
        }
    }
}
