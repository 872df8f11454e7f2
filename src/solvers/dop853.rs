//! The adaptive high-order integrator behind the `reference` solver and Newton shooting:
//! DOP853 (Hairer's 8(5,3) Dormand-Prince pair) from the `differential-equations` crate,
//! wrapped for our fixed-size systems. Outputs are step ends, never interpolated (see [`solve`]).
//!
//! The crate is trusted as the yardstick only because a test shows it reaching 1e-10 on a
//! time-dependent problem with a closed-form solution (a forced harmonic oscillator).

use std::cell::Cell;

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

/// Keeps only the latest state of an interval and the widest step taken, so that a long
/// interval costs no memory per step.
struct EndPoint<'a, const N: usize> {
    last: &'a Cell<[f64; N]>,
    widest_step: &'a Cell<f64>,
}

impl<const N: usize> Solout<f64, [f64; N]> for EndPoint<'_, N> {
    fn solout<I>(
        &mut self,
        t_curr: f64,
        t_prev: f64,
        y_curr: &[f64; N],
        _y_prev: &[f64; N],
        _interpolator: &mut I,
        _solution: &mut Solution<f64, [f64; N]>,
    ) -> ControlFlag<f64, [f64; N]>
    where
        I: Interpolation<f64, [f64; N]> + ?Sized,
    {
        self.widest_step
            .set(self.widest_step.get().max(t_curr - t_prev));
        self.last.set(*y_curr);
        ControlFlag::Continue
    }
}

/// Integrates `system` from `y0` at `t0` to each of `t_eval` (increasing, all > t0 or equal to
/// it) in turn and returns the states at exactly those times. An interval that needs more than
/// `max_steps_per_interval` steps fails: the solution is running away, not the budget short.
///
/// Each interval is integrated to its end point, so every output is a step end, never an
/// interpolated value: the dense output of `differential-equations` 0.7.0's DOP853 is defective
/// (its 7th-order `conpar` terms are nested with s and 1 - s swapped; a test measures 8e-9 at
/// rtol 1e-12 where the steps themselves are good to 1e-12). The step size carries over from
/// one interval to the next, so the restarts cost little.
pub fn solve<S: OdeSystem<N>, const N: usize>(
    system: &S,
    t0: f64,
    y0: [f64; N],
    t_eval: &[f64],
    tol: Tolerances,
    max_steps_per_interval: usize,
) -> Result<Dense<N>, Failure> {
    let adapter = Adapter(system);
    let mut states = Vec::with_capacity(t_eval.len());
    let (mut t, mut y) = (t0, y0);
    let (mut steps, mut rhs_evals) = (0u64, 0u64);
    let mut h: Option<f64> = None;
    for &t_next in t_eval {
        if t_next > t {
            let mut method = ExplicitRungeKutta::dop853()
                .rtol(tol.rtol)
                .atol(tol.atol)
                .max_steps(max_steps_per_interval);
            // The last interval's widest step, when it took one (the crate refuses h0 = 0).
            if let Some(h) = h.filter(|h| *h > 0.0 && h.is_finite()) {
                method = method.h0(h.min(t_next - t));
            }
            let widest_step = Cell::new(0.0);
            let last = Cell::new(y);
            let end = EndPoint {
                last: &last,
                widest_step: &widest_step,
            };
            let solution: Solution<f64, [f64; N]> = IVP::ode(&adapter, t, t_next, y)
                .method(method)
                .solout(end)
                .solve()
                .map_err(|e| Failure {
                    t_s: failure_time(&e).unwrap_or(t),
                    message: describe(&e, max_steps_per_interval),
                })?;
            steps += solution.steps.total() as u64;
            rhs_evals += solution.evals.function as u64;
            // The widest step of the interval is the controller's current choice (the last
            // one is usually cut short to land on t_next).
            h = Some(widest_step.get());
            y = last.get();
            t = t_next;
        }
        states.push(y);
    }
    Ok(Dense {
        states,
        steps,
        rhs_evals,
    })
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
