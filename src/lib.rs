//! solidpend cross-validates an analytic model of a rigid-body pendulum, a heavy solid hung on
//! a short string whose top point moves on an ellipse, against independent numerical solvers.
//!
//! The data flow is one way: [`scenario`] (TOML) -> [`model`] (parameters, equations) ->
//! [`solvers`] (trajectories on one time grid) -> [`compare`] (metrics) -> [`output`] (CSV,
//! JSON). [`series`] holds the paper's analytic series and a valid expansion; [`periodic`] finds the exact periodic orbit the comparisons start from; [`run`] ties
//! the stages together for the command line.

pub mod check;
pub mod compare;
pub mod convergence;
pub mod error;
pub mod model;
pub mod output;
pub mod periodic;
pub mod report;
pub mod run;
pub mod scenario;
pub mod series;
pub mod solvers;
pub mod warnings;
