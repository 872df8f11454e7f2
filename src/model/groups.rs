//! Dimensionless groups, linear mode frequencies and forced-resonance distances derived from
//! the physical parameters, exactly as defined in `docs/model.md`.
//!
//! Note that the paper prints Omega^2 = g h / (h^2 + J/m), which has units of 1/s^2; the form
//! used here divides by w^2 as the non-dimensionalisation requires.

use serde::Serialize;

use super::Params;

/// The derived groups. Nothing here is an input: a scenario gives physical values.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Groups {
    /// eps = h / l, the paper's "large parameter".
    pub eps: f64,
    /// delta = a / h, horizontal forcing amplitude.
    pub delta: f64,
    /// sigma = b / h, vertical forcing amplitude.
    pub sigma: f64,
    /// mu = h^2 / (h^2 + J/m), in (0, 1).
    pub mu: f64,
    /// gamma = l^2 / (h^2 + J/m) = mu / eps^2.
    pub gamma: f64,
    /// omega_n^2 = g / (l w^2): string-pendulum over forcing frequency, squared.
    pub omega_n2: f64,
    /// Omega^2 = g h / ((h^2 + J/m) w^2) = mu omega_n^2 / eps: body-pendulum ratio, squared.
    pub big_omega2: f64,
    /// Slow linear mode frequency, in units of w.
    pub nu_slow: f64,
    /// Fast linear mode frequency, in units of w.
    pub nu_fast: f64,
    /// Forced-resonance distances D_n = (omega_n^2 - n^2)(Omega^2 - n^2) - mu n^4, n = 1, 2, 3.
    pub resonance: [f64; 3],
}

impl Groups {
    /// Derives every group from validated physical parameters.
    pub fn new(p: &Params) -> Self {
        let k2 = p.gyration2();
        let eps = p.h / p.l;
        let mu = p.h * p.h / (p.h * p.h + k2);
        let omega_n2 = p.g / (p.l * p.omega * p.omega);
        let big_omega2 = p.g * p.h / ((p.h * p.h + k2) * p.omega * p.omega);
        let (nu_slow, nu_fast) = mode_frequencies(omega_n2, big_omega2, mu);
        Groups {
            eps,
            delta: p.a / p.h,
            sigma: p.b / p.h,
            mu,
            gamma: p.l * p.l / (p.h * p.h + k2),
            omega_n2,
            big_omega2,
            nu_slow,
            nu_fast,
            resonance: [1.0, 2.0, 3.0].map(|n| resonance_distance(omega_n2, big_omega2, mu, n)),
        }
    }

    /// omega_n = sqrt(g / l) / w.
    pub fn omega_n(&self) -> f64 {
        self.omega_n2.sqrt()
    }

    /// Omega, the body-pendulum frequency over w.
    pub fn big_omega(&self) -> f64 {
        self.big_omega2.sqrt()
    }

    /// The two mode frequencies, slow first.
    pub fn modes(&self) -> [f64; 2] {
        [self.nu_slow, self.nu_fast]
    }
}

/// D(nu) = (omega_n^2 - nu^2)(Omega^2 - nu^2) - mu nu^4: the linear system's characteristic
/// polynomial in nu^2. It vanishes at the mode frequencies; at an integer n it is D_n.
pub fn resonance_distance(omega_n2: f64, big_omega2: f64, mu: f64, nu: f64) -> f64 {
    let nu2 = nu * nu;
    (omega_n2 - nu2) * (big_omega2 - nu2) - mu * nu2 * nu2
}

/// The linear mode frequencies (slow, fast) in units of w:
/// nu^2 = [omega_n^2 + Omega^2 -+ sqrt((omega_n^2 - Omega^2)^2 + 4 mu omega_n^2 Omega^2)] / (2 (1 - mu)).
pub fn mode_frequencies(omega_n2: f64, big_omega2: f64, mu: f64) -> (f64, f64) {
    let sum = omega_n2 + big_omega2;
    let root = ((omega_n2 - big_omega2).powi(2) + 4.0 * mu * omega_n2 * big_omega2).sqrt();
    let den = 2.0 * (1.0 - mu);
    // The slow root suffers cancellation when mu Omega^2 omega_n^2 is small against sum^2;
    // use the product of the roots, nu_s^2 nu_f^2 = omega_n^2 Omega^2 / (1 - mu), instead.
    let fast2 = (sum + root) / den;
    let slow2 = omega_n2 * big_omega2 / ((1.0 - mu) * fast2);
    (slow2.sqrt(), fast2.sqrt())
}
