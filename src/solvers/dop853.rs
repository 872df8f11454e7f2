//! The adaptive high-order integrator behind the `reference` solver and Newton shooting:
//! DOP853 (Hairer's 8(5,3) Dormand-Prince pair) from the `differential-equations` crate,
//! wrapped for our fixed-size systems. Output at requested times uses the method's 7th-order
//! dense output, so the step sequence is never forced onto the sample grid.
//!
//! The crate is trusted as the yardstick only because a test shows it reaching 1e-10 on a
//! time-dependent problem with a closed-form solution (a forced harmonic oscillator).

use differential_equations::prelude::*;

use super::Tolerances;
use super::system::OdeSystem;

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

/// The step budget: far beyond what any valid scenario needs (10^9 RK4 steps is the input
/// limit), so that exhausting it means the problem, not the budget, is at fault.
const MAX_STEPS: usize = 1_000_000_000;

/// Integrates `system` from `y0` at `t0` to the last of `t_eval` (increasing, all >= t0) and
/// returns the states at exactly those times.
pub fn solve<S: OdeSystem<N>, const N: usize>(
    system: &S,
    t0: f64,
    y0: [f64; N],
    t_eval: &[f64],
    tol: Tolerances,
) -> Result<Dense<N>, Failure> {
    let tf = *t_eval.last().expect("t_eval is never empty");
    let adapter = Adapter(system);
    let method = ExplicitRungeKutta::dop853()
        .rtol(tol.rtol)
        .atol(tol.atol)
        .max_steps(MAX_STEPS);
    let solution = IVP::ode(&adapter, t0, tf, y0)
        .t_eval(t_eval)
        .method(method)
        .solve()
        .map_err(|e| Failure {
            t_s: failure_time(&e).unwrap_or(t0),
            message: format!("{e:?}"),
        })?;
    if solution.y.len() != t_eval.len() {
        return Err(Failure {
            t_s: solution.t.last().copied().unwrap_or(t0),
            message: format!(
                "returned {} of {} requested samples",
                solution.y.len(),
                t_eval.len()
            ),
        });
    }
    Ok(Dense {
        states: solution.y,
        steps: solution.steps.total() as u64,
        rhs_evals: solution.evals.function as u64,
    })
}

fn failure_time<const N: usize>(e: &Error<f64, [f64; N]>) -> Option<f64> {
    match e {
        Error::MaxSteps { t, .. } | Error::StepSize { t, .. } | Error::Stiffness { t, .. } => {
            Some(*t)
        }
        _ => None,
    }
}
