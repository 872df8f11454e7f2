//! The sines and cosines the exact model's expressions share, taken once for a time and state
//! ([`Trig`]: of theta, phi, theta - phi and w t), and the exact model evaluated on one set of
//! them ([`Terms`]: accelerations, string tension, anchor power, energy).
//!
//! The expressions are written once, in `equations` and `diagnostics` (their `*_from` forms,
//! which take a `Trig`); the model's functions of a time and state are those forms on a `Trig`
//! of their own. [`Terms`] is what the integrators' right-hand side and each ODE sample use:
//! four `sin_cos`, where the functions with their own sines used to take nine (the reference
//! ran 28% fewer instructions for it, by callgrind). The same expressions on the same sines
//! give the same bits.

use super::equations::{self, Scalar};
use super::{Params, State, diagnostics};

/// sin and cos of theta, of phi, of theta - phi and of w t at one time and state.
#[derive(Clone, Copy, Debug)]
pub struct Trig<D> {
    pub st: D,
    pub ct: D,
    pub sp: D,
    pub cp: D,
    /// sin and cos of theta - phi.
    pub s: D,
    pub c: D,
    pub swt: f64,
    pub cwt: f64,
}

impl<D: Scalar> Trig<D> {
    /// The sines and cosines at time `t` (s) and state `x = [theta, phi, theta_dot, phi_dot]`.
    #[inline]
    pub fn at(p: &Params, t: f64, x: &[D; 4]) -> Trig<D> {
        let [theta, phi, _, _] = *x;
        let (st, ct) = theta.sin_cos();
        let (sp, cp) = phi.sin_cos();
        let (s, c) = (theta - phi).sin_cos();
        let (swt, cwt) = (p.omega * t).sin_cos();
        Trig {
            st,
            ct,
            sp,
            cp,
            s,
            c,
            swt,
            cwt,
        }
    }
}

/// The exact model at one time and state, from one [`Trig`]: the accelerations and the string
/// tension, and on request the anchor's power and the mechanical energy.
#[derive(Clone, Copy, Debug)]
pub struct Terms {
    pub x: State,
    pub trig: Trig<f64>,
    /// [`equations::accelerations`], rad/s^2.
    pub theta_dd: f64,
    pub phi_dd: f64,
    /// [`diagnostics::tension`], N.
    pub tension: f64,
}

impl Terms {
    #[inline]
    pub fn at(p: &Params, t: f64, x: &State) -> Terms {
        let trig = Trig::at(p, t, x);
        let [theta_dd, phi_dd] = equations::accelerations_from(p, &trig, x);
        let tension = diagnostics::tension_from(p, &trig, x, phi_dd);
        Terms {
            x: *x,
            trig,
            theta_dd,
            phi_dd,
            tension,
        }
    }

    /// [`diagnostics::anchor_power`], W.
    #[inline]
    pub fn anchor_power(&self, p: &Params) -> f64 {
        diagnostics::anchor_power_from(p, &self.trig, self.tension)
    }

    /// [`diagnostics::energy`], J.
    #[inline]
    pub fn energy(&self, p: &Params) -> f64 {
        diagnostics::energy_from(p, &self.trig, &self.x)
    }
}
