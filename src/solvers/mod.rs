//! The solver abstraction and the registry of solvers.
//!
//! A [`SolverSpec`] is the validated choice a scenario makes (one arm per solver); [`build`]
//! matches it to a [`Solver`] in exactly one place. Each solver lives in its own module and
//! returns a [`Trajectory`] on the scenario's common sample grid, in the paper's convention
//! (theta, phi from the downward vertical, rad and rad/s). Solvers do no I/O and never re-check
//! their input. A new solver (the physics engine, the analytic series) is one module plus one
//! arm here.

mod diagnostics;
pub mod dop853;
pub mod engine;
pub mod paper_ode;
pub mod reference;
pub mod rk4;
pub mod series;
pub mod system;

use std::time::Instant;

use serde::Serialize;

use crate::error::SolveError;
use crate::model::{Groups, Params, State};
use crate::scenario::Body;

pub use diagnostics::diagnostic_columns;

/// Tolerances of an adaptive integrator (relative and absolute, per state component).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Tolerances {
    pub rtol: f64,
    pub atol: f64,
}

/// The validated configuration of one solver, as chosen by a scenario's `[solvers]` table.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(tag = "solver", rename_all = "kebab-case")]
pub enum SolverSpec {
    /// DOP853 on the exact equations: the yardstick every other solver is compared with.
    Reference(Tolerances),
    /// Classical RK4 on the exact equations, fixed step `dt_s` (s).
    Rk4 { dt_s: f64 },
    /// Classical RK4 on the paper's eqs. (13)-(14) as printed, fixed step `dt_s` (s).
    PaperOde { dt_s: f64 },
    /// The rapier2d physics engine with one string formulation.
    Engine(engine::EngineConfig),
    /// One variant of the analytic series, evaluated in closed form.
    Series(crate::series::Variant),
}

impl SolverSpec {
    /// The solver's id, as used on the command line and in output file names.
    pub fn id(&self) -> &'static str {
        match self {
            SolverSpec::Reference(_) => "reference",
            SolverSpec::Rk4 { .. } => "rk4",
            SolverSpec::PaperOde { .. } => "paper-ode",
            SolverSpec::Engine(c) => match c.string {
                engine::StringModel::Distance => "rapier-distance",
                engine::StringModel::Rope => "rapier-rope",
                engine::StringModel::Multibody => "rapier-multibody",
            },
            SolverSpec::Series(v) => match v {
                crate::series::Variant::Printed => "series-printed",
                crate::series::Variant::Corrected => "series-corrected",
                crate::series::Variant::SmallForcing { .. } => "series-small-forcing",
            },
        }
    }
}

/// Every solver id this build knows, for messages and `--solvers` checking.
pub const KNOWN_IDS: &[&str] = &[
    "reference",
    "rk4",
    "paper-ode",
    "rapier-distance",
    "rapier-rope",
    "rapier-multibody",
    "series-printed",
    "series-corrected",
    "series-small-forcing",
];

/// The one place a spec becomes a solver.
pub fn build(spec: &SolverSpec) -> Box<dyn Solver> {
    match *spec {
        SolverSpec::Reference(tol) => Box::new(reference::Reference { tol }),
        SolverSpec::Rk4 { dt_s } => Box::new(rk4::Rk4 { dt_s }),
        SolverSpec::PaperOde { dt_s } => Box::new(paper_ode::PaperOde { dt_s }),
        SolverSpec::Engine(config) => Box::new(engine::Engine { config }),
        SolverSpec::Series(variant) => Box::new(series::Series { variant }),
    }
}

/// The common output grid: samples at t_k = k `sample_s`, k = 0..=`n_intervals`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TimeGrid {
    /// Time between samples, s.
    pub sample_s: f64,
    /// Number of sample intervals; there are `n_intervals + 1` samples.
    pub n_intervals: usize,
}

impl TimeGrid {
    /// The sample times, s. Computed as k * sample so that no rounding error accumulates.
    pub fn times(&self) -> Vec<f64> {
        (0..=self.n_intervals)
            .map(|k| k as f64 * self.sample_s)
            .collect()
    }

    /// The final time, s.
    pub fn duration_s(&self) -> f64 {
        self.n_intervals as f64 * self.sample_s
    }
}

/// What every solver is given: a valid model, an initial state at t = 0 and the output grid.
#[derive(Clone, Copy, Debug)]
pub struct Problem<'a> {
    pub params: &'a Params,
    pub groups: &'a Groups,
    /// How the body was given: the engine uses a shape as its collider.
    pub body: &'a Body,
    pub initial: State,
    pub grid: TimeGrid,
}

/// One named per-sample diagnostic of a trajectory, with its unit.
#[derive(Clone, Debug, PartialEq)]
pub struct Column {
    pub name: &'static str,
    pub unit: &'static str,
    pub values: Vec<f64>,
}

/// What a solver spent. `wall_s` is filled by [`run`], not by the solver.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Cost {
    /// Wall-clock time of the solve, s.
    pub wall_s: f64,
    /// Integration steps taken (accepted and rejected for adaptive solvers).
    pub steps: u64,
    /// Right-hand-side evaluations; `None` for the engine, which evaluates no equations.
    pub rhs_evals: Option<u64>,
}

/// A solver's result on the common grid.
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    /// Sample times, s (the grid's).
    pub t: Vec<f64>,
    /// States at the sample times.
    pub states: Vec<State>,
    /// Extra per-sample diagnostics, written after the state in the CSV.
    pub columns: Vec<Column>,
    pub cost: Cost,
}

/// A solver: one required method, pure computation.
pub trait Solver {
    fn solve(&self, problem: &Problem) -> Result<Trajectory, SolveError>;
}

/// Builds and runs one solver, timing it.
pub fn run(spec: &SolverSpec, problem: &Problem) -> Result<Trajectory, SolveError> {
    let start = Instant::now();
    let mut trajectory = build(spec).solve(problem)?;
    trajectory.cost.wall_s = start.elapsed().as_secs_f64();
    Ok(trajectory)
}
