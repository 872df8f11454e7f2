//! The adaptive high-order integrator behind the `reference` solver and Newton shooting:
//! DOP853 (Hairer's 8(5,3) Dormand-Prince pair) from the `differential-equations` crate,
//! wrapped for our fixed-size systems. Outputs are step ends, never interpolated (see [`solve`]).
//!
//! The crate is trusted as the yardstick only because a test shows it reaching 1e-10 on a
//! time-dependent problem with a closed-form solution (a forced harmonic oscillator).

use differential_equations::ode::OrdinaryNumericalMethod;
use differential_equations::prelude::*;

use super::system::OdeSystem;
use crate::spec::Tolerances;

/// States at the requested times plus what the integration cost.
#[derive(Clone, Debug)]
pub struct Dense<const N: usize> {
    pub states: Vec<[f64; N]>,
    pub steps: u64,
    pub rhs_evals: u64,
}

/// Why an integration stopped early: the time reached and the integrator's own message.
#[derive(Clone, Debug)]
pub struct Failure {
    pub t_s: f64,
    pub message: String,
}

struct Adapter<'a, S>(&'a S);

impl<const N: usize, S: OdeSystem<N>> ODE<f64, [f64; N]> for Adapter<'_, S> {
    fn diff(&self, t: f64, y: &[f64; N], dydt: &mut [f64; N]) {
        *dydt = self.0.rhs(t, y);
    }
}

/// Integrates `system` from `y0` at `t0` to each of `t_eval` (increasing, all > t0 or equal to
/// it) in turn and returns the states at exactly those times. An interval that needs more than
/// `max_steps_per_interval` steps fails: the solution is running away, not the budget short.
/// [`solve_each`] is the same integration handing each state over as it is reached.
pub fn solve<S: OdeSystem<N>, const N: usize>(
    system: &S,
    t0: f64,
    y0: [f64; N],
    t_eval: &[f64],
    tol: Tolerances,
    max_steps_per_interval: usize,
) -> Result<Dense<N>, Failure> {
    let mut states = Vec::with_capacity(t_eval.len());
    let t_end = t_eval.last().copied().unwrap_or(t0);
    let (steps, rhs_evals) = solve_each(
        system,
        t0,
        y0,
        t_eval.iter().copied(),
        t_end,
        tol,
        max_steps_per_interval,
        |_, y| states.push(*y),
    )?;
    Ok(Dense {
        states,
        steps,
        rhs_evals,
    })
}

/// Integrates `system` from `y0` at `t0` to each time of `t_eval` in turn (increasing, none
/// below t0, the last equal to `t_end`), handing the state at exactly the i-th time to
/// `on_state(i, y)`; returns (steps, right-hand-side evaluations).
///
/// One integration runs across all the sample times: before a step would pass the next
/// sample, its size is cut to land on it, and the controller carries on from there (no
/// restart, no new initial-step estimate per sample). So every output is a step end, never an
/// interpolated value: the dense output of `differential-equations` 0.7.0's DOP853 is
/// defective (its 7th-order `conpar` terms are nested with s and 1 - s swapped; a test
/// measures 8e-9 at rtol 1e-12 where the steps themselves are good to 1e-12).
#[allow(clippy::too_many_arguments)]
pub fn solve_each<S: OdeSystem<N>, const N: usize>(
    system: &S,
    t0: f64,
    y0: [f64; N],
    t_eval: impl Iterator<Item = f64>,
    t_end: f64,
    tol: Tolerances,
    max_steps_per_interval: usize,
    mut on_state: impl FnMut(usize, &[f64; N]),
) -> Result<(u64, u64), Failure> {
    let adapter = Adapter(system);
    if t_end <= t0 {
        for (i, _) in t_eval.enumerate() {
            on_state(i, &y0);
        }
        return Ok((0, 0));
    }
    let mut method = ExplicitRungeKutta::dop853()
        .rtol(tol.rtol)
        .atol(tol.atol)
        .max_steps(usize::MAX);
    let fail = |e: Error<f64, [f64; N]>, t: f64| Failure {
        t_s: failure_time(&e).unwrap_or(t),
        message: describe(&e, max_steps_per_interval),
    };
    let mut rhs_evals = method
        .init(&adapter, t0, t_end, &y0)
        .map_err(|e| fail(e, t0))?
        .function as u64;
    let mut steps = 0u64;
    for (i, t_next) in t_eval.enumerate() {
        // A sample within rounding of the current time is reached (the landing step's end is
        // t + (t_next - t), which may differ from t_next in its last bit).
        let close = 4.0 * f64::EPSILON * t_next.abs().max(1.0);
        let mut in_interval = 0usize;
        while t_next - method.t() > close {
            if in_interval >= max_steps_per_interval {
                return Err(fail(
                    Error::MaxSteps {
                        t: method.t(),
                        y: *method.y(),
                    },
                    method.t(),
                ));
            }
            let remaining = t_next - method.t();
            if method.h() >= remaining {
                method.set_h(remaining);
            }
            let evals = method.step(&adapter).map_err(|e| fail(e, method.t()))?;
            rhs_evals += evals.function as u64;
            steps += 1;
            in_interval += 1;
        }
        on_state(i, method.y());
    }
    Ok((steps, rhs_evals))
}

fn describe<const N: usize>(e: &Error<f64, [f64; N]>, max_steps: usize) -> String {
    match e {
        Error::MaxSteps { .. } => format!(
            "DOP853 needed more than {max_steps} steps for one interval: the solution is running away"
        ),
        Error::StepSize { .. } => "DOP853's step size underflowed".to_string(),
        Error::Stiffness { .. } => "DOP853 detected stiffness".to_string(),
        Error::BadInput { msg } => format!(
            "DOP853 refused its settings ({}); the scenario's [solvers].reference tolerances or \
             its time grid are outside what it can integrate",
            msg.trim_start_matches("Invalid input: ")
        ),
        other => format!("{other:?}"),
    }
}

fn failure_time<const N: usize>(e: &Error<f64, [f64; N]>) -> Option<f64> {
    match e {
        Error::MaxSteps { t, .. } | Error::StepSize { t, .. } | Error::Stiffness { t, .. } => {
            Some(*t)
        }
        _ => None,
    }
}
