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

use super::metrics::{self, ErrorMetrics};
use crate::error::SolveError;
use crate::model::State;
use crate::solvers::{self, Problem, Trajectory};
use crate::spec::{SolverSpec, Tolerances};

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

/// The extrapolated trajectory and its error against the reference.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Extrapolated {
    /// The integer order p used.
    pub order: u32,
    /// The larger of its theta and phi max-abs errors against the reference, rad.
    pub error: f64,
    pub metrics: ErrorMetrics,
    /// Its states on the sample grid (written as `<solver>.extrapolated.csv`).
    #[serde(skip)]
    pub states: Vec<State>,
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
    let finer = solvers::run(&tight, problem)?;
    Ok(angle_difference(states, &finer.states))
}

/// Reruns `spec` (whose run at its own dt is `base`) at dt/2, ..., dt/2^(levels-1) and
/// analyses the levels against `reference` (whose response amplitudes are `amplitudes`, and
/// whose own accuracy is `yardstick` rad, measured by the caller).
pub fn study(
    problem: &Problem,
    reference: &[State],
    amplitudes: &[f64; 4],
    yardstick: f64,
    spec: &SolverSpec,
    base: &Trajectory,
    levels: u32,
) -> Result<Convergence, SolveError> {
    let dt0 = spec
        .dt_s()
        .expect("convergence studies take fixed-step solvers");
    let substeps = match spec {
        SolverSpec::Engine(c) => Some(c.substeps),
        _ => None,
    };
    // The finer levels are independent runs: on the current rayon pool, finest (dearest)
    // first, collected back in level order.
    use rayon::prelude::*;
    let finer: Vec<(f64, Trajectory)> = (1..levels)
        .rev()
        .collect::<Vec<u32>>()
        .par_iter()
        .with_max_len(1)
        .map(|&k| {
            let dt = dt0 / 2f64.powi(k as i32);
            let finer = spec.with_dt(dt).expect("fixed-step");
            solvers::run(&finer, problem).map(|t| (dt, t))
        })
        .collect::<Result<Vec<_>, SolveError>>()?;
    let mut runs: Vec<(f64, Trajectory)> = vec![(dt0, base.clone())];
    runs.extend(finer.into_iter().rev());
    let angle_error =
        |states: &[State]| metrics::against(reference, states, amplitudes).angle_error();
    let mut out: Vec<Level> = Vec::with_capacity(runs.len());
    for (dt, t) in &runs {
        let error = angle_error(&t.states);
        out.push(Level {
            dt_s: *dt,
            substeps,
            error,
            order: out.last().map(|l| (l.error / error).log2()),
            wall_s: t.cost.wall_s,
        });
    }
    let differences: Vec<f64> = runs
        .windows(2)
        .map(|w| angle_difference(&w[0].1.states, &w[1].1.states))
        .collect();
    let self_order = (differences.len() >= 2)
        .then(|| {
            let n = differences.len();
            (differences[n - 2] / differences[n - 1]).log2()
        })
        .filter(|p| p.is_finite());
    let amplitude = amplitudes[0].max(amplitudes[1]);
    let resolution = (ROUND_OFF * amplitude).max(YARDSTICK_MARGIN * yardstick);
    let finest = out.last().expect("at least one level").error;
    let coarsest = out[0].error;
    let settled = differences.last().is_some_and(|&d| d <= SETTLED * finest);
    let orders: Vec<f64> = out.iter().filter_map(|l| l.order).collect();
    let rising = orders.len() >= 2 && orders[orders.len() - 1] > orders[orders.len() - 2] + RISING;
    // The extrapolation, wherever the levels have a self-convergence order: also for a solver
    // settled in dt (paper-ode: RK4 converging on its own ODE at order 4) or within the
    // resolution, so that every study reports its extrapolated error.
    let converging = self_order.filter(|&p| p >= 0.5);
    let extrapolated = converging.map(|p| {
        let order = p.round().clamp(1.0, 8.0) as u32;
        let (coarse, fine) = (
            &runs[runs.len() - 2].1.states,
            &runs[runs.len() - 1].1.states,
        );
        let factor = 1.0 / (2f64.powi(order as i32) - 1.0);
        let states: Vec<State> = coarse
            .iter()
            .zip(fine)
            .map(|(c, f)| std::array::from_fn(|q| f[q] + (f[q] - c[q]) * factor))
            .collect();
        let metrics = metrics::against(reference, &states, amplitudes);
        Extrapolated {
            order,
            error: metrics.angle_error(),
            metrics,
            states,
        }
    });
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
    Ok(Convergence {
        levels: out,
        resolution,
        differences,
        self_order,
        extrapolated,
        finding,
    })
}

/// max over the samples of |a - b| in theta and phi, rad.
fn angle_difference(a: &[State], b: &[State]) -> f64 {
    a.iter().zip(b).fold(0.0_f64, |m, (x, y)| {
        m.max((x[0] - y[0]).abs()).max((x[1] - y[1]).abs())
    })
}
