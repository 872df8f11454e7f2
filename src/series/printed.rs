//! The "printed" variant: eqs. (23) and (22) of the paper with A = B = 0, exactly as printed
//! (`docs/series.md`), with e = l/h (the paper's eps^-1 as stated) and the paper's mapping
//! theta = (h/l) Theta, phi = (h/l) Phi. This is what a reader who takes the paper at its word
//! computes; its errors against the physics are the paper's.
//!
//! ```text
//! Theta = delta/W1 sin tau - e sigma delta/(2 W1 W4) sin 2tau
//!       + e^2 [ gamma delta omega_n^2/(W1^2 O1) sin tau + sigma^2 delta/(4 W1^2 W4) cos tau
//!               - sigma^2 delta/(4 W1^2 W4 W9) cos 3tau - 3 delta^3/(8 W1^3) sin tau
//!               + delta^3/(8 W1^2 W9) sin 3tau ]
//! Phi   = e gamma delta omega_n^2/(W1 O1) sin tau - e^2 2 gamma sigma delta/(W1 W4 O4) sin 2tau
//! ```

use super::{Harmonics, PaperDenominators};
use crate::model::{Groups, Params};

/// The printed series' harmonics in physical angles.
pub fn harmonics(p: &Params, gr: &Groups) -> Harmonics {
    let e = p.l / p.h;
    let Groups {
        delta: d,
        sigma: s,
        gamma: g,
        omega_n2: wn2,
        ..
    } = *gr;
    let PaperDenominators { w1, w4, w9, o1, o4 } = PaperDenominators::new(gr);
    let e2 = e * e;
    let theta = [
        [
            d / w1 + e2 * (g * d * wn2 / (w1 * w1 * o1) - 3.0 * d.powi(3) / (8.0 * w1.powi(3))),
            e2 * s * s * d / (4.0 * w1 * w1 * w4),
        ],
        [-e * s * d / (2.0 * w1 * w4), 0.0],
        [
            e2 * d.powi(3) / (8.0 * w1 * w1 * w9),
            -e2 * s * s * d / (4.0 * w1 * w1 * w4 * w9),
        ],
    ];
    let phi = [
        [e * g * d * wn2 / (w1 * o1), 0.0],
        [-e2 * 2.0 * g * s * d / (w1 * w4 * o4), 0.0],
        [0.0, 0.0],
    ];
    Harmonics { theta, phi }.scaled(p.h / p.l)
}
