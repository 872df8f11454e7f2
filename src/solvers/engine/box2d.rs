//! Box2D v3 as an engine (skeleton: to be written).

use crate::error::SolveError;
use crate::solvers::{Cost, Problem, Samples};
use crate::spec::{EngineConfig, SolverSpec};

/// Runs Box2D over the problem's grid.
pub(super) fn simulate(
    _problem: &Problem,
    config: &EngineConfig,
    _out: &mut dyn Samples,
) -> Result<Cost, SolveError> {
    Err(SolveError::Failed {
        solver: SolverSpec::Engine(*config).id().to_string(),
        t_s: 0.0,
        message: "not written yet".into(),
    })
}
