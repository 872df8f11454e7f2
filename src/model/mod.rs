//! The physical model of `docs/model.md`: validated physical parameters, the anchor's
//! kinematics, the derived dimensionless groups, the exact Lagrange equations, the paper's own
//! ODE (13)-(14), and the solver-independent diagnostics (string tension, energy, anchor power),
//! whose expressions share one set of sines and cosines ([`terms`]).
//!
//! Coordinates are the paper's: X horizontal, Y pointing down, angles from the downward
//! vertical. Time is physical time `t` in seconds; the dimensionless time of the paper is
//! `tau = omega t`.

pub mod diagnostics;
pub mod equations;
pub mod groups;
pub mod paper_ode;
pub mod terms;

use serde::Serialize;

pub use groups::Groups;
pub use terms::{Terms, Trig};

/// A state of the two degrees of freedom: `[theta, phi, theta_dot, phi_dot]`
/// (rad, rad, rad/s, rad/s), with theta the string angle and phi the body angle.
pub type State = [f64; 4];

/// Physical parameters of a scenario, already validated (every value finite, lengths and
/// masses positive, `a, b >= 0`, `j > 0`). Solvers take these and never re-check them.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Params {
    /// Gravity, m/s^2, along +Y (down).
    pub g: f64,
    /// String length l = |O1 O2|, m.
    pub l: f64,
    /// Offset h = |O2 C| from the string's lower end to the centre of mass, m.
    pub h: f64,
    /// Body mass m, kg.
    pub m: f64,
    /// Moment of inertia J about the centre of mass C, kg m^2.
    pub j: f64,
    /// Horizontal semi-axis a of the anchor's ellipse, m.
    pub a: f64,
    /// Vertical semi-axis b of the anchor's ellipse, m.
    pub b: f64,
    /// Angular rate w of the anchor on its ellipse, rad/s.
    pub omega: f64,
}

impl Params {
    /// The forcing period 2 pi / w, s.
    pub fn period(&self) -> f64 {
        std::f64::consts::TAU / self.omega
    }

    /// Anchor position O1(t) = (a sin wt, b cos wt), m (Y down).
    pub fn anchor_position(&self, t: f64) -> [f64; 2] {
        let (s, c) = (self.omega * t).sin_cos();
        self.anchor_position_from(s, c)
    }

    /// Anchor position from `s, c` = sin wt, cos wt, m.
    #[inline]
    pub fn anchor_position_from(&self, s: f64, c: f64) -> [f64; 2] {
        [self.a * s, self.b * c]
    }

    /// Anchor velocity dO1/dt, m/s (Y down).
    pub fn anchor_velocity(&self, t: f64) -> [f64; 2] {
        let (s, c) = (self.omega * t).sin_cos();
        self.anchor_velocity_from(s, c)
    }

    /// Anchor velocity from `s, c` = sin wt, cos wt, m/s.
    #[inline]
    pub fn anchor_velocity_from(&self, s: f64, c: f64) -> [f64; 2] {
        [self.a * self.omega * c, -self.b * self.omega * s]
    }

    /// Anchor acceleration d^2 O1/dt^2, m/s^2 (Y down).
    pub fn anchor_acceleration(&self, t: f64) -> [f64; 2] {
        let (s, c) = (self.omega * t).sin_cos();
        let w2 = self.omega * self.omega;
        [-self.a * w2 * s, -self.b * w2 * c]
    }

    /// Squared radius of gyration J/m about C, m^2.
    pub fn gyration2(&self) -> f64 {
        self.j / self.m
    }
}
