//! The solver implementations and the one place a validated [`SolverSpec`] becomes a running
//! [`Solver`] ([`build`]).
//!
//! Each solver lives in its own module and pushes its output, one [`Sample`] at a time, on the
//! scenario's common sample grid into a [`Samples`] sink, in the paper's convention (theta, phi
//! from the downward vertical, rad and rad/s), with its diagnostics beside each state. So a
//! caller holds only what it keeps: the analysis folds samples into metrics as they arrive,
//! and a [`Trajectory`] (what [`run`] returns) collects them all. Solvers do no I/O and never
//! re-check their input. A new solver is one module here, one [`SolverId`](crate::spec::SolverId) in the
//! registry and one arm in [`build`].

mod diagnostics;
pub mod dop853;
pub mod engine;
pub mod formula;
pub mod imported;
pub mod paper_ode;
pub mod paper_ode_consistent;
pub mod reference;
pub mod rk4;
pub mod series;
pub mod system;

use std::time::Instant;

use serde::Serialize;

use crate::error::SolveError;
use crate::model::{Groups, Params, State};
use crate::spec::{Body, SolverId, SolverSpec, TimeGrid};

/// The one place a spec becomes a solver.
pub fn build(spec: &SolverSpec) -> Box<dyn Solver> {
    match *spec {
        SolverSpec::Reference(tol) => Box::new(reference::Reference { tol }),
        SolverSpec::FixedStep { id, dt_s } => match id {
            SolverId::Rk4 => Box::new(rk4::Rk4 { dt_s }),
            SolverId::PaperOde => Box::new(paper_ode::PaperOde { dt_s }),
            SolverId::PaperOdeConsistent => {
                Box::new(paper_ode_consistent::PaperOdeConsistent { dt_s })
            }
            other => unreachable!("{other} is not a fixed-step solver (validation checks kinds)"),
        },
        SolverSpec::Engine(config) => Box::new(engine::Engine { config }),
        SolverSpec::Series(spec) => Box::new(series::Series { spec }),
        SolverSpec::Formula(ref spec) => Box::new(formula::FormulaSolver { spec: spec.clone() }),
        SolverSpec::Imported(ref spec) => Box::new(imported::Imported { spec: spec.clone() }),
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

/// A [`Trajectory`]'s diagnostics, the columns of its [`Sample`]s' (absent: `None`), each on
/// the trajectory's sample grid.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Diagnostics {
    /// The string tension, N: the exact model's for the ODE solvers, the joint's for the
    /// engine (negative: a real string would be slack).
    pub tension: Option<Vec<f64>>,
    /// E(t) - E(0) - W(t), J, with W the work the anchor has done along this trajectory.
    pub energy_residual: Option<Vec<f64>>,
    /// The engine's string-length error |O1 O2| - l, m.
    pub drift: Option<Vec<f64>>,
    /// Whether the engine's rope carried no force in the step that ended at the sample.
    pub slack: Option<Vec<bool>>,
}

/// One sample of a solver's output: the state at sample `k` of the grid (time `t`) and the
/// diagnostics the solver provides (each `None` when it does not; a solver provides the same
/// ones at every sample).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    pub k: usize,
    /// s.
    pub t: f64,
    pub state: State,
    /// The string tension, N: the exact model's at the sampled state for the ODE solvers, the
    /// joint's for the engine (negative: a real string would be slack).
    pub tension: Option<f64>,
    /// E(t) - E(0) - W(t), J, with W the work the anchor has done along this trajectory.
    pub energy_residual: Option<f64>,
    /// The engine's string-length error |O1 O2| - l, m.
    pub drift: Option<f64>,
    /// Whether the engine's rope carried no force in the step that ended at the sample.
    pub slack: Option<bool>,
}

impl Sample {
    /// A bare state at sample `k`, time `t`, without diagnostics.
    pub fn bare(k: usize, t: f64, state: State) -> Sample {
        Sample {
            k,
            t,
            state,
            tension: None,
            energy_residual: None,
            drift: None,
            slack: None,
        }
    }
}

/// Where a solver's samples go, in grid order, as they are made.
pub trait Samples {
    fn push(&mut self, sample: &Sample);
}

/// A solver's result on the common grid, every sample kept.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Trajectory {
    /// Sample times, s (the grid's).
    pub t: Vec<f64>,
    /// States at the sample times.
    pub states: Vec<State>,
    /// Per-sample diagnostics beside the states.
    pub diagnostics: Diagnostics,
    pub cost: Cost,
}

impl Samples for Trajectory {
    fn push(&mut self, s: &Sample) {
        let first = self.t.is_empty();
        self.t.push(s.t);
        self.states.push(s.state);
        let d = &mut self.diagnostics;
        for (column, value) in [
            (&mut d.tension, s.tension),
            (&mut d.energy_residual, s.energy_residual),
            (&mut d.drift, s.drift),
        ] {
            if first && value.is_some() {
                *column = Some(Vec::new());
            }
            if let (Some(c), Some(v)) = (column.as_mut(), value) {
                c.push(v);
            }
        }
        if first && s.slack.is_some() {
            d.slack = Some(Vec::new());
        }
        if let (Some(c), Some(v)) = (d.slack.as_mut(), s.slack) {
            c.push(v);
        }
    }
}

/// A solver: one required method, pure computation. It pushes every sample of the grid into
/// `out` in order and returns what it spent; on failure it stops where it failed (the
/// samples pushed so far are then incomplete).
pub trait Solver {
    fn solve(&self, problem: &Problem, out: &mut dyn Samples) -> Result<Cost, SolveError>;
}

/// Builds and runs one solver into `out`, timing it.
pub fn stream(
    spec: &SolverSpec,
    problem: &Problem,
    out: &mut dyn Samples,
) -> Result<Cost, SolveError> {
    let start = Instant::now();
    let mut out = Interruptible(out);
    let mut cost = build(spec).solve(problem, &mut out)?;
    cost.wall_s = start.elapsed().as_secs_f64();
    Ok(cost)
}

/// A sink that checks for an interruption ([`crate::interrupt`]) before passing each sample
/// on: every solver's samples pass through one, so a run stops within a sample.
struct Interruptible<'a>(&'a mut dyn Samples);

impl Samples for Interruptible<'_> {
    #[inline]
    fn push(&mut self, sample: &Sample) {
        crate::interrupt::check();
        self.0.push(sample);
    }
}

/// Builds and runs one solver, timing it, and keeps every sample.
pub fn run(spec: &SolverSpec, problem: &Problem) -> Result<Trajectory, SolveError> {
    let mut trajectory = Trajectory::default();
    trajectory.cost = stream(spec, problem, &mut trajectory)?;
    Ok(trajectory)
}
