//! solidpend cross-validates an analytic model of a rigid-body pendulum, a heavy solid hung on
//! a short string whose top point moves on an ellipse, against independent numerical solvers.
//!
//! The modules are layered; each imports only those below it (ARCHITECTURE.md states the
//! rules and a test enforces them):
//!
//! - [`error`], [`model`]: typed errors; parameters, equations, groups, diagnostics.
//! - [`spec`]: the vocabulary every layer speaks: the solver registry, bodies, quantities,
//!   metrics and bounds.
//! - [`series`]: the analytic series in closed form.
//! - [`solvers`]: the implementations, each built from its spec.
//! - [`scenario`]: TOML -> a validated [`scenario::Scenario`].
//! - [`periodic`]: the exact periodic orbit and its Floquet multipliers.
//! - [`analysis`]: a scenario -> an [`analysis::Analysis`] (runs, metrics, warnings, checks).
//! - [`convergence`]: studies made of many runs.
//! - [`render`]: every output format, pure; [`output`]: writing the bytes into place.

pub mod analysis;
pub mod claims;
pub mod convergence;
pub mod diff;
pub mod error;
pub mod formula;
pub mod import;
pub mod interrupt;
pub mod model;
pub mod output;
pub mod periodic;
pub mod render;
pub mod scenario;
pub mod series;
pub mod solvers;
pub mod spec;
pub mod sweep;
