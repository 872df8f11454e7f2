//! The "small-forcing" variant (`docs/series.md`): physical angles, exact in eps, mu and
//! omega_n, expanded in the forcing amplitudes (delta, sigma). Order 1 keeps T1, P1; order 2
//! adds the second harmonic T2, P2; order 3 adds T31, P31 (first harmonic) and T33, P33
//! (third). The error is O(lambda^(k+1)) at order k for forcing scaled by lambda.
//!
//! ```text
//! D_n = (omega_n^2 - n^2)(Omega^2 - n^2) - mu n^4
//! Solve(n, r) = ( ((Omega^2 - n^2) r_t + n^2 eps r_p) / D_n , ((n^2 mu/eps) r_t + (omega_n^2 - n^2) r_p) / D_n )
//! (T1, P1) = Solve(1, (eps delta, mu delta));  (T2, P2) = Solve(2, (-sigma eps T1/2, -sigma mu P1/2))
//! (T31, P31) = Solve(1, r31);  (T33, P33) = Solve(3, r33)
//! ```

use super::Harmonics;
use crate::model::Groups;

/// The coefficients of every order, in physical angles (rad).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Coefficients {
    pub t1: f64,
    pub p1: f64,
    pub t2: f64,
    pub p2: f64,
    pub t31: f64,
    pub p31: f64,
    pub t33: f64,
    pub p33: f64,
}

/// Solve(n, r): the linear forced response to harmonic n with forcing amplitudes `r`.
pub fn solve(gr: &Groups, n: f64, r: [f64; 2]) -> [f64; 2] {
    let n2 = n * n;
    let d = (gr.omega_n2 - n2) * (gr.big_omega2 - n2) - gr.mu * n2 * n2;
    [
        ((gr.big_omega2 - n2) * r[0] + n2 * gr.eps * r[1]) / d,
        ((n2 * gr.mu / gr.eps) * r[0] + (gr.omega_n2 - n2) * r[1]) / d,
    ]
}

/// Every coefficient of the third-order expansion.
pub fn coefficients(gr: &Groups) -> Coefficients {
    let Groups {
        eps,
        delta,
        sigma,
        mu,
        omega_n2: wn2,
        big_omega2: om2,
        ..
    } = *gr;
    let [t1, p1] = solve(gr, 1.0, [eps * delta, mu * delta]);
    let [t2, p2] = solve(gr, 2.0, [-sigma * eps * t1 / 2.0, -sigma * mu * p1 / 2.0]);
    let r31_t = -(eps / 8.0) * p1.powi(3) + (eps / 2.0) * p1 * p1 * t1
        - (3.0 * eps / 8.0) * p1 * t1 * t1
        + (wn2 / 8.0) * t1.powi(3)
        - (3.0 * eps * delta / 8.0) * t1 * t1
        - (eps * sigma / 2.0) * t2;
    let r31_p = -(mu * sigma / 2.0) * p2
        - (3.0 * mu * p1 * p1 * t1 + eps * p1 * p1 * (3.0 * mu * delta - om2 * p1)
            - 4.0 * mu * p1 * t1 * t1
            + mu * t1.powi(3))
            / (8.0 * eps);
    let r33_t = (3.0 * eps / 8.0) * p1.powi(3) - (eps / 2.0) * p1 * p1 * t1
        + (eps / 8.0) * p1 * t1 * t1
        - (wn2 / 24.0) * t1.powi(3)
        + (eps * delta / 8.0) * t1 * t1
        - (eps * sigma / 2.0) * t2;
    let r33_p = -(mu * sigma / 2.0) * p2
        - (-3.0 * mu * p1 * p1 * t1 - eps * p1 * p1 * (3.0 * mu * delta - om2 * p1)
            + 12.0 * mu * p1 * t1 * t1
            - 9.0 * mu * t1.powi(3))
            / (24.0 * eps);
    let [t31, p31] = solve(gr, 1.0, [r31_t, r31_p]);
    let [t33, p33] = solve(gr, 3.0, [r33_t, r33_p]);
    Coefficients {
        t1,
        p1,
        t2,
        p2,
        t31,
        p31,
        t33,
        p33,
    }
}

/// The expansion truncated at `order` (1 to 3).
pub fn harmonics(gr: &Groups, order: u8) -> Harmonics {
    let c = coefficients(gr);
    let mut h = Harmonics::default();
    h.theta[0][0] = c.t1;
    h.phi[0][0] = c.p1;
    if order >= 2 {
        h.theta[1][0] = c.t2;
        h.phi[1][0] = c.p2;
    }
    if order >= 3 {
        h.theta[0][0] += c.t31;
        h.phi[0][0] += c.p31;
        h.theta[2][0] = c.t33;
        h.phi[2][0] = c.p33;
    }
    h
}
