//! The paper's own ODE, eqs. (13)-(14) exactly as printed ("paper-ode" in `docs/series.md`),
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
    let [th, ph, th_p, ph_p] = to_paper(p, x);
    let (stau, ctau) = (p.omega * t).sin_cos();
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

    to_physical(p, solve2([[a11, a12], [a21, a22]], [r1, r2]))
}

/// Physical second derivatives `[theta'', phi'']` (rad/s^2) of the *consistent* pair: (13)-(14)
/// with the errata of `docs/series.md` fixed, read with expansion parameter `e`. With
/// e = h/l it is the exact equations truncated at e^3 in the paper's bookkeeping: third
/// order in the angles except the cubic of the vertical forcing in the phi equation
/// (+gamma e^4 sigma Phi^3 cos tau / 6, one order further), so its error is O(x^5) with a
/// fixed anchor, O(x^4) with horizontal forcing and O(sigma x^3) with vertical forcing (a test
/// measures the three orders):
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
    let [th, ph, th_p, ph_p] = to_paper(p, x);
    let (stau, ctau) = (p.omega * t).sin_cos();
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
    to_physical(p, solve2([[a11, a12], [a21, a22]], [r1, r2]))
}

/// Physical state -> the paper's variables [Theta, Phi, Theta', Phi'] (' = d/dtau), by the
/// mapping theta = (h/l) Theta: Theta' = (l/h) theta_dot / w.
fn to_paper(p: &Params, x: &State) -> [f64; 4] {
    let k = p.l / p.h;
    [k * x[0], k * x[1], k * x[2] / p.omega, k * x[3] / p.omega]
}

/// The paper's [Theta'', Phi''] -> physical [theta'', phi''] = (h/l) w^2 [Theta'', Phi''].
fn to_physical(p: &Params, pp: [f64; 2]) -> [f64; 2] {
    let k = p.h / p.l * p.omega * p.omega;
    [k * pp[0], k * pp[1]]
}

/// The solution of the 2x2 system a x = r by Cramer's rule (det a is about 1 + e for the
/// printed pair and 1 - mu for the consistent one at the small angles they are meant for).
fn solve2(a: [[f64; 2]; 2], r: [f64; 2]) -> [f64; 2] {
    let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    [
        (r[0] * a[1][1] - a[0][1] * r[1]) / det,
        (a[0][0] * r[1] - a[1][0] * r[0]) / det,
    ]
}
