//! The engine-neutral layer tested once, on a synthetic engine whose exact trajectory is known:
//! a `World` that reports the body of a prescribed motion (theta, phi and the string's length
//! given as functions of time, with their derivatives) instead of simulating anything. What the
//! layer makes of it (angles continued over whole turns, rates, tension, energy residual,
//! drift, slack, failures) is compared with the closed forms of that motion, so no engine's
//! own error enters.

use super::neutral::{self, Frame, Rates, Reading, Stepping, World, anchor_at, anchor_velocity};
use crate::error::SolveError;
use crate::model::{Groups, Params};
use crate::solvers::{Problem, Trajectory};
use crate::spec::{Body, TimeGrid};

/// A function of time with its first two derivatives.
type Curve = fn(f64) -> [f64; 3];

/// A prescribed motion reported as an engine would: O2 = O1(t) + L(t) (sin theta, -cos theta)
/// (Y up), the body's rotation phi wrapped into (-pi, pi] so that the layer must continue it.
struct Synthetic {
    p: Params,
    theta: Curve,
    phi: Curve,
    length: Curve,
    t: f64,
    slack_after: f64,
    nan_after: f64,
    frame: Frame,
}

/// The exact kinematics of the motion at `t`: O2, C, v_C, a_C (Y up) and phi, phi_dot.
struct Exact {
    o2: [f64; 2],
    c: [f64; 2],
    v_c: [f64; 2],
    a_c: [f64; 2],
    u: [f64; 2],
    phi: [f64; 3],
}

impl Synthetic {
    fn exact(&self, t: f64) -> Exact {
        let p = &self.p;
        let [th, thd, thdd] = (self.theta)(t);
        let [ph, phd, phdd] = (self.phi)(t);
        let [len, lend, lendd] = (self.length)(t);
        let o1 = anchor_at(p, t);
        let v1 = anchor_velocity(p, t);
        // The anchor's acceleration, Y up: paper (Y down) flipped.
        let [ax, ay] = p.anchor_acceleration(t);
        let a1 = [ax, -ay];
        let (s, c) = th.sin_cos();
        let u = [s, -c];
        let n = [c, s]; // du/dtheta
        let (sp, cp) = ph.sin_cos();
        let w = [sp, -cp]; // O2 -> C over h
        let wn = [cp, sp]; // dw/dphi
        let o2 = [o1[0] + len * u[0], o1[1] + len * u[1]];
        let v2: [f64; 2] = std::array::from_fn(|i| v1[i] + lend * u[i] + len * thd * n[i]);
        let a2: [f64; 2] = std::array::from_fn(|i| {
            a1[i] + lendd * u[i] + 2.0 * lend * thd * n[i] + len * thdd * n[i]
                - len * thd * thd * u[i]
        });
        Exact {
            o2,
            c: std::array::from_fn(|i| o2[i] + p.h * w[i]),
            v_c: std::array::from_fn(|i| v2[i] + p.h * phd * wn[i]),
            a_c: std::array::from_fn(|i| a2[i] + p.h * phdd * wn[i] - p.h * phd * phd * w[i]),
            u,
            phi: [ph, phd, phdd],
        }
    }

    /// The exact tension, N: the string's force on the body is m (a_C - g), along -u.
    fn tension(&self, t: f64) -> f64 {
        let e = self.exact(t);
        let f = [self.p.m * e.a_c[0], self.p.m * (e.a_c[1] + self.p.g)];
        -(f[0] * e.u[0] + f[1] * e.u[1])
    }

    /// The exact mechanical energy, J.
    fn energy(&self, t: f64) -> f64 {
        let e = self.exact(t);
        let p = &self.p;
        0.5 * p.m * (e.v_c[0].powi(2) + e.v_c[1].powi(2))
            + 0.5 * p.j * e.phi[1].powi(2)
            + p.m * p.g * e.c[1]
    }
}

impl World for Synthetic {
    fn step(&mut self, _p: &Params, _t: f64, t_next: f64) {
        self.t = t_next;
    }

    fn read(&self) -> Reading {
        let e = self.exact(self.t);
        let bad = if self.t > self.nan_after {
            f64::NAN
        } else {
            0.0
        };
        let tau = std::f64::consts::TAU;
        Reading {
            o2: [e.o2[0] + bad, e.o2[1]],
            angle: e.phi[0] - tau * (e.phi[0] / tau).round(),
            v_com: e.v_c,
            omega: e.phi[1],
            slack: Some(self.t > self.slack_after),
        }
    }

    fn frame(&self) -> Frame {
        self.frame
    }
}

fn params(a: f64, b: f64) -> Params {
    Params {
        g: 9.81,
        l: 1.0,
        h: 0.5,
        m: 2.0,
        j: 0.3,
        a,
        b,
        omega: 2.0,
    }
}

/// Whirling: theta and phi turn at constant rates, many turns in 10 s.
fn whirl_theta(t: f64) -> [f64; 3] {
    [0.3 + 7.0 * t, 7.0, 0.0]
}
fn whirl_phi(t: f64) -> [f64; 3] {
    [-0.2 - 5.0 * t, -5.0, 0.0]
}
/// A swing with every derivative non-zero.
fn swing_theta(t: f64) -> [f64; 3] {
    let (s, c) = (1.3 * t).sin_cos();
    [0.4 * s, 0.52 * c, -0.676 * s]
}
fn swing_phi(t: f64) -> [f64; 3] {
    let (s, c) = (0.9 * t + 0.5).sin_cos();
    [0.3 * c, -0.27 * s, -0.243 * c]
}
fn rigid(_: f64) -> [f64; 3] {
    [1.0, 0.0, 0.0]
}
/// A string lengthening uniformly at 1 mm/s.
fn drifting(t: f64) -> [f64; 3] {
    [1.0 + 1e-3 * t, 1e-3, 0.0]
}

fn synthetic(p: Params, theta: Curve, phi: Curve, length: Curve) -> Synthetic {
    Synthetic {
        p,
        theta,
        phi,
        length,
        t: 0.0,
        slack_after: f64::INFINITY,
        nan_after: f64::INFINITY,
        frame: Frame::World,
    }
}

/// Runs the layer on `world` over `seconds` sampled every 0.05 s with engine step `dt`.
fn run(
    world: &mut Synthetic,
    dt: f64,
    seconds: f64,
    rates: Rates,
) -> Result<Trajectory, SolveError> {
    let p = world.p;
    let groups = Groups::new(&p);
    let [th, thd, _] = (world.theta)(0.0);
    let [ph, phd, _] = (world.phi)(0.0);
    let problem = Problem {
        params: &p,
        groups: &groups,
        body: &Body::MassProperties,
        initial: [th, ph, thd, phd],
        grid: TimeGrid {
            sample_s: 0.05,
            n_intervals: (seconds / 0.05).round() as usize,
        },
    };
    let how = Stepping {
        solver: "synthetic",
        dt_s: dt,
        substeps: 4,
        rates,
    };
    let mut out = Trajectory::default();
    neutral::run(world, &problem, how, &mut out)?;
    Ok(out)
}

fn max_abs(v: impl Iterator<Item = f64>) -> f64 {
    v.fold(0.0, |m, x| m.max(x.abs()))
}

#[test]
fn angles_are_continued_over_whole_turns_and_linear_rates_are_exact() {
    // 10 s at 7 and -5 rad/s: 11 and 8 whole turns, read back from angles wrapped each step.
    let mut w = synthetic(params(0.1, 0.08), whirl_theta, whirl_phi, rigid);
    let t = run(&mut w, 1e-3, 10.0, Rates::Central).unwrap();
    assert_eq!(t.states.len(), 201);
    let mut angle_err: f64 = 0.0;
    let mut rate_err: f64 = 0.0;
    for (s, &time) in t.states.iter().zip(&t.t) {
        angle_err = angle_err.max((s[0] - whirl_theta(time)[0]).abs());
        angle_err = angle_err.max((s[1] - whirl_phi(time)[0]).abs());
        rate_err = rate_err.max((s[2] - 7.0).abs()).max((s[3] + 5.0).abs());
    }
    // Derived: each angle is an atan2 of O2 - O1 (relative round-off a few eps of |O2| ~ 1 m)
    // added to a running angle of up to 70 rad: 1e-12 rad is ~40x the eps of 70 rad. The
    // central difference divides that by 2 dt = 2e-3 s: 1e-9 rad/s.
    assert!(angle_err < 1e-12, "{angle_err:e}");
    assert!(rate_err < 1e-9, "{rate_err:e}");
    // The raw rates (read from the velocities) are exact too: the same motion, no lag.
    let mut w = synthetic(params(0.1, 0.08), whirl_theta, whirl_phi, rigid);
    let raw = run(&mut w, 1e-3, 10.0, Rates::Raw).unwrap();
    let raw_err = max_abs(raw.states.iter().flat_map(|s| [s[2] - 7.0, s[3] + 5.0]));
    assert!(raw_err < 1e-11, "{raw_err:e}");
    let drift = max_abs(t.diagnostics.drift.as_ref().unwrap().iter().copied());
    assert!(drift < 1e-14, "{drift:e}");
}

/// max |reported - exact| of the tension (N) after t = 0, the energy residual against the
/// exact E(t) - E(0) - W(t) (J), theta_dot (rad/s), and the tension at t = 0 (N), over 6 s of
/// a swing at step `dt` on a moving anchor (or a fixed one).
fn swing_errors(dt: f64, fixed: bool) -> [f64; 4] {
    let p = if fixed {
        params(0.0, 0.0)
    } else {
        params(0.3, 0.2)
    };
    let mut w = synthetic(p, swing_theta, swing_phi, rigid);
    let t = run(&mut w, dt, 6.0, Rates::Central).unwrap();
    let exact = synthetic(p, swing_theta, swing_phi, rigid);
    let tension = t.diagnostics.tension.as_ref().unwrap();
    let residual = t.diagnostics.energy_residual.as_ref().unwrap();
    // The anchor's exact work up to each sample: int F . v_O1 dt, by Simpson on a fine grid.
    let power = |s: f64| {
        let e = exact.exact(s);
        let f = [p.m * e.a_c[0], p.m * (e.a_c[1] + p.g)];
        let v = anchor_velocity(&p, s);
        f[0] * v[0] + f[1] * v[1]
    };
    let mut work = 0.0;
    let (mut e_t, mut e_e, mut e_r) = (0.0_f64, 0.0_f64, 0.0_f64);
    for (k, &time) in t.t.iter().enumerate() {
        if k > 0 {
            let n = 200;
            let h = 0.05 / n as f64;
            let t0 = t.t[k - 1];
            work += (0..n)
                .map(|i| {
                    let a = t0 + i as f64 * h;
                    h / 6.0 * (power(a) + 4.0 * power(a + 0.5 * h) + power(a + h))
                })
                .sum::<f64>();
        }
        let truth = exact.energy(time) - exact.energy(0.0) - work;
        e_e = e_e.max((residual[k] - truth).abs());
        if k > 0 {
            e_t = e_t.max((tension[k] - exact.tension(time)).abs());
        }
        e_r = e_r.max((t.states[k][2] - swing_theta(time)[1]).abs());
    }
    [e_t, e_e, e_r, (tension[0] - exact.tension(0.0)).abs()]
}

#[test]
fn tension_energy_and_rates_converge_at_second_order_to_the_closed_forms() {
    // Each is a second-order difference or sum of the exact motion (the tension a central
    // difference of velocities over 2 dt, the work a midpoint sum, the rate a central
    // difference of angles), so halving dt divides each error by 4: observed order 2.
    let coarse = swing_errors(2e-3, false);
    let fine = swing_errors(1e-3, false);
    for (q, name) in ["tension", "energy residual", "theta_dot"]
        .iter()
        .enumerate()
    {
        let order = (coarse[q] / fine[q]).log2();
        assert!(
            (order - 2.0).abs() < 0.1,
            "{name}: {:e} -> {:e}, order {order}",
            coarse[q],
            fine[q]
        );
    }
    // At t = 0 the tension is the mean over the second step, [dt, 2 dt] (rapier's first step
    // starts its anchor from rest): 1.5 dt off, first order.
    let order0 = (coarse[3] / fine[3]).log2();
    assert!((order0 - 1.0).abs() < 0.1, "t = 0: order {order0}");
}

#[test]
fn on_a_fixed_anchor_the_energy_residual_is_the_energy_error_exactly() {
    // W = 0 when the anchor does not move, so the residual is E(t) - E(0) from the readings:
    // exact for exact readings, to round-off of E ~ 30 J.
    let [_, energy, _, _] = swing_errors(1e-3, true);
    assert!(energy < 1e-12, "{energy:e}");
}

#[test]
fn drift_is_the_string_length_error_and_slack_is_passed_through() {
    let mut w = synthetic(params(0.3, 0.2), swing_theta, swing_phi, drifting);
    w.slack_after = 1.0;
    let t = run(&mut w, 1e-3, 2.0, Rates::Central).unwrap();
    let drift = t.diagnostics.drift.as_ref().unwrap();
    for (d, &time) in drift.iter().zip(&t.t) {
        assert!((d - 1e-3 * time).abs() < 1e-14, "{time}: {d:e}");
    }
    // theta is read from O2 - O1 whatever the length: still exact.
    let theta = max_abs(
        t.states
            .iter()
            .zip(&t.t)
            .map(|(s, &x)| s[0] - swing_theta(x)[0]),
    );
    assert!(theta < 1e-14, "{theta:e}");
    let slack = t.diagnostics.slack.as_ref().unwrap();
    // No step has acted at t = 0: not slack there, whatever the engine reports.
    assert!(!slack[0]);
    for (k, (&s, &time)) in slack.iter().zip(&t.t).enumerate().skip(1) {
        assert_eq!(s, time > 1.0, "sample {k}");
    }
}

#[test]
fn in_the_anchor_frame_no_tension_or_energy_is_read() {
    let mut w = synthetic(params(0.0, 0.0), swing_theta, swing_phi, rigid);
    w.frame = Frame::Anchor;
    let t = run(&mut w, 1e-3, 1.0, Rates::Central).unwrap();
    assert!(t.diagnostics.tension.is_none());
    assert!(t.diagnostics.energy_residual.is_none());
    assert!(t.diagnostics.drift.is_some());
}

#[test]
fn bodies_that_fly_apart_fail_with_the_quantities_and_the_time() {
    let mut w = synthetic(params(0.3, 0.2), swing_theta, swing_phi, rigid);
    w.nan_after = 0.32;
    let err = run(&mut w, 1e-3, 2.0, Rates::Central).unwrap_err();
    let SolveError::Failed {
        solver,
        t_s,
        message,
    } = err;
    assert_eq!(solver, "synthetic");
    // The first sample after 0.32 s: its angle is read from a NaN position.
    assert_eq!(t_s, 7.0 * 0.05);
    assert!(message.contains("theta"), "{message}");
    assert!(message.contains("flew apart"), "{message}");
}
