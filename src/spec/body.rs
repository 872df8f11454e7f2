//! How the body was given: its mass properties directly, or a shape whose mass, moment of
//! inertia about the centre of mass and centre of mass parry2d computes (h = |attach - C|
//! follows). The shape is kept so that drawings and the physics engine use the same solid the
//! model does.

use parry2d_f64::mass_properties::MassProperties;
use parry2d_f64::math::Vector;
use serde::Serialize;

/// How the body's mass properties were given.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "given", rename_all = "kebab-case")]
pub enum Body {
    /// `mass`, `inertia` and `com_distance` directly.
    MassProperties,
    /// A shape whose mass properties parry2d computed.
    Shape(Shape),
}

/// The outline of the solid, in its own frame (m).
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum ShapeKind {
    Ball {
        radius: f64,
    },
    Cuboid {
        half_extents: [f64; 2],
    },
    /// A convex polygon, vertices counter-clockwise.
    Polygon {
        points: Vec<[f64; 2]>,
    },
}

/// A validated shape with its computed mass properties.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Shape {
    #[serde(flatten)]
    pub kind: ShapeKind,
    /// Areal density, kg/m^2.
    pub density: f64,
    /// O2, the string's attachment point, in the shape's frame, m.
    pub attach: [f64; 2],
    /// The centre of mass C in the shape's frame, m (computed).
    pub com: [f64; 2],
    /// Mass, kg (computed).
    pub mass: f64,
    /// Moment of inertia about C, kg m^2 (computed).
    pub inertia: f64,
}

impl Shape {
    /// Computes the mass properties of a validated outline.
    pub fn new(kind: ShapeKind, density: f64, attach: [f64; 2]) -> Shape {
        let props = match &kind {
            ShapeKind::Ball { radius } => MassProperties::from_ball(density, *radius),
            ShapeKind::Cuboid { half_extents } => {
                MassProperties::from_cuboid(density, Vector::new(half_extents[0], half_extents[1]))
            }
            ShapeKind::Polygon { points } => {
                let vertices: Vec<Vector> =
                    points.iter().map(|p| Vector::new(p[0], p[1])).collect();
                MassProperties::from_convex_polygon(density, &vertices)
            }
        };
        Shape {
            kind,
            density,
            attach,
            com: [props.local_com.x, props.local_com.y],
            mass: props.mass(),
            inertia: props.principal_inertia(),
        }
    }

    /// h = |attach - C|, m.
    pub fn com_distance(&self) -> f64 {
        (self.attach[0] - self.com[0]).hypot(self.attach[1] - self.com[1])
    }
}

/// Twice the signed area of a polygon (positive when counter-clockwise).
pub fn signed_area2(points: &[[f64; 2]]) -> f64 {
    (0..points.len())
        .map(|i| {
            let [x0, y0] = points[i];
            let [x1, y1] = points[(i + 1) % points.len()];
            x0 * y1 - x1 * y0
        })
        .sum()
}

/// Whether a counter-clockwise polygon is strictly convex (every turn a left turn).
pub fn is_strictly_convex_ccw(points: &[[f64; 2]]) -> bool {
    let n = points.len();
    (0..n).all(|i| {
        let [ax, ay] = points[i];
        let [bx, by] = points[(i + 1) % n];
        let [cx, cy] = points[(i + 2) % n];
        (bx - ax) * (cy - by) - (by - ay) * (cx - bx) > 0.0
    })
}
