//! The adaptive high-order integrator behind the `reference` solver and Newton shooting:
//! DOP853 (Hairer's 8(5,3) Dormand-Prince pair) from the `differential-equations` crate,
//! wrapped for our fixed-size systems. Outputs are step ends, never interpolated (see [`solve`]).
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

/// Integrates `system` from `y0` at `t0` to each of `t_eval` (increasing, all > t0 or equal to
/// it) in turn and returns the states at exactly those times.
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
                .max_steps(MAX_STEPS);
            if let Some(h) = h {
                method = method.h0(h.min(t_next - t));
            }
            let solution = IVP::ode(&adapter, t, t_next, y)
                .method(method)
                .solve()
                .map_err(|e| Failure {
                    t_s: failure_time(&e).unwrap_or(t),
                    message: format!("{e:?}"),
                })?;
            steps += solution.steps.total() as u64;
            rhs_evals += solution.evals.function as u64;
            // The widest step of the interval is the controller's current choice (the last
            // one is usually cut short to land on t_next).
            h = solution
                .t
                .windows(2)
                .map(|w| w[1] - w[0])
                .reduce(f64::max);
            y = *solution.y.last().expect("a solution holds its end point");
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

fn failure_time<const N: usize>(e: &Error<f64, [f64; N]>) -> Option<f64> {
    match e {
        Error::MaxSteps { t, .. } | Error::StepSize { t, .. } | Error::Stiffness { t, .. } => {
            Some(*t)
        }
        _ => None,
    }
}
