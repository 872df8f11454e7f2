//! The "corrected" variant: the paper's method done right (`docs/series.md`): the consistent
//! hierarchy (errata fixed, gravity cubics restored) solved exactly with A = B = 0, e = h/l,
//! and the same mapping theta = (h/l) Theta, phi = (h/l) Phi:
//!
//! ```text
//! Theta = delta/W1 sin tau - e sigma delta/(2 W1 W4) sin 2tau + e^2 [C1 sin tau + C3 sin 3tau]
//! Phi   = e gamma delta omega_n^2/(W1 O1) sin tau - e^2 2 gamma sigma delta/(W1 W4 O4) sin 2tau
//! C1 = gamma delta omega_n^2/(W1^2 O1) + sigma^2 delta/(4 W1^2 W4) + delta^3 (3 - 2 omega_n^2)/(8 W1^4)
//! C3 = sigma^2 delta/(4 W1 W4 W9) + delta^3 (2 omega_n^2 - 3)/(24 W1^3 W9)
//! ```
//!
//! It is the small-mu Taylor expansion of the valid solution, so it is accurate only where
//! mu = h^2/(h^2 + J/m) is small.

use super::{Harmonics, PaperDenominators};
use crate::model::{Groups, Params};

/// The corrected series' harmonics in physical angles.
pub fn harmonics(p: &Params, gr: &Groups) -> Harmonics {
    harmonics_with(p, gr, p.h / p.l)
}

/// The same hierarchy's solution for expansion parameter `e`. With e = l/h (the paper's
/// reading) it is the perturbation solution of the consistent pair
/// ([`crate::model::paper_ode::consistent_accelerations`]) through e^2, which a test checks.
pub fn harmonics_with(p: &Params, gr: &Groups, e: f64) -> Harmonics {
    let Groups {
        delta: d,
        sigma: s,
        gamma: g,
        omega_n2: wn2,
        ..
    } = *gr;
    let PaperDenominators { w1, w4, w9, o1, o4 } = PaperDenominators::new(gr);
    let c1 = g * d * wn2 / (w1 * w1 * o1)
        + s * s * d / (4.0 * w1 * w1 * w4)
        + d.powi(3) * (3.0 - 2.0 * wn2) / (8.0 * w1.powi(4));
    let c3 =
        s * s * d / (4.0 * w1 * w4 * w9) + d.powi(3) * (2.0 * wn2 - 3.0) / (24.0 * w1.powi(3) * w9);
    let e2 = e * e;
    let theta = [
        [d / w1 + e2 * c1, 0.0],
        [-e * s * d / (2.0 * w1 * w4), 0.0],
        [e2 * c3, 0.0],
    ];
    let phi = [
        [e * g * d * wn2 / (w1 * o1), 0.0],
        [-e2 * 2.0 * g * s * d / (w1 * w4 * o4), 0.0],
        [0.0, 0.0],
    ];
    Harmonics { theta, phi }.scaled(p.h / p.l)
}
