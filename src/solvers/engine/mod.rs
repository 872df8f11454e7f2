//! The physics-engine solvers `rapier-distance`, `rapier-rope` and `rapier-multibody`, each in
//! f64 (`rapier2d-f64`) and f32 (`rapier2d`, ids ending `-f32`): rapier2d
//! simulates the pendulum from bodies, a joint and a moving anchor, never from the Lagrange
//! equations, so it is the testbed's independent witness.
//!
//! Both precisions are compiled in from one adapter source (`adapter.rs`), instantiated once
//! over `rapier2d-f64` ([`f64`](self::f64)) and once over `rapier2d` (`f32`). Only this module
//! imports rapier. Nothing in rapier's defaults may bias a comparison: sleeping and CCD are
//! off, damping is zero (multibody joints included), velocity clamps are raised, and joint
//! softness stays at its rigid default.
//!
//! The `multibody` formulation runs in the anchor's frame: rapier 0.36.1 cannot drive a
//! kinematic multibody root (the root never moves, and with a fixed anchor the free period
//! comes out wrong), and prescribed kinematic joints move the anchor without the pendulum
//! feeling it; the adapter's tests document both. So the root is fixed and the anchor's
//! acceleration, taken at mid-step, is folded into gravity.

mod f32;
mod f64;

use super::{Cost, Problem, Samples, Solver};
use crate::error::SolveError;
use crate::spec::{EngineConfig, Precision};

/// The engine solver for one configuration.
pub struct Engine {
    pub config: EngineConfig,
}

impl Solver for Engine {
    fn solve(&self, problem: &Problem, out: &mut dyn Samples) -> Result<Cost, SolveError> {
        match self.config.precision {
            Precision::F64 => f64::simulate(problem, &self.config, out),
            Precision::F32 => f32::simulate(problem, &self.config, out),
        }
    }
}
