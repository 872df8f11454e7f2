//! The physics-engine solvers: rapier2d (`rapier-*`), Box2D v3 (`box2d-*`) and MuJoCo
//! (`mujoco-*`, with the cargo feature `mujoco`). Each engine simulates the pendulum from
//! bodies, a joint and a moving anchor, never from the Lagrange equations, so each is an
//! independent witness, and together they tell physics from one engine's defect.
//!
//! An engine is one adapter implementing [`neutral::World`] (build the world, move the anchor,
//! step, read the body back); [`neutral`] holds everything else once: the stepping loop over
//! the grid, the continued angles, the rates at the sample instant, the tension from the
//! body's momentum balance, the energy residual, drift and slack. Only this module imports an
//! engine crate.

mod box2d;
#[cfg(test)]
mod cases;
#[cfg(feature = "mujoco")]
mod mujoco;
pub mod neutral;
mod rapier;
#[cfg(test)]
mod synthetic;

use super::{Cost, Problem, Samples, Solver};
use crate::error::SolveError;
use crate::spec::{EngineConfig, EngineName};

/// The engine solver for one configuration.
pub struct Engine {
    pub config: EngineConfig,
}

impl Solver for Engine {
    fn solve(&self, problem: &Problem, out: &mut dyn Samples) -> Result<Cost, SolveError> {
        match self.config.engine {
            EngineName::Rapier => rapier::simulate(problem, &self.config, out),
            EngineName::Box2d => box2d::simulate(problem, &self.config, out),
            #[cfg(feature = "mujoco")]
            EngineName::Mujoco => mujoco::simulate(problem, &self.config, out),
            #[cfg(not(feature = "mujoco"))]
            EngineName::Mujoco => unreachable!(
                "validation refuses [solvers].mujoco in a build without the `mujoco` feature"
            ),
        }
    }
}
