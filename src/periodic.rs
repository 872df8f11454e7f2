//! The exact 2 pi-periodic orbit by Newton shooting, and its Floquet multipliers.
//!
//! The orbit is the initial state x0 (at t = 0) with Flow_T(x0) = x0, T = 2 pi / w. Each Newton
//! iteration integrates the exact equations together with their variational equations
//! dPhi/dt = J(t, x) Phi with DOP853; J is exact because the equations are evaluated on dual
//! numbers. The monodromy matrix Phi(T) at the converged orbit gives the Floquet multipliers:
//! for this undamped system a stable orbit has all of them on the unit circle.

use nalgebra::{Matrix4, Vector4};
use num_dual::Dual64;
use serde::Serialize;

use crate::model::{Groups, Params, State, equations};
use crate::solvers::dop853;
use crate::solvers::system::OdeSystem;
use crate::spec::Tolerances;

/// Newton stops when |Flow_T(x0) - x0|_inf <= RESIDUAL_TOL |x0|_inf (the spec's 1e-10 relative).
pub const RESIDUAL_TOL: f64 = 1e-10;
/// Shooting integrates at these tolerances whatever the scenario's reference uses: the orbit
/// must be accurate to well below RESIDUAL_TOL, and at rtol 1e-12 the flow is (the reference
/// numbers of `docs/model.md` were made at rtol 1e-12).
pub const SHOOTING_TOL: Tolerances = Tolerances {
    rtol: 1e-12,
    atol: 1e-16,
};
/// A multiplier modulus above 1 + STABILITY_TOL means unstable. The monodromy matrix is
/// accurate to about 1e-10 at SHOOTING_TOL, so 1e-6 leaves margin while still flagging the
/// weakest parametric instability worth a user's attention.
pub const STABILITY_TOL: f64 = 1e-6;
const MAX_ITERATIONS: usize = 30;
/// One period of a bounded orbit takes about 25 DOP853 steps at SHOOTING_TOL on the paper
/// scenarios; a trial state that needs 10^5 is a runaway and Newton gives up on it.
const MAX_SHOOTING_STEPS: usize = 100_000;

/// Whether small perturbations of the orbit stay bounded.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Stability {
    Stable,
    Unstable,
}

/// The converged periodic orbit.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PeriodicOrbit {
    /// The orbit's state at t = 0.
    pub initial: State,
    /// |Flow_T(x0) - x0|_inf / |x0|_inf at the returned state.
    pub residual: f64,
    /// Newton iterations used.
    pub iterations: usize,
    /// Floquet multipliers (eigenvalues of the monodromy matrix) as [re, im].
    pub multipliers: Vec<[f64; 2]>,
    /// The largest multiplier modulus.
    pub max_modulus: f64,
    pub stability: Stability,
}

/// Newton shooting found no orbit; `message` says why and names the nearest resonance.
#[derive(Clone, Debug, PartialEq)]
pub struct NoOrbit {
    pub message: String,
}

/// Finds the exact periodic orbit, starting Newton from the linear forced response.
pub fn find(p: &Params, gr: &Groups) -> Result<PeriodicOrbit, NoOrbit> {
    let period = p.period();
    let mut x = Vector4::from(linear_guess(p, gr));
    let mut last_residual = f64::INFINITY;
    for iteration in 1..=MAX_ITERATIONS {
        let (end, monodromy) = flow_with_monodromy(p, &x.into(), period)
            .map_err(|m| no_orbit(gr, &format!("the shooting integration failed: {m}")))?;
        let g = Vector4::from(end) - x;
        let residual = relative(g.amax(), x.amax());
        if residual <= RESIDUAL_TOL {
            return Ok(orbit(x.into(), residual, iteration, &monodromy));
        }
        if iteration > 3 && residual > last_residual {
            return Err(no_orbit(
                gr,
                &format!(
                    "Newton shooting diverged at iteration {iteration} (residual {residual:.3e})"
                ),
            ));
        }
        last_residual = residual;
        let jac = monodromy - Matrix4::identity();
        let dx = jac.lu().solve(&(-g)).ok_or_else(|| {
            no_orbit(
                gr,
                "the shooting Jacobian M - I is singular (a free mode is 2 pi-periodic)",
            )
        })?;
        x += dx;
        if !x.iter().all(|v| v.is_finite()) {
            return Err(no_orbit(gr, "Newton shooting produced a non-finite state"));
        }
    }
    Err(no_orbit(
        gr,
        &format!(
            "Newton shooting did not converge in {MAX_ITERATIONS} iterations \
             (residual {last_residual:.3e} > {RESIDUAL_TOL:e})"
        ),
    ))
}

/// The relative step of the central differences in [`find_for`]: the flow is accurate to about
/// 1e-12 of the state at SHOOTING_TOL, so a step of 1e-6 of it leaves a rounding error of about
/// 1e-6 in the monodromy matrix and a truncation error of about 1e-12 (a test measures the
/// largest multiplier modulus 1.1e-9 from the exact variational one of [`find`] on paper-h200).
const DIFFERENCE_STEP: f64 = 1e-6;

/// The 2 pi-periodic orbit of any augmented system ([`OdeSystem<5>`], the fifth component the
/// anchor's work, started at zero and ignored) by Newton shooting from `guess`, with the
/// monodromy matrix by central differences of the flow: for the systems without variational
/// equations of their own (the paper's ODE). Its Floquet multipliers say whether that
/// system's periodic solution is stable.
pub fn find_for<S: OdeSystem<5>>(
    system: &S,
    period: f64,
    guess: State,
) -> Result<PeriodicOrbit, String> {
    let flow = |x: &Vector4<f64>| -> Result<Vector4<f64>, String> {
        let y0 = [x[0], x[1], x[2], x[3], 0.0];
        let dense = dop853::solve(system, 0.0, y0, &[period], SHOOTING_TOL, MAX_SHOOTING_STEPS)
            .map_err(|f| {
                format!(
                    "the shooting integration failed at t = {} s: {}",
                    f.t_s, f.message
                )
            })?;
        let y = dense.states[0];
        Ok(Vector4::new(y[0], y[1], y[2], y[3]))
    };
    let monodromy = |x: &Vector4<f64>| -> Result<Matrix4<f64>, String> {
        let h = DIFFERENCE_STEP * x.amax().max(1e-3);
        let mut m = Matrix4::zeros();
        for j in 0..4 {
            let mut e = Vector4::zeros();
            e[j] = h;
            let column = (flow(&(x + e))? - flow(&(x - e))?) / (2.0 * h);
            m.set_column(j, &column);
        }
        Ok(m)
    };
    let mut x = Vector4::from(guess);
    let mut last_residual = f64::INFINITY;
    for iteration in 1..=MAX_ITERATIONS {
        let g = flow(&x)? - x;
        let m = monodromy(&x)?;
        let residual = relative(g.amax(), x.amax());
        if residual <= RESIDUAL_TOL {
            return Ok(orbit(x.into(), residual, iteration, &m));
        }
        if iteration > 3 && residual > last_residual {
            return Err(format!(
                "Newton shooting diverged at iteration {iteration} (residual {residual:.3e})"
            ));
        }
        last_residual = residual;
        let dx = (m - Matrix4::identity())
            .lu()
            .solve(&(-g))
            .ok_or("the shooting Jacobian M - I is singular (a free mode is 2 pi-periodic)")?;
        x += dx;
        if !x.iter().all(|v| v.is_finite()) {
            return Err("Newton shooting produced a non-finite state".into());
        }
    }
    Err(format!(
        "Newton shooting did not converge in {MAX_ITERATIONS} iterations (residual \
         {last_residual:.3e} > {RESIDUAL_TOL:e})"
    ))
}

/// Integrates the exact equations with their variational equations over `duration` (s) from
/// `x0` at t = 0; returns the final state and the monodromy (state-transition) matrix.
pub fn flow_with_monodromy(
    p: &Params,
    x0: &State,
    duration: f64,
) -> Result<(State, Matrix4<f64>), String> {
    let mut y0 = [0.0; 20];
    y0[..4].copy_from_slice(x0);
    for j in 0..4 {
        y0[4 + 5 * j] = 1.0; // identity, column-major: column j at 4 + 4j, entry j
    }
    let dense = dop853::solve(
        &Variational { params: p },
        0.0,
        y0,
        &[duration],
        SHOOTING_TOL,
        MAX_SHOOTING_STEPS,
    )
    .map_err(|f| format!("at t = {} s: {}", f.t_s, f.message))?;
    let y = dense.states[0];
    let end = [y[0], y[1], y[2], y[3]];
    let monodromy = Matrix4::from_column_slice(&y[4..]);
    Ok((end, monodromy))
}

/// The exact equations plus dPhi/dt = J Phi, Phi 4x4 column-major in y[4..20].
struct Variational<'a> {
    params: &'a Params,
}

impl OdeSystem<20> for Variational<'_> {
    fn rhs(&self, t: f64, y: &[f64; 20]) -> [f64; 20] {
        let x = [y[0], y[1], y[2], y[3]];
        let mut out = [0.0; 20];
        out[..4].copy_from_slice(&equations::rhs(self.params, t, &x));
        for j in 0..4 {
            let col = &y[4 + 4 * j..8 + 4 * j];
            // J * col is the derivative of f along col: the dual part of f(x + e col).
            let xd: [Dual64; 4] = std::array::from_fn(|i| Dual64::new(x[i], col[i]));
            let fd = equations::rhs(self.params, t, &xd);
            for i in 0..4 {
                out[4 + 4 * j + i] = fd[i].eps;
            }
        }
        out
    }
}

/// The first-order (linear) periodic response theta = T1 sin tau, phi = P1 sin tau of
/// `docs/series.md`, as the Newton starting point. Zero where it does not exist.
fn linear_guess(p: &Params, gr: &Groups) -> State {
    let d1 = gr.resonance[0];
    let t1 = gr.eps * gr.delta * (gr.big_omega2 - 1.0 + gr.mu) / d1;
    let p1 = gr.mu * gr.delta * gr.omega_n2 / d1;
    let guess = [0.0, 0.0, t1 * p.omega, p1 * p.omega];
    if guess.iter().all(|v| v.is_finite()) {
        guess
    } else {
        [0.0; 4]
    }
}

fn relative(residual: f64, scale: f64) -> f64 {
    if residual == 0.0 {
        0.0
    } else {
        residual / scale
    }
}

fn orbit(x0: State, residual: f64, iterations: usize, monodromy: &Matrix4<f64>) -> PeriodicOrbit {
    let eig = monodromy.complex_eigenvalues();
    let multipliers: Vec<[f64; 2]> = eig.iter().map(|z| [z.re, z.im]).collect();
    let max_modulus = eig.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let stability = if max_modulus <= 1.0 + STABILITY_TOL {
        Stability::Stable
    } else {
        Stability::Unstable
    };
    PeriodicOrbit {
        initial: x0,
        residual,
        iterations,
        multipliers,
        max_modulus,
        stability,
    }
}

/// The forced resonance nearest to this scenario: the integer n >= 1 closest to a mode
/// frequency, with its D_n where n <= 3.
pub fn nearest_resonance(gr: &Groups) -> String {
    let (mode, nu) = [("slow", gr.nu_slow), ("fast", gr.nu_fast)]
        .into_iter()
        .min_by(|a, b| distance_to_integer(a.1).total_cmp(&distance_to_integer(b.1)))
        .expect("two modes");
    let n = nu.round().max(1.0);
    let d = if n <= 3.0 {
        format!(", D{n} = {:.4e}", gr.resonance[n as usize - 1])
    } else {
        String::new()
    };
    format!("the nearest forced resonance is n = {n} (the {mode} mode nu = {nu:.6} w{d})")
}

fn distance_to_integer(nu: f64) -> f64 {
    (nu - nu.round().max(1.0)).abs()
}

fn no_orbit(gr: &Groups, reason: &str) -> NoOrbit {
    NoOrbit {
        message: format!(
            "no periodic orbit: {reason}; {}. A 2 pi-periodic response exists only away from \
             the resonances D_n = 0",
            nearest_resonance(gr)
        ),
    }
}
