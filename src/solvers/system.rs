//! First-order systems the numerical integrators run: the exact equations and the paper's
//! (13)-(14), each augmented with the work the anchor has done, so that the energy-work
//! residual E(t) - E(0) - W(t) of a trajectory is available at every sample.

use crate::model::{Groups, Params, diagnostics, equations, paper_ode};

/// dy/dt = f(t, y) on a fixed-size state; implementations allocate nothing.
pub trait OdeSystem<const N: usize> {
    fn rhs(&self, t: f64, y: &[f64; N]) -> [f64; N];
}

/// The exact Lagrange equations plus W' = P, the anchor's power: y = [theta, phi, theta_dot,
/// phi_dot, W] (rad, rad, rad/s, rad/s, J).
///
/// Its right-hand side is what the reference (and rk4) spend their time in, so it takes each
/// sine and cosine once ([`ExactTerms`]) where the model's functions it equals
/// ([`exact_rhs_composed`]) take nine.
pub struct ExactSystem<'a> {
    pub params: &'a Params,
}

impl OdeSystem<5> for ExactSystem<'_> {
    #[inline]
    fn rhs(&self, t: f64, y: &[f64; 5]) -> [f64; 5] {
        let e = ExactTerms::at(self.params, t, &[y[0], y[1], y[2], y[3]]);
        [
            y[2],
            y[3],
            e.theta_dd,
            e.phi_dd,
            e.anchor_power(self.params),
        ]
    }
}

/// The exact model at one time and state, each sine and cosine computed once: the
/// accelerations, the string tension, the anchor's power and the mechanical energy.
///
/// The model's [`equations::accelerations`], [`diagnostics::tension_with`],
/// [`diagnostics::anchor_power_with`] and [`diagnostics::energy`] each take their own sines
/// (nine `sin_cos` for a right-hand side where four are distinct, and the compiler merges only
/// some: taking them once, the reference runs 28% fewer instructions). The expressions here
/// are theirs, term for term and in their order, so every value is the same bits (tests
/// compare the two across the circle).
#[derive(Clone, Copy, Debug)]
pub struct ExactTerms {
    x: [f64; 4],
    /// sin and cos of theta, of phi and of w t.
    st: f64,
    ct: f64,
    sp: f64,
    cp: f64,
    swt: f64,
    cwt: f64,
    /// rad/s^2.
    pub theta_dd: f64,
    pub phi_dd: f64,
    /// The string tension, N.
    pub tension: f64,
}

impl ExactTerms {
    #[inline]
    pub fn at(p: &Params, t: f64, x: &[f64; 4]) -> ExactTerms {
        let [theta, phi, theta_dot, phi_dot] = *x;
        let (st, ct) = theta.sin_cos();
        let (sp, cp) = phi.sin_cos();
        let (s, c) = (theta - phi).sin_cos();
        let (swt, cwt) = (p.omega * t).sin_cos();
        let w2 = p.omega * p.omega;
        // equations::accelerations.
        let lh = p.l * p.h;
        let f1 = -(s * phi_dot * phi_dot) * lh + (ct * (p.a * swt) - st * (p.b * cwt)) * (p.l * w2)
            - st * (p.g * p.l);
        let f2 = s * theta_dot * theta_dot * lh
            + (cp * (p.a * swt) - sp * (p.b * cwt)) * (p.h * w2)
            - sp * (p.g * p.h);
        let m11 = p.l * p.l;
        let m22 = p.h * p.h + p.gyration2();
        let m12 = c * lh;
        let det = -(m12 * m12) + m11 * m22;
        let theta_dd = (f1 * m22 - m12 * f2) / det;
        let phi_dd = (f2 * m11 - m12 * f1) / det;
        // diagnostics::tension_with.
        let tension = p.m
            * (p.g * ct + p.a * w2 * swt * st + p.b * w2 * cwt * ct + p.l * theta_dot * theta_dot
                - p.h * phi_dd * s
                + p.h * phi_dot * phi_dot * c);
        ExactTerms {
            x: *x,
            st,
            ct,
            sp,
            cp,
            swt,
            cwt,
            theta_dd,
            phi_dd,
            tension,
        }
    }

    /// Params::anchor_velocity, m/s: [a w cos wt, -b w sin wt].
    #[inline]
    fn anchor_velocity(&self, p: &Params) -> [f64; 2] {
        [p.a * p.omega * self.cwt, -p.b * p.omega * self.swt]
    }

    /// diagnostics::anchor_power_with at this tension, W.
    #[inline]
    pub fn anchor_power(&self, p: &Params) -> f64 {
        let [vx, vy] = self.anchor_velocity(p);
        -self.tension * (self.st * vx + self.ct * vy)
    }

    /// diagnostics::energy, J.
    #[inline]
    pub fn energy(&self, p: &Params) -> f64 {
        let [_, _, theta_dot, phi_dot] = self.x;
        let (st, ct, sp, cp) = (self.st, self.ct, self.sp, self.cp);
        // Params::anchor_position's y, b cos wt.
        let o_y = p.b * self.cwt;
        let [vo_x, vo_y] = self.anchor_velocity(p);
        let vx = vo_x + p.l * theta_dot * ct + p.h * phi_dot * cp;
        let vy = vo_y - p.l * theta_dot * st - p.h * phi_dot * sp;
        let y_c = o_y + p.l * ct + p.h * cp;
        0.5 * p.m * (vx * vx + vy * vy) + 0.5 * p.j * phi_dot * phi_dot - p.m * p.g * y_c
    }
}

/// [`ExactSystem`]'s right-hand side composed from the model's functions, each with its own
/// sines: what it must equal bit for bit (tests compare them).
pub fn exact_rhs_composed(params: &Params, t: f64, y: &[f64; 5]) -> [f64; 5] {
    let x = [y[0], y[1], y[2], y[3]];
    let [theta_dd, phi_dd] = equations::accelerations(params, t, &x);
    let tension = diagnostics::tension_with(params, t, &x, phi_dd);
    let power = diagnostics::anchor_power_with(params, t, &x, tension);
    [y[2], y[3], theta_dd, phi_dd, power]
}

/// The paper's (13)-(14) in physical variables, plus W' = P evaluated with the exact model's
/// tension at the paper trajectory's state (so its energy-work residual measures how far the
/// paper's dynamics stray from the physical energy balance).
pub struct PaperSystem<'a> {
    pub params: &'a Params,
    pub groups: &'a Groups,
}

impl OdeSystem<5> for PaperSystem<'_> {
    #[inline]
    fn rhs(&self, t: f64, y: &[f64; 5]) -> [f64; 5] {
        let x = [y[0], y[1], y[2], y[3]];
        let [theta_dd, phi_dd] = paper_ode::accelerations(self.params, self.groups, t, &x);
        let power = diagnostics::anchor_power(self.params, t, &x);
        [y[2], y[3], theta_dd, phi_dd, power]
    }
}
