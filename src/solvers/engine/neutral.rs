//! The engine-neutral layer, written once for every engine: the stepping loop over the grid
//! and everything that turns an engine's raw body state into the paper's angles. An engine is
//! one [`World`]: it builds its world, moves the anchor and steps (`World::step`), and reports
//! the body's pose and velocity and whether its rope is slack (`World::read`). From those
//! readings this module makes the angles, continued by the rotation since the previous step so
//! that whole turns are counted; the rates at the sample instant (a central difference of those
//! angles, or the engine's own velocities where they are the state's); the string's tension
//! from the body's momentum balance; the energy residual; the drift and the slack.
//! `docs/engine.md` gives the measurements behind each choice; the tests at the bottom run the
//! layer on a synthetic engine whose exact trajectory is known.
//!
//! Engine coordinates are Y up: (X, Y_up) = (x, -y_paper). The body's frame has its origin at
//! O2 and its centre of mass C at (0, -h) when its rotation is 0, so its rotation angle is phi.

use crate::error::SolveError;
use crate::model::{Params, State};
use crate::solvers::{Cost, Problem, Sample, Samples};

/// O1(t) in engine coordinates (Y up), m.
pub(crate) fn anchor_at(p: &Params, t: f64) -> [f64; 2] {
    let [x, y] = p.anchor_position(t);
    [x, -y]
}

/// O1's velocity at `t` in engine coordinates (Y up), m/s.
pub(crate) fn anchor_velocity(p: &Params, t: f64) -> [f64; 2] {
    let [x, y] = p.anchor_velocity(t);
    [x, -y]
}

/// The centre-of-mass velocity (Y up, m/s) of state `x` when the anchor moves at `v_o1` (Y up).
pub(crate) fn com_velocity(p: &Params, x: &State, v_o1: [f64; 2]) -> [f64; 2] {
    let [theta, phi, theta_dot, phi_dot] = *x;
    // Paper coordinates (Y down), then flip y.
    let vx = p.l * theta_dot * theta.cos() + p.h * phi_dot * phi.cos();
    let vy = -p.l * theta_dot * theta.sin() - p.h * phi_dot * phi.sin();
    [v_o1[0] + vx, v_o1[1] - vy]
}

/// O2 (Y up, m) of state `x` with the anchor at `o1` (Y up).
pub(crate) fn o2_position(p: &Params, x: &State, o1: [f64; 2]) -> [f64; 2] {
    let (st, ct) = x[0].sin_cos();
    [o1[0] + p.l * st, o1[1] - p.l * ct]
}

/// What an engine reports of its body at the end of a step, in engine coordinates, f64.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reading {
    /// O2, where the string meets the body, m.
    pub o2: [f64; 2],
    /// The body's rotation, rad, on any branch (the layer continues it): phi.
    pub angle: f64,
    /// The body's centre-of-mass velocity, m/s.
    pub v_com: [f64; 2],
    /// The body's angular velocity, rad/s.
    pub omega: f64,
    /// For a one-sided string: whether it carried no force in the step's last substep.
    /// `None` for a string that cannot go slack.
    pub slack: Option<bool>,
}

/// The frame an engine's readings are in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Frame {
    /// The world's inertial frame: O1 moves on the ellipse, and the body's momentum balance
    /// gives the string's tension and the anchor's work.
    World,
    /// The anchor's frame (O1 fixed at the origin, its acceleration folded into gravity): the
    /// angles and rates are the same, but no tension or energy is read from it.
    Anchor,
}

/// How the rates are read at a sample.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
// Raw and HalfStep are kept for the measurement that chose Central for rapier (`rates.rs`).
#[cfg_attr(not(test), allow(dead_code))]
pub enum Rates {
    /// The velocities as the engine left them. Right for an engine whose step ends on the
    /// state it integrates (MuJoCo's generalized velocities); in an engine that integrates
    /// each substep semi-implicitly (rapier, Box2D) they are the last substep's chord
    /// velocities, centred half a substep before the sample, so they lag the angles.
    Raw,
    /// The raw rates moved forward half a substep with their step-to-step change.
    HalfStep,
    /// The central difference of the step-continued angles over the steps either side of the
    /// sample: the rate of the engine's own trajectory at the sample instant, second order in
    /// dt (`rapier/rates.rs` measures all three on rapier).
    Central,
}

/// One engine: a world that steps and is read back. Implemented once per engine; everything
/// else is in this module.
pub trait World {
    /// Moves the anchor to O1(`t_next`) and advances the world from `t` to `t_next`, s.
    fn step(&mut self, p: &Params, t: f64, t_next: f64);
    /// The body's state now.
    fn read(&self) -> Reading;
    /// The frame [`World::read`] reports in.
    fn frame(&self) -> Frame {
        Frame::World
    }
}

/// How the loop runs one engine configuration.
#[derive(Clone, Copy, Debug)]
pub struct Stepping<'a> {
    /// The solver's id, for error messages.
    pub solver: &'a str,
    /// The engine's step, s; divides the sample interval.
    pub dt_s: f64,
    /// The engine's substeps per step (for [`Rates::HalfStep`]).
    pub substeps: usize,
    pub rates: Rates,
}

/// What one engine step leaves behind, read at its end.
#[derive(Clone, Copy, Debug)]
pub struct Obs {
    /// theta and phi, rad, continued from the previous step by the rotation since then, so
    /// that whole turns are counted.
    pub angles: [f64; 2],
    /// theta_dot and phi_dot as read from the velocities (the `Raw` rates), rad/s.
    pub rates: [f64; 2],
    /// |O1 O2| - l, m.
    drift: f64,
    slack: Option<bool>,
    /// The unit vector O1 -> O2 (engine coordinates).
    along: [f64; 2],
    /// The body's centre-of-mass velocity, m/s (engine coordinates).
    v_com: [f64; 2],
    /// The body's angular velocity, rad/s.
    omega: f64,
    /// The height of its centre of mass, m (engine coordinates).
    y_com: f64,
}

impl Obs {
    /// The body's mechanical energy, J: kinetic plus m g Y_C (meaningful in the world frame).
    /// Taken only at the samples, not at every step.
    fn energy(&self, p: &Params) -> f64 {
        let [vx, vy] = self.v_com;
        0.5 * p.m * (vx * vx + vy * vy)
            + 0.5 * p.j * self.omega * self.omega
            + p.m * p.g * self.y_com
    }
}

/// The engine's state at time `t`, its angles continued from `last` (rad).
pub fn observe(world: &impl World, p: &Params, t: f64, last: [f64; 2]) -> Obs {
    let b = world.read();
    let (o1, v_o1) = match world.frame() {
        Frame::Anchor => ([0.0, 0.0], [0.0, 0.0]),
        // The prescribed motion's own velocity at t, not the kinematic body's chord velocity
        // (which lags half a step and reads 0 before the first step): measured 2.5-3x more
        // accurate in rapier's raw theta_dot on moderate and paper-h200.
        Frame::World => (anchor_at(p, t), anchor_velocity(p, t)),
    };
    let (rx, ry) = (b.o2[0] - o1[0], b.o2[1] - o1[1]);
    let theta = last[0] + wrap(rx.atan2(-ry) - last[0]);
    let phi = last[1] + wrap(b.angle - last[1]);
    let w = b.omega;
    // v_O2 = v_C + w x (O2 - C), with C at (0, -h) in the body frame.
    let (sp, cp) = b.angle.sin_cos();
    let (dx, dy) = (-p.h * sp, p.h * cp);
    let (vx, vy) = (b.v_com[0] - w * dy, b.v_com[1] + w * dx);
    let (wx, wy) = (vx - v_o1[0], vy - v_o1[1]);
    let len2 = rx * rx + ry * ry;
    let len = len2.sqrt();
    let y_com = b.o2[1] - dy;
    Obs {
        angles: [theta, phi],
        rates: [(rx * wy - ry * wx) / len2, w],
        drift: len - p.l,
        slack: b.slack,
        along: [rx / len, ry / len],
        v_com: b.v_com,
        omega: w,
        y_com,
    }
}

/// The force the string puts on the body between two observations `dt_s` apart (N, engine
/// coordinates), from its momentum balance: only gravity and the string act on it (a shape's
/// collider is a sensor). An engine's reported joint impulse is not used: rapier writes back
/// only the last substep's, which misses the anchor's acceleration (the kinematic anchor moves
/// at its step's chord velocity, so the joint takes up each step's change of anchor velocity
/// in the first substep; measured on paper-h200: that impulse reads m g within 0.002 N while
/// the tension swings by m b w^2 = 1.96 N).
fn string_force(p: &Params, from: &Obs, to: &Obs, dt_s: f64) -> [f64; 2] {
    std::array::from_fn(|i| {
        let gravity = if i == 1 { -p.g } else { 0.0 };
        p.m * ((to.v_com[i] - from.v_com[i]) / dt_s - gravity)
    })
}

/// The string's tension (N) between two observations `dt_s` apart, projected on the string at
/// `mid`: the string pulls the body towards O1, along -u.
fn tension(p: &Params, from: &Obs, to: &Obs, mid: &Obs, dt_s: f64) -> f64 {
    let force = string_force(p, from, to, dt_s);
    -(force[0] * mid.along[0] + force[1] * mid.along[1])
}

/// The angle in (-pi, pi] congruent to `a`.
fn wrap(a: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    a - tau * (a / tau).round()
}

/// Steps `world` (built at the problem's initial state) over the problem's grid and pushes a
/// sample at every grid time. One step more than the grid needs is taken, for the last
/// sample's central difference.
pub fn run(
    world: &mut impl World,
    problem: &Problem,
    how: Stepping,
    out: &mut dyn Samples,
) -> Result<Cost, SolveError> {
    let p = problem.params;
    let grid = problem.grid;
    let dt = how.dt_s;
    let substep = dt / how.substeps as f64;
    let per_sample = (grid.sample_s / dt).round() as u64;
    let last_step = per_sample * grid.n_intervals as u64 + 1;
    let x0 = problem.initial;
    let inertial = world.frame() == Frame::World;
    // At t = 0 the velocities are the initial state's, set exactly: no lag to correct.
    let first = observe(world, p, 0.0, [x0[0], x0[1]]);
    let first_energy = first.energy(p);
    // On a fixed anchor the anchor does no work: nothing to sum.
    let anchor_moves = inertial && (p.a != 0.0 || p.b != 0.0);
    // The work the string has done on the body: the anchor's, since an inextensible string
    // passes it on whole (F . v_O2 = F . v_O1 when |O1 O2| is constant), summed step by step
    // as the step's impulse times the anchor's velocity at mid-step; 0 on a fixed anchor.
    let mut work = 0.0;
    let mut record = |i: usize, obs: &Obs, rate: [f64; 2], force: f64, work: f64| {
        out.push(&Sample {
            k: i,
            t: grid.time(i),
            state: [obs.angles[0], obs.angles[1], rate[0], rate[1]],
            tension: inertial.then_some(force),
            energy_residual: inertial.then(|| obs.energy(p) - first_energy - work),
            drift: Some(obs.drift),
            slack: obs.slack,
        });
    };
    let (mut before, mut at) = (first, first);
    let mut work_at = 0.0;
    for k in 1..=last_step {
        let (t, t_next) = ((k - 1) as f64 * dt, k as f64 * dt);
        world.step(p, t, t_next);
        let next = observe(world, p, t_next, at.angles);
        if anchor_moves {
            let f = string_force(p, &at, &next, dt);
            let v = anchor_velocity(p, 0.5 * (t + t_next));
            work += (f[0] * v[0] + f[1] * v[1]) * dt;
        }
        if k == 2 {
            // At t = 0 no step has acted yet: the rope is not slack, and the force is read
            // over the second step, because in the first rapier's kinematic anchor starts from
            // rest to its chord velocity (0.98 N off on paper-h200 over the first step, 5e-5 N
            // over the second).
            let t0 = Obs {
                slack: first.slack.map(|_| false),
                ..first
            };
            record(0, &t0, first.rates, tension(p, &at, &next, &at, dt), 0.0);
        }
        // The step before this one ended on a sample (k - 1 > 0): finish that sample.
        if k >= 2 && (k - 1) % per_sample == 0 {
            let rate: [f64; 2] = std::array::from_fn(|j| match how.rates {
                Rates::Raw => at.rates[j],
                Rates::HalfStep => {
                    at.rates[j] + 0.5 * substep * (at.rates[j] - before.rates[j]) / dt
                }
                Rates::Central => (next.angles[j] - before.angles[j]) / (2.0 * dt),
            });
            // Over the two steps around the sample; in rapier and Box2D the velocities are
            // each centred half a substep before their step's end, so this is the force at
            // half a substep before the sample, a lag of O(substep) against the string's own
            // O(dt) error. The first step is never part of an interval: over it the body's
            // velocity goes from the exact initial one to the engine's half-substep-centred
            // one (4.0 N off on slack-string in rapier), so a sample on step 1 takes the step
            // after it.
            let force = if k == 2 {
                tension(p, &at, &next, &at, dt)
            } else {
                tension(p, &before, &next, &at, 2.0 * dt)
            };
            let i = ((k - 1) / per_sample) as usize;
            if at.angles.iter().chain(&rate).any(|v| !v.is_finite()) {
                let which: Vec<&str> = at
                    .angles
                    .iter()
                    .chain(&rate)
                    .zip(["theta", "phi", "theta_dot", "phi_dot"])
                    .filter(|(v, _)| !v.is_finite())
                    .map(|(_, n)| n)
                    .collect();
                return Err(SolveError::Failed {
                    solver: how.solver.to_string(),
                    t_s: grid.time(i),
                    message: format!(
                        "the engine's {} no longer finite: its bodies flew apart",
                        which.join(", ") + if which.len() == 1 { " is" } else { " are" }
                    ),
                });
            }
            record(i, &at, rate, force, work_at);
        }
        before = at;
        at = next;
        work_at = work;
    }
    Ok(Cost {
        wall_s: 0.0,
        steps: last_step,
        rhs_evals: None,
    })
}
