//! The one integration-test crate (built once): a module per area. Every numerical test
//! compares against an independent truth (a closed form, a different integrator or
//! formulation, or the numbers of `docs/model.md`) with a named tolerance whose origin is
//! stated beside it.

mod box2d;
mod browser;
mod checks;
mod claims;
mod cli;
mod closed_form;
mod convergence;
mod corpus;
mod diff;
mod diff_guards;
mod docs;
mod engine;
mod engine_pairs;
mod folders;
mod goldens;
mod helpers;
mod interrupts;
mod layering;
mod limits;
mod model;
mod mujoco;
mod output;
mod periodic;
mod registry;
mod report;
mod series;
mod streaming;
mod sweep;
mod sweep_data;
mod user;
mod validation;
