//! Classical fixed-step fourth-order Runge-Kutta, the paper's method, written for speed: the
//! state lives on the stack and a step allocates nothing. The `rk4` solver runs it on the
//! exact equations.

use super::diagnostics::{Augmented, augmented};
use super::system::{ExactSystem, OdeSystem};
use super::{Cost, Problem, Samples, Solver};
use crate::error::SolveError;
use crate::spec::TimeGrid;

/// RK4 on the exact equations with fixed step `dt_s` (s); `dt_s` divides the sample interval.
pub struct Rk4 {
    pub dt_s: f64,
}

impl Solver for Rk4 {
    fn solve(&self, problem: &Problem, out: &mut dyn Samples) -> Result<Cost, SolveError> {
        let system = ExactSystem {
            params: problem.params,
        };
        fixed_step_trajectory("rk4", &system, problem, self.dt_s, out)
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
    let mut out = Vec::with_capacity(grid.n_intervals + 1);
    let steps = integrate_each(system, y0, grid, dt, |_, y| {
        out.push(*y);
        true
    });
    (out, steps)
}

/// As [`integrate`], handing each sample `k`'s state to `on_sample` as it is reached instead
/// of keeping it; `on_sample` returning `false` stops the integration there. Returns the
/// number of steps taken.
pub fn integrate_each<S: OdeSystem<N>, const N: usize>(
    system: &S,
    y0: [f64; N],
    grid: TimeGrid,
    dt: f64,
    mut on_sample: impl FnMut(usize, &[f64; N]) -> bool,
) -> u64 {
    let per_sample = (grid.sample_s / dt).round() as u64;
    let mut y = y0;
    let mut k: u64 = 0;
    if !on_sample(0, &y) {
        return k;
    }
    for i in 1..=grid.n_intervals {
        for _ in 0..per_sample {
            y = step(system, k as f64 * dt, &y, dt);
            k += 1;
        }
        if !on_sample(i, &y) {
            break;
        }
    }
    k
}

/// Runs a fixed-step RK4 on an augmented (state + work) system into `out`, failing with the
/// first sample time at which the state stops being finite.
pub(super) fn fixed_step_trajectory<S: OdeSystem<5>>(
    id: &str,
    system: &S,
    problem: &Problem,
    dt: f64,
    out: &mut dyn Samples,
) -> Result<Cost, SolveError> {
    let grid = problem.grid;
    let mut samples = Augmented::new(problem.params, out);
    let mut diverged: Option<(usize, [f64; 5])> = None;
    let steps = integrate_each(system, augmented(problem.initial), grid, dt, |k, y| {
        if y.iter().any(|v| !v.is_finite()) {
            diverged = Some((k, *y));
            return false;
        }
        samples.push(k, grid.time(k), y);
        true
    });
    if let Some((k, y)) = diverged {
        const NAMES: [&str; 5] = ["theta", "phi", "theta_dot", "phi_dot", "the anchor's work"];
        let which: Vec<&str> = y
            .iter()
            .zip(NAMES)
            .filter(|(v, _)| !v.is_finite())
            .map(|(_, n)| n)
            .collect();
        return Err(SolveError::Failed {
            solver: id.to_string(),
            t_s: grid.time(k),
            message: format!(
                "{} no longer finite: the integration diverged (dt = {dt} s; a smaller dt may \
                 hold)",
                which.join(", ") + if which.len() == 1 { " is" } else { " are" }
            ),
        });
    }
    Ok(Cost {
        wall_s: 0.0,
        steps,
        rhs_evals: Some(4 * steps),
    })
}
