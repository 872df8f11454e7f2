//! Classical fixed-step fourth-order Runge-Kutta, the paper's method, written for speed: the
//! state lives on the stack and a step allocates nothing. The `rk4` solver runs it on the
//! exact equations.

use super::diagnostics::{augmented, from_augmented};
use super::system::{ExactSystem, OdeSystem};
use super::{Cost, Problem, Solver, Trajectory};
use crate::error::SolveError;
use crate::spec::TimeGrid;

/// RK4 on the exact equations with fixed step `dt_s` (s); `dt_s` divides the sample interval.
pub struct Rk4 {
    pub dt_s: f64,
}

impl Solver for Rk4 {
    fn solve(&self, problem: &Problem) -> Result<Trajectory, SolveError> {
        let system = ExactSystem {
            params: problem.params,
        };
        fixed_step_trajectory("rk4", &system, problem, self.dt_s)
    }
}

/// One classical RK4 step of size `dt` from (t, y).
#[inline]
pub fn step<S: OdeSystem<N>, const N: usize>(
    system: &S,
    t: f64,
    y: &[f64; N],
    dt: f64,
) -> [f64; N] {
    let k1 = system.rhs(t, y);
    let k2 = system.rhs(t + 0.5 * dt, &axpy(y, 0.5 * dt, &k1));
    let k3 = system.rhs(t + 0.5 * dt, &axpy(y, 0.5 * dt, &k2));
    let k4 = system.rhs(t + dt, &axpy(y, dt, &k3));
    let mut out = *y;
    for i in 0..N {
        out[i] += dt / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
    }
    out
}

#[inline]
fn axpy<const N: usize>(y: &[f64; N], a: f64, k: &[f64; N]) -> [f64; N] {
    let mut out = *y;
    for i in 0..N {
        out[i] += a * k[i];
    }
    out
}

/// Integrates `system` from `y0` at t = 0 with fixed step `dt` and returns the states at the
/// grid's sample times and the number of steps. Step times are computed as a multiple of `dt`
/// so that no rounding error accumulates in t.
pub fn integrate<S: OdeSystem<N>, const N: usize>(
    system: &S,
    y0: [f64; N],
    grid: TimeGrid,
    dt: f64,
) -> (Vec<[f64; N]>, u64) {
    let per_sample = (grid.sample_s / dt).round() as u64;
    let mut out = Vec::with_capacity(grid.n_intervals + 1);
    let mut y = y0;
    out.push(y);
    let mut k: u64 = 0;
    for _ in 0..grid.n_intervals {
        for _ in 0..per_sample {
            y = step(system, k as f64 * dt, &y, dt);
            k += 1;
        }
        out.push(y);
    }
    (out, k)
}

/// Runs a fixed-step RK4 on an augmented (state + work) system and packs the trajectory,
/// failing with the first time the state stops being finite.
pub(super) fn fixed_step_trajectory<S: OdeSystem<5>>(
    id: &str,
    system: &S,
    problem: &Problem,
    dt: f64,
) -> Result<Trajectory, SolveError> {
    let (ys, steps) = integrate(system, augmented(problem.initial), problem.grid, dt);
    let t = problem.grid.times();
    if let Some(k) = ys.iter().position(|y| y.iter().any(|v| !v.is_finite())) {
        const NAMES: [&str; 5] = ["theta", "phi", "theta_dot", "phi_dot", "the anchor's work"];
        let which: Vec<&str> = ys[k]
            .iter()
            .zip(NAMES)
            .filter(|(v, _)| !v.is_finite())
            .map(|(_, n)| n)
            .collect();
        return Err(SolveError::Failed {
            solver: id.to_string(),
            t_s: t[k],
            message: format!(
                "{} no longer finite: the integration diverged (dt = {dt} s; a smaller dt may \
                 hold)",
                which.join(", ") + if which.len() == 1 { " is" } else { " are" }
            ),
        });
    }
    let cost = Cost {
        wall_s: 0.0,
        steps,
        rhs_evals: Some(4 * steps),
    };
    Ok(from_augmented(problem.params, t, &ys, cost))
}
