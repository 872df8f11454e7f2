//! rapier2d as an engine: `rapier-distance`, `rapier-rope` and `rapier-multibody`, each in f64
//! (`rapier2d-f64`) and f32 (`rapier2d`, ids ending `-f32`).
//!
//! Both precisions are compiled from one adapter source (`adapter.rs`), instantiated once over
//! `rapier2d-f64` ([`f64`](self::f64)) and once over `rapier2d` (`f32`); each implements the
//! engine-neutral [`World`](super::neutral::World). Nothing in rapier's defaults may bias a
//! comparison: sleeping and CCD are off, damping is zero (multibody joints included), velocity
//! clamps are raised, and joint softness stays at its rigid default.
//!
//! The `multibody` formulation runs in the anchor's frame: rapier 0.36.1 cannot drive a
//! kinematic multibody root (the root never moves, and with a fixed anchor the free period
//! comes out wrong), and prescribed kinematic joints move the anchor without the pendulum
//! feeling it; `defects.rs` documents both. So the root is fixed and the anchor's
//! acceleration, taken at mid-step, is folded into gravity.

mod f32;
mod f64;

use crate::error::SolveError;
use crate::solvers::{Cost, Problem, Samples};
use crate::spec::{EngineConfig, Precision};

/// Runs rapier in the configuration's precision.
pub(super) fn simulate(
    problem: &Problem,
    config: &EngineConfig,
    out: &mut dyn Samples,
) -> Result<Cost, SolveError> {
    match config.precision {
        Precision::F64 => f64::simulate(problem, config, out),
        Precision::F32 => f32::simulate(problem, config, out),
    }
}
