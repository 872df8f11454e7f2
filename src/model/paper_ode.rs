//! The paper's own ODE, eqs. (13)-(14) exactly as printed ("paper-ode" in `notes/series.md`),
//! evaluated in physical variables so that any integrator can run it beside the exact
//! equations. The paper validated its series against this system, not against the physics;
//! integrating both is what shows why its figures agree while the physics does not.
//!
//! In the paper's variables (Theta, Phi), with e = l/h as stated and ' = d/dtau:
//!
//! ```text
//! Theta'' + omega_n^2 Theta = delta sin tau - e (Theta'' + Theta sigma cos tau) - (e^2/2) Theta^2 delta sin tau
//!     + e^3 ( Phi'' Theta^2/2 + Phi'' Phi^2/2 - Theta Phi Phi'' - Phi'^2 Theta + Phi'^2 Phi + Theta^3 sigma cos tau/6 )
//! Phi'' + Omega^2 Phi = e gamma (-Theta'' + delta sin tau)
//!     + e^3 gamma ( Theta'' Theta^2/2 + Theta'' Phi^2/2 - Theta'' Theta Phi + Theta'^2 Theta - Theta'^2 Phi
//!                   - (delta/2) Phi^2 sin tau - sigma Phi cos tau )
//! ```
//!
//! with the paper's mapping theta = (h/l) Theta, phi = (h/l) Phi. Both second derivatives appear
//! on both sides, so each evaluation solves a 2x2 linear system.

use super::{Groups, Params, State};

/// Physical second derivatives `[theta'', phi'']` (rad/s^2, d/dt) of the paper's (13)-(14) at
/// time `t` (s) and physical state `x`.
pub fn accelerations(p: &Params, gr: &Groups, t: f64, x: &State) -> [f64; 2] {
    let e = p.l / p.h;
    let w = p.omega;
    // Physical -> paper variables: Theta = (l/h) theta, Theta' = dTheta/dtau = (l/h) theta_dot / w.
    let th = e * x[0];
    let ph = e * x[1];
    let th_p = e * x[2] / w;
    let ph_p = e * x[3] / w;
    let tau = w * t;
    let (stau, ctau) = tau.sin_cos();
    let Groups {
        delta,
        sigma,
        gamma,
        omega_n2,
        big_omega2,
        ..
    } = *gr;
    let e2 = e * e;
    let e3 = e2 * e;
    let q = 0.5 * th * th + 0.5 * ph * ph - th * ph;

    // Row 1: (1 + e) Theta'' - e^3 q Phi'' = r1.
    let a11 = 1.0 + e;
    let a12 = -e3 * q;
    let r1 =
        -omega_n2 * th + delta * stau - e * th * sigma * ctau - 0.5 * e2 * th * th * delta * stau
            + e3 * (-ph_p * ph_p * th + ph_p * ph_p * ph + th * th * th * sigma * ctau / 6.0);
    // Row 2: (e gamma - e^3 gamma q) Theta'' + Phi'' = r2.
    let a21 = e * gamma - e3 * gamma * q;
    let a22 = 1.0;
    let r2 = -big_omega2 * ph
        + e * gamma * delta * stau
        + e3 * gamma
            * (th_p * th_p * th
                - th_p * th_p * ph
                - 0.5 * delta * ph * ph * stau
                - sigma * ph * ctau);

    let det = a11 * a22 - a12 * a21;
    let th_pp = (r1 * a22 - a12 * r2) / det;
    let ph_pp = (a11 * r2 - a21 * r1) / det;
    // Paper -> physical: theta'' = (h/l) Theta'' w^2.
    [th_pp * w * w / e, ph_pp * w * w / e]
}

/// Physical second derivatives `[theta'', phi'']` (rad/s^2) of the *consistent* pair: (13)-(14)
/// with the errata of `notes/series.md` fixed, read with expansion parameter `e` (the exact
/// equations truncated at third order in the angles when e = h/l):
///
/// ```text
/// Theta'' + omega_n^2 Theta = delta sin tau - e (Phi'' + Theta sigma cos tau) - (e^2/2) Theta^2 delta sin tau
///     + e^2 omega_n^2 Theta^3/6
///     + e^3 ( Phi'' Theta^2/2 + Phi'' Phi^2/2 - Theta Phi Phi'' - Phi'^2 Theta + Phi'^2 Phi + Theta^3 sigma cos tau/6 )
/// Phi'' + Omega^2 Phi = e gamma (-Theta'' + delta sin tau) - e^2 gamma sigma Phi cos tau + e^2 Omega^2 Phi^3/6
///     + e^3 gamma ( Theta'' Theta^2/2 + Theta'' Phi^2/2 - Theta'' Theta Phi + Theta'^2 Theta - Theta'^2 Phi
///                   - (delta/2) Phi^2 sin tau )
/// ```
///
/// with theta = (h/l) Theta, phi = (h/l) Phi as in the printed pair.
pub fn consistent_accelerations(p: &Params, gr: &Groups, e: f64, t: f64, x: &State) -> [f64; 2] {
    let k = p.l / p.h;
    let w = p.omega;
    let (th, ph, th_p, ph_p) = (k * x[0], k * x[1], k * x[2] / w, k * x[3] / w);
    let (stau, ctau) = (w * t).sin_cos();
    let Groups {
        delta,
        sigma,
        gamma,
        omega_n2,
        big_omega2,
        ..
    } = *gr;
    let (e2, e3) = (e * e, e * e * e);
    let q = 0.5 * th * th + 0.5 * ph * ph - th * ph;
    // Row 1: Theta'' + (e - e^3 q) Phi'' = r1.
    let (a11, a12) = (1.0, e - e3 * q);
    let r1 =
        -omega_n2 * th + delta * stau - e * th * sigma * ctau - 0.5 * e2 * th * th * delta * stau
            + e2 * omega_n2 * th.powi(3) / 6.0
            + e3 * (-ph_p * ph_p * th + ph_p * ph_p * ph + th.powi(3) * sigma * ctau / 6.0);
    // Row 2: (e gamma - e^3 gamma q) Theta'' + Phi'' = r2.
    let (a21, a22) = (e * gamma - e3 * gamma * q, 1.0);
    let r2 = -big_omega2 * ph + e * gamma * delta * stau - e2 * gamma * sigma * ph * ctau
        + e2 * big_omega2 * ph.powi(3) / 6.0
        + e3 * gamma * (th_p * th_p * th - th_p * th_p * ph - 0.5 * delta * ph * ph * stau);
    let det = a11 * a22 - a12 * a21;
    let th_pp = (r1 * a22 - a12 * r2) / det;
    let ph_pp = (a11 * r2 - a21 * r1) / det;
    [th_pp * w * w / k, ph_pp * w * w / k]
}
