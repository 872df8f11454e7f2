//! The exact Lagrange equations of the string-and-solid pendulum, in two independent forms:
//! the dimensional mass-matrix form (what the solvers integrate) and the dimensionless form in
//! tau = w t (kept as a cross-check; the tests show both give the same accelerations).
//!
//! The dimensional form is generic over a [`Scalar`] so that the same code, evaluated on dual
//! numbers, yields the exact Jacobian that Newton shooting and the monodromy matrix need. Its
//! expression is [`accelerations_from`], on sines and cosines taken once ([`Trig`]).

use num_dual::DualNum;

use super::{Groups, Params, State, Trig};

/// A real scalar the equations can be evaluated on: `f64`, or a dual number over `f64`.
pub trait Scalar: DualNum<Primitive = f64> + Copy {}
impl<T: DualNum<Primitive = f64> + Copy> Scalar for T {}

/// Second derivatives `[theta'', phi'']` (rad/s^2) of the exact equations at time `t` (s) and
/// state `x = [theta, phi, theta_dot, phi_dot]`, from
///
/// ```text
/// [ l^2          l h cos(θ-φ) ] [θ'']   [ -l h sin(θ-φ) φ'^2 + l w^2 (a sin wt cos θ - b cos wt sin θ) - g l sin θ ]
/// [ l h cos(θ-φ)  h^2 + J/m   ] [φ''] = [  l h sin(θ-φ) θ'^2 + h w^2 (a sin wt cos φ - b cos wt sin φ) - g h sin φ ]
/// ```
///
/// (the equations of `docs/model.md` divided by m). The determinant l^2 (h^2 + J/m - h^2 cos^2)
/// is positive because J > 0 is validated.
pub fn accelerations<D: Scalar>(p: &Params, t: f64, x: &[D; 4]) -> [D; 2] {
    accelerations_from(p, &Trig::at(p, t, x), x)
}

/// [`accelerations`] from the sines and cosines `trig` of this time and state.
#[inline]
pub fn accelerations_from<D: Scalar>(p: &Params, trig: &Trig<D>, x: &[D; 4]) -> [D; 2] {
    let [_, _, theta_dot, phi_dot] = *x;
    let Trig {
        st,
        ct,
        sp,
        cp,
        s,
        c,
        swt,
        cwt,
    } = *trig;
    let w2 = p.omega * p.omega;
    let lh = p.l * p.h;
    let f1 = -(s * phi_dot * phi_dot) * lh + (ct * (p.a * swt) - st * (p.b * cwt)) * (p.l * w2)
        - st * (p.g * p.l);
    let f2 = s * theta_dot * theta_dot * lh + (cp * (p.a * swt) - sp * (p.b * cwt)) * (p.h * w2)
        - sp * (p.g * p.h);
    let m11 = p.l * p.l;
    let m22 = p.h * p.h + p.gyration2();
    let m12 = c * lh;
    let det = -(m12 * m12) + m11 * m22;
    [(f1 * m22 - m12 * f2) / det, (f2 * m11 - m12 * f1) / det]
}

/// The first-order right-hand side `d/dt [theta, phi, theta_dot, phi_dot]`.
pub fn rhs<D: Scalar>(p: &Params, t: f64, x: &[D; 4]) -> [D; 4] {
    let [theta_dd, phi_dd] = accelerations(p, t, x);
    [x[2], x[3], theta_dd, phi_dd]
}

/// Second derivatives `[theta'', phi'']` with respect to tau of the dimensionless form of
/// `docs/model.md` (`x` holds theta, phi and their tau-derivatives):
///
/// ```text
/// M = [[1, eps c], [(mu/eps) c, 1]]
/// F1 = -eps s phi'^2 + eps delta sin tau cos theta - eps sigma cos tau sin theta - omega_n^2 sin theta
/// F2 = (mu/eps) s theta'^2 + mu delta sin tau cos phi - mu sigma cos tau sin phi - Omega^2 sin phi
/// ```
pub fn accelerations_dimensionless(gr: &Groups, tau: f64, x: &State) -> [f64; 2] {
    let [theta, phi, theta_p, phi_p] = *x;
    let (s, c) = (theta - phi).sin_cos();
    let (stau, ctau) = tau.sin_cos();
    let Groups {
        eps,
        delta,
        sigma,
        mu,
        omega_n2,
        big_omega2,
        ..
    } = *gr;
    let f1 = -eps * s * phi_p * phi_p + eps * delta * stau * theta.cos()
        - eps * sigma * ctau * theta.sin()
        - omega_n2 * theta.sin();
    let f2 = mu / eps * s * theta_p * theta_p + mu * delta * stau * phi.cos()
        - mu * sigma * ctau * phi.sin()
        - big_omega2 * phi.sin();
    let det = 1.0 - mu * c * c;
    [(f1 - eps * c * f2) / det, (f2 - mu / eps * c * f1) / det]
}
