//! Solver-independent diagnostics of a state: the string tension, the mechanical energy and
//! the power the moving anchor feeds in (`docs/model.md`, "String tension" and "Energy and work").
//! A trajectory of any solver can be checked with these: a negative tension means a real
//! string would have gone slack, and E(t) - E(0) - int P dt must stay zero. Each expression is
//! written once, as a `*_from` form on sines and cosines taken once ([`Trig`]), which the
//! functions of a time and state call.

use super::{Params, State, Terms, Trig};

/// String tension T (N) at time `t` (s) and state `x`, given the body's angular acceleration
/// `phi_dd` (rad/s^2):
///
/// ```text
/// T = m [ g cos θ + a w^2 sin wt sin θ + b w^2 cos wt cos θ + l θ'^2 - h φ'' sin(θ-φ) + h φ'^2 cos(θ-φ) ]
/// ```
pub fn tension_with(p: &Params, t: f64, x: &State, phi_dd: f64) -> f64 {
    tension_from(p, &Trig::at(p, t, x), x, phi_dd)
}

/// [`tension_with`] from the sines and cosines `trig` of this time and state.
#[inline]
pub fn tension_from(p: &Params, trig: &Trig<f64>, x: &State, phi_dd: f64) -> f64 {
    let [_, _, theta_dot, phi_dot] = *x;
    let Trig {
        st,
        ct,
        s,
        c,
        swt,
        cwt,
        ..
    } = *trig;
    let w2 = p.omega * p.omega;
    p.m * (p.g * ct + p.a * w2 * swt * st + p.b * w2 * cwt * ct + p.l * theta_dot * theta_dot
        - p.h * phi_dd * s
        + p.h * phi_dot * phi_dot * c)
}

/// String tension T (N) with phi'' taken from the exact equations at this state.
pub fn tension(p: &Params, t: f64, x: &State) -> f64 {
    Terms::at(p, t, x).tension
}

/// Mechanical energy E = (m/2)|v_C|^2 + (J/2) phi'^2 - m g y_C (J), with y_C the downward
/// coordinate of the centre of mass.
pub fn energy(p: &Params, t: f64, x: &State) -> f64 {
    energy_from(p, &Trig::at(p, t, x), x)
}

/// [`energy`] from the sines and cosines `trig` of this time and state.
#[inline]
pub fn energy_from(p: &Params, trig: &Trig<f64>, x: &State) -> f64 {
    let [_, _, theta_dot, phi_dot] = *x;
    let Trig {
        st,
        ct,
        sp,
        cp,
        swt,
        cwt,
        ..
    } = *trig;
    let [_, o_y] = p.anchor_position_from(swt, cwt);
    let [vo_x, vo_y] = p.anchor_velocity_from(swt, cwt);
    let vx = vo_x + p.l * theta_dot * ct + p.h * phi_dot * cp;
    let vy = vo_y - p.l * theta_dot * st - p.h * phi_dot * sp;
    let y_c = o_y + p.l * ct + p.h * cp;
    0.5 * p.m * (vx * vx + vy * vy) + 0.5 * p.j * phi_dot * phi_dot - p.m * p.g * y_c
}

/// Power (W) the anchor feeds into the string-and-body system, P = -T u . v_O1, with u the unit
/// vector from O1 to O2, given the tension `tension` (N).
pub fn anchor_power_with(p: &Params, t: f64, x: &State, tension: f64) -> f64 {
    anchor_power_from(p, &Trig::at(p, t, x), tension)
}

/// [`anchor_power_with`] from the sines and cosines `trig` of this time and state.
#[inline]
pub fn anchor_power_from(p: &Params, trig: &Trig<f64>, tension: f64) -> f64 {
    let [vx, vy] = p.anchor_velocity_from(trig.swt, trig.cwt);
    -tension * (trig.st * vx + trig.ct * vy)
}

/// Anchor power P (W) with the tension from the exact equations at this state.
pub fn anchor_power(p: &Params, t: f64, x: &State) -> f64 {
    Terms::at(p, t, x).anchor_power(p)
}
