//! Convergence inside the analysis: a fixed-step solver rerun at dt/2, dt/4, ... and what that
//! says about it. One run at one dt cannot tell a modelling disagreement from discretisation
//! error; the levels can:
//!
//! - each level's error against the reference, and the observed order between levels;
//! - the self-convergence order p, from the differences between successive levels alone
//!   (no reference needed): d_k = max |x(dt_k) - x(dt_k+1)| over theta and phi, p = log2 of
//!   the last two d's ratio;
//! - the Richardson extrapolation of the two finest levels at the integer order nearest p,
//!   x = x_f + (x_f - x_c) / (2^p - 1), and its error against the reference;
//! - a [`Finding`]: the solver converges to the exact equations (the extrapolation removes the
//!   error, or brings it within the reference's own accuracy), converges to something else
//!   (the levels agree with each other but not with the reference), is not yet in its
//!   asymptotic range (its observed order is still rising), agrees with the reference to the
//!   reference's own accuracy at every level, or does not converge at all.
//!
//! The reference's own accuracy (the yardstick's resolution) is measured, not assumed: the
//! analysis reruns it at 100x tighter tolerances and takes their difference.

use serde::Serialize;

mod levels;

use super::metrics::ErrorMetrics;
use crate::error::SolveError;
use crate::model::State;
use crate::solvers::{self, Cost, Problem, Sample, Samples};
use crate::spec::{SolverSpec, Tolerances};
use levels::{AngleGap, LevelFold, Stored, replay};

/// An angle error below this fraction of the angle amplitude is rounding: about 1e5 ulps of
/// the response, far below any discretisation error of a solver worth studying (rk4 on the
/// paper scenarios sits at 3e-13 of its amplitude, a converging engine at 1e-6).
pub const ROUND_OFF: f64 = 1e-11;
/// The resolution is this many times the reference's measured self-difference: the estimate
/// is the error of the looser run only if the tighter one is much better, so leave a margin.
pub const YARDSTICK_MARGIN: f64 = 2.0;
/// An observed order that rises by more than this from one level to the next is still in the
/// pre-asymptotic range (the rope on fast-mode.toml: 0.27, 0.76, then 0.88, 0.95).
pub const RISING: f64 = 0.1;
/// Levels that differ from each other by less than this fraction of their error against the
/// reference have converged in dt: what error is left is not discretisation.
pub const SETTLED: f64 = 1e-3;
/// The extrapolation explains a level's error when it takes at least this factor off it.
pub const EXPLAINED: f64 = 4.0;

/// One refinement level.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Level {
    /// The step, s.
    pub dt_s: f64,
    /// The engine's substeps per step (the same at every level); `None` for the ODE solvers.
    pub substeps: Option<usize>,
    /// The larger of the theta and phi max-abs errors against the reference, rad.
    pub error: f64,
    /// log2 of the previous level's error over this one's.
    pub order: Option<f64>,
    /// Wall time, s: in run.json, not in the reproducible files.
    #[serde(skip)]
    pub wall_s: f64,
}

/// What the levels say about the solver.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(tag = "finding", rename_all = "kebab-case")]
pub enum Finding {
    /// The levels converge at `order` and the extrapolation takes the error off (or the finest
    /// level or the extrapolation reaches the reference's resolution): the solver converges to
    /// the exact equations.
    ToExact { order: f64 },
    /// The levels converge (at `order`, or are already settled in dt when `None`) to a limit
    /// that stays away from the exact equations.
    ToSomethingElse { order: Option<f64> },
    /// Every level, the coarsest too, agrees with the reference to within the reference's own
    /// accuracy (or to rounding).
    WithinResolution,
    /// The observed order is still rising between levels (`orders`): not yet asymptotic.
    PreAsymptotic,
    /// The differences between levels do not shrink: a precision floor, or chaos.
    NoConvergence,
}

/// The extrapolated trajectory's error against the reference (its states are written, as they
/// are computed, as `<solver>.extrapolated.csv`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Extrapolated {
    /// The integer order p used.
    pub order: u32,
    /// The larger of its theta and phi max-abs errors against the reference, rad.
    pub error: f64,
    pub metrics: ErrorMetrics,
}

/// A finished convergence study of one solver.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Convergence {
    pub levels: Vec<Level>,
    /// The smallest error the reference can resolve here, rad: its measured self-difference
    /// (times a margin) or rounding, whichever is larger.
    pub resolution: f64,
    /// The differences between successive levels, rad.
    pub differences: Vec<f64>,
    /// The self-convergence order from the last two differences.
    pub self_order: Option<f64>,
    pub extrapolated: Option<Extrapolated>,
    #[serde(flatten)]
    pub finding: Finding,
}

/// The tightest relative tolerance the yardstick's self-check asks of DOP853: near f64's
/// epsilon the controller only chases rounding.
pub const TIGHTEST_RTOL: f64 = 1e-14;

/// The reference's own accuracy: the max theta/phi difference (rad) between its trajectory
/// `states` (made with `spec`) and a rerun at 100x tighter tolerances.
pub fn yardstick(
    problem: &Problem,
    spec: &SolverSpec,
    states: &[State],
) -> Result<f64, SolveError> {
    let SolverSpec::Reference(tol) = *spec else {
        return Ok(0.0);
    };
    let tight = SolverSpec::Reference(Tolerances {
        rtol: (tol.rtol / 100.0).max(TIGHTEST_RTOL),
        atol: tol.atol / 100.0,
    });
    let mut gap = AngleGap {
        against: states,
        gap: 0.0,
    };
    solvers::stream(&tight, problem, &mut gap)?;
    Ok(gap.gap)
}

/// What a study measured, before the reference's own accuracy decides what it means.
#[derive(Clone, Debug, PartialEq)]
pub struct Measured {
    pub levels: Vec<Level>,
    pub differences: Vec<f64>,
    pub self_order: Option<f64>,
    pub extrapolated: Option<Extrapolated>,
}

/// Where a study's extrapolated trajectory goes: a scratch file the finest level is spilled
/// to (read back once the order is known) and the sink its samples are written into.
pub struct Extrapolation<'a> {
    pub scratch: std::fs::File,
    pub open: &'a (dyn Fn() -> Option<Box<dyn Samples + Send + 'a>> + Sync),
}

/// The study of `spec` at dt, dt/2, ..., dt/2^(levels-1), against `reference` (whose response
/// amplitudes are `amplitudes`). The run at dt itself is the solver's main run: its samples
/// go to `base` as it is made, and its cost is returned beside the study. A finer level that
/// fails fails the study (the inner error) but not the main run (the outer one).
///
/// Memory does not grow with the levels: the coarse level of the extrapolation (dt/2^(n-2))
/// runs first and is kept whole; the coarser levels down to the main run follow, each kept as
/// theta and phi only until the next has been compared with it; the finest level, last, is
/// folded against the coarse one at every candidate order, and spilled to
/// `extrapolation`'s scratch file so that the extrapolated trajectory can be written once its
/// order is known. With three levels (the default), one level is held: 32 bytes a sample.
pub fn study(
    problem: &Problem,
    reference: &[State],
    amplitudes: &[f64; 4],
    spec: &SolverSpec,
    levels: u32,
    base: &mut (dyn Samples + Send),
    extrapolation: Option<Extrapolation>,
) -> Result<(Cost, Result<Measured, SolveError>), SolveError> {
    let dt0 = spec
        .dt_s()
        .expect("convergence studies take fixed-step solvers");
    assert!(levels >= 3, "a study takes at least three levels");
    let n = levels as usize;
    let samples = problem.grid.n_samples();
    let substeps = match spec {
        SolverSpec::Engine(c) => Some(c.substeps),
        _ => None,
    };
    let dt = |k: usize| dt0 / 2f64.powi(k as i32);
    let at = |k: usize| spec.with_dt(dt(k)).expect("fixed-step");
    let failed = |id: &str, message: String| SolveError::Failed {
        solver: id.to_string(),
        t_s: 0.0,
        message,
    };
    // (level, cost, error against the reference, difference from the next finer level)
    let mut runs: Vec<(usize, Cost, f64, f64)> = Vec::with_capacity(n);
    // The coarse level of the extrapolation, kept whole.
    let mut fold = LevelFold::new(reference).storing(true, samples);
    let coarse_cost = match solvers::stream(&at(n - 2), problem, &mut fold) {
        Ok(c) => c,
        // The study fails; the main run is still made.
        Err(e) => return Ok((solvers::stream(spec, problem, base)?, Err(e))),
    };
    let coarse_error = fold.error;
    let coarse = fold.stored().expect("stored");
    let Stored::Full(coarse_states) = &coarse else {
        unreachable!("stored whole")
    };
    // The coarser levels, finer first, each compared with the one run before it and kept as
    // angles for the next; the last is the main run, whose samples go to `base`.
    let mut next: Option<Stored> = None;
    for k in (1..n - 2).rev() {
        let mut fold = LevelFold::new(reference)
            .against(next.as_ref().unwrap_or(&coarse))
            .storing(false, samples);
        match solvers::stream(&at(k), problem, &mut fold) {
            Ok(cost) => runs.push((k, cost, fold.error, fold.difference)),
            Err(e) => return Ok((solvers::stream(spec, problem, base)?, Err(e))),
        }
        let stored = fold.stored();
        drop(fold);
        next = stored;
    }
    let mut fold = LevelFold::new(reference)
        .against(next.as_ref().unwrap_or(&coarse))
        .tee(base);
    // The main run's own failure is the run's.
    let base_cost = solvers::stream(spec, problem, &mut fold)?;
    runs.push((0, base_cost, fold.error, fold.difference));
    drop(fold);
    drop(next);
    // The finest level, against the coarse one; spilled when its extrapolation is written.
    let scratch = extrapolation.as_ref().map(|e| &e.scratch);
    let mut fold = LevelFold::new(reference)
        .against(&coarse)
        .extrapolating(coarse_states, scratch);
    let finest_cost = match solvers::stream(&at(n - 1), problem, &mut fold) {
        Ok(c) => c,
        Err(e) => return Ok((base_cost, Err(e))),
    };
    // The difference of levels n - 2 and n - 1 is measured on the finest.
    runs.push((n - 2, coarse_cost, coarse_error, fold.difference));
    runs.push((n - 1, finest_cost, fold.error, f64::NAN));
    let (candidates, spill_error) = fold.finish_extrapolation();
    runs.sort_by_key(|r| r.0);
    let mut out: Vec<Level> = Vec::with_capacity(n);
    for &(k, cost, error, _) in &runs {
        out.push(Level {
            dt_s: dt(k),
            substeps,
            error,
            order: out.last().map(|l| (l.error / error).log2()),
            wall_s: cost.wall_s,
        });
    }
    let differences: Vec<f64> = runs[..n - 1].iter().map(|r| r.3).collect();
    let self_order =
        Some((differences[n - 3] / differences[n - 2]).log2()).filter(|p| p.is_finite());
    let extrapolated = self_order.filter(|&p| p >= 0.5).map(|p| {
        let order = p.round().clamp(1.0, 8.0) as u32;
        let metrics = candidates[(order - 1) as usize].metrics(reference.len(), amplitudes);
        Extrapolated {
            order,
            error: metrics.angle_error(),
            metrics,
        }
    });
    // The extrapolated trajectory, from the spill. Its failure fails the study, not the run.
    if let (Some(e), Some(x)) = (&extrapolation, &extrapolated) {
        if let Some(err) = spill_error {
            let message = format!("its extrapolation could not be spilled to disk: {err}");
            return Ok((base_cost, Err(failed(spec.id().as_str(), message))));
        }
        if let Some(mut sink) = (e.open)()
            && let Err(err) = replay(&e.scratch, coarse_states, x.order, problem.grid, &mut *sink)
        {
            let message = format!("its extrapolation could not be read back: {err}");
            return Ok((base_cost, Err(failed(spec.id().as_str(), message))));
        }
    }
    Ok((
        base_cost,
        Ok(Measured {
            levels: out,
            differences,
            self_order,
            extrapolated,
        }),
    ))
}

/// The whole study, its main run's samples dropped: for callers that only want the levels.
pub fn study_levels(
    problem: &Problem,
    reference: &[State],
    amplitudes: &[f64; 4],
    yardstick: f64,
    spec: &SolverSpec,
    levels: u32,
) -> Result<Convergence, SolveError> {
    struct Discard;
    impl Samples for Discard {
        fn push(&mut self, _: &Sample) {}
    }
    let (_, measured) = study(
        problem,
        reference,
        amplitudes,
        spec,
        levels,
        &mut Discard,
        None,
    )?;
    Ok(measured?.conclude(amplitudes, yardstick))
}

impl Measured {
    /// What the levels say, given the reference's measured own accuracy `yardstick` (rad) and
    /// its response `amplitudes`.
    pub fn conclude(self, amplitudes: &[f64; 4], yardstick: f64) -> Convergence {
        let Measured {
            levels: out,
            differences,
            self_order,
            extrapolated,
        } = self;
        let amplitude = amplitudes[0].max(amplitudes[1]);
        let resolution = (ROUND_OFF * amplitude).max(YARDSTICK_MARGIN * yardstick);
        let finest = out.last().expect("at least one level").error;
        let coarsest = out[0].error;
        let settled = differences.last().is_some_and(|&d| d <= SETTLED * finest);
        let orders: Vec<f64> = out.iter().filter_map(|l| l.order).collect();
        let rising =
            orders.len() >= 2 && orders[orders.len() - 1] > orders[orders.len() - 2] + RISING;
        // The extrapolation, wherever the levels have a self-convergence order: also for a
        // solver settled in dt (paper-ode: RK4 converging on its own ODE at order 4) or within
        // the resolution, so that every study reports its extrapolated error.
        let converging = self_order.filter(|&p| p >= 0.5);
        let finding = if coarsest <= resolution {
            Finding::WithinResolution
        } else if settled {
            Finding::ToSomethingElse { order: None }
        } else {
            match (converging, &extrapolated) {
                (Some(p), Some(e)) => {
                    let reaches = e.error <= resolution || finest <= resolution;
                    if e.error * EXPLAINED <= finest || reaches {
                        Finding::ToExact { order: p }
                    } else if rising {
                        Finding::PreAsymptotic
                    } else {
                        Finding::ToSomethingElse { order: Some(p) }
                    }
                }
                _ => Finding::NoConvergence,
            }
        };
        Convergence {
            levels: out,
            resolution,
            differences,
            self_order,
            extrapolated,
            finding,
        }
    }
}
