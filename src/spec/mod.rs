//! The vocabulary that the scenario, the solvers, the analysis and the renderers all speak:
//! the solver registry ([`SolverId`] and each solver's settings), the body and its shape, the
//! compared quantities, error metrics and `[check]` bounds, and the sample grid. It imports
//! nothing of ours above [`crate::model`], so every layer above may use it without a cycle.
//!
//! The enums here deserialize straight from the scenario's TOML (kebab-case), so the list of
//! valid values in a rejection is generated from the enum, never typed by hand.

mod body;
mod check;
mod solver;

pub use body::{Body, Shape, ShapeKind, is_strictly_convex_ccw, signed_area2};
pub use check::{Bound, Metric, Quantity};
pub use solver::{
    BUILTIN, CONVERGENCE_LEVELS, EngineConfig, EngineModel, EngineName, FORMULA_PREFIX,
    FormulaSpec, IMPORTED_PREFIX, ImportSpec, Integrator, Interpolation, Let, MAX_USER_NAME,
    Precision, SeriesSpec, SeriesVariant, SolverId, SolverKind, SolverSpec, StringModel, TimeGrid,
    Tolerances, UserName, valid_user_name,
};
