//! Reading the engine back, compiled with the adapter once per precision: the per-step
//! observation (angles continued by the rotation since the previous step, raw rates, drift,
//! the rope's slack, the body's momentum), the rates at the sample instant, the string's
//! tension from the joint's impulse over the steps around each sample, and the loop that
//! steps the world over the grid. `docs/engine.md` gives the measurements behind each choice.

// `x as Real` is a real conversion in the f32 build and a no-op in the f64 one.
#![allow(clippy::unnecessary_cast)]

use super::*;

/// How the engine's rates are read at a sample. rapier integrates each substep
/// semi-implicitly (velocity first, then the position with the new velocity), so the
/// velocities it leaves behind are the last substep's chord velocities, centred half a substep
/// before the sample; read as they are, the rates lag the angles.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
// Raw and HalfStep are kept for the measurement that chose Central (`rates.rs`).
#[cfg_attr(not(test), allow(dead_code))]
pub(super) enum Rates {
    /// The velocities as rapier left them (the lag included).
    Raw,
    /// The raw rates moved forward half a substep with their step-to-step change.
    HalfStep,
    /// The central difference of the step-unwrapped angles over the steps either side of the
    /// sample: the rate of the engine's own trajectory at the sample instant, second order in
    /// dt. What the solver reports (`adapter::tests` measures all three).
    Central,
}

/// What one engine step leaves behind, read at its end.
#[derive(Clone, Copy, Debug)]
pub(super) struct Obs {
    /// theta and phi, rad, continued from the previous step by the rotation since then, so
    /// that whole turns are counted.
    pub(super) angles: [f64; 2],
    /// theta_dot and phi_dot as read from the velocities (the `Raw` rates), rad/s.
    pub(super) rates: [f64; 2],
    /// |O1 O2| - l, m.
    drift: f64,
    /// Whether the rope carried no force in the step's last substep.
    slack: bool,
    /// The unit vector O1 -> O2 (engine coordinates).
    along: [f64; 2],
    /// The body's centre-of-mass velocity, m/s (engine coordinates).
    v_com: [f64; 2],
}

/// The engine's state at time `t`, its angles continued from `last` (rad).
pub(super) fn observe(rig: &Rig, p: &Params, t: f64, last: [f64; 2]) -> Obs {
    let rb = &rig.world.bodies[rig.body];
    let (o1, v_o1) = if rig.anchor_frame {
        ([0.0, 0.0], [0.0, 0.0])
    } else {
        // The prescribed motion's own velocity at t, not the kinematic body's chord velocity
        // (which lags half a step and reads 0 before the first step): measured 2.5-3x more
        // accurate in the raw theta_dot on moderate and paper-h200.
        (anchor_at(p, t), anchor_velocity(p, t))
    };
    let o2 = rb.translation();
    let (o2x, o2y) = (o2.x as f64, o2.y as f64);
    let (rx, ry) = (o2x - o1[0], o2y - o1[1]);
    let theta = last[0] + wrap(rx.atan2(-ry) - last[0]);
    let phi_raw = rb.rotation().angle() as f64;
    let phi = last[1] + wrap(phi_raw - last[1]);
    let w = rb.angvel() as f64;
    let lv = rb.linvel();
    // v_O2 = v_C + w x (O2 - C). C sits at (0, -h) in the body frame by construction; rapier's
    // own `center_of_mass()` is not updated until the first step, so it cannot be used at t = 0.
    let (sp, cp) = phi_raw.sin_cos();
    let (dx, dy) = (-p.h * sp, p.h * cp);
    let (vx, vy) = (lv.x as f64 - w * dy, lv.y as f64 + w * dx);
    let (wx, wy) = (vx - v_o1[0], vy - v_o1[1]);
    let len2 = rx * rx + ry * ry;
    // The rope's only constraint is its max-distance limit on the coupled linear axes.
    let slack = rig.string == StringModel::Rope
        && rig
            .joint
            .and_then(|h| rig.world.impulse_joints.get(h))
            .is_some_and(|j| j.data.limits[JointAxis::LinX as usize].impulse <= 0.0);
    let len = len2.sqrt();
    Obs {
        angles: [theta, phi],
        rates: [(rx * wy - ry * wx) / len2, w],
        drift: len - p.l,
        slack,
        along: [rx / len, ry / len],
        v_com: [lv.x as f64, lv.y as f64],
    }
}

/// The string's tension (N) between two observations `dt_s` apart: the joint's impulse over
/// that interval, from the body's momentum balance (only gravity and the joint act on it; a
/// shape's collider is a sensor), projected on the string at `mid`. rapier writes back only
/// the last substep's impulse, which misses the anchor's acceleration: the kinematic anchor
/// moves at its step's chord velocity, so the joint takes up each step's change of anchor
/// velocity in the first substep (measured on paper-h200: that impulse reads m g within
/// 0.002 N while the tension swings by m b w^2 = 1.96 N).
fn tension(p: &Params, from: &Obs, to: &Obs, mid: &Obs, dt_s: f64) -> f64 {
    let force: [f64; 2] = std::array::from_fn(|i| {
        let gravity = if i == 1 { -p.g } else { 0.0 };
        p.m * ((to.v_com[i] - from.v_com[i]) / dt_s - gravity)
    });
    // The joint pulls the body towards O1, along -u.
    -(force[0] * mid.along[0] + force[1] * mid.along[1])
}

/// The angle in (-pi, pi] congruent to `a`.
fn wrap(a: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    a - tau * (a / tau).round()
}

/// Runs the engine over the problem's grid.
pub fn simulate(
    problem: &Problem,
    config: &EngineConfig,
    out: &mut dyn Samples,
) -> Result<Cost, SolveError> {
    run(problem, config, Rates::Central, out)
}

/// Runs the engine over the problem's grid, reading the rates with `rates`. One step more
/// than the grid needs is taken, for the last sample's central difference.
pub(super) fn run(
    problem: &Problem,
    config: &EngineConfig,
    rates: Rates,
    out: &mut dyn Samples,
) -> Result<Cost, SolveError> {
    let p = problem.params;
    let grid = problem.grid;
    let dt = config.dt_s;
    let substep = dt / config.substeps as f64;
    let per_sample = (grid.sample_s / dt).round() as u64;
    let last_step = per_sample * grid.n_intervals as u64 + 1;
    let mut rig = build(problem, config);
    let x0 = problem.initial;
    // At t = 0 the velocities are the initial state's, set exactly: no lag to correct.
    let first = observe(&rig, p, 0.0, [x0[0], x0[1]]);
    let has_joint = config.string != StringModel::Multibody;
    let is_rope = config.string == StringModel::Rope;
    let mut record = |i: usize, obs: &Obs, rate: [f64; 2], force: f64| {
        out.push(&Sample {
            k: i,
            t: grid.time(i),
            state: [obs.angles[0], obs.angles[1], rate[0], rate[1]],
            tension: has_joint.then_some(force),
            energy_residual: None,
            drift: Some(obs.drift),
            slack: is_rope.then_some(obs.slack),
        });
    };
    let (mut before, mut at) = (first, first);
    for k in 1..=last_step {
        step(&mut rig, p, (k - 1) as f64 * dt, k as f64 * dt);
        let next = observe(&rig, p, k as f64 * dt, at.angles);
        if k == 2 {
            // At t = 0 no step has acted yet: the rope is not slack, and the force is read
            // over the second step, because in the first the kinematic anchor starts from
            // rest to its chord velocity (0.98 N off on paper-h200 over the first step, 5e-5 N
            // over the second).
            let t0 = Obs {
                slack: false,
                ..first
            };
            record(0, &t0, first.rates, self::tension(p, &at, &next, &at, dt));
        }
        // The step before this one ended on a sample (k - 1 > 0): finish that sample.
        if k >= 2 && (k - 1) % per_sample == 0 {
            let rate: [f64; 2] = std::array::from_fn(|j| match rates {
                Rates::Raw => at.rates[j],
                Rates::HalfStep => {
                    at.rates[j] + 0.5 * substep * (at.rates[j] - before.rates[j]) / dt
                }
                Rates::Central => (next.angles[j] - before.angles[j]) / (2.0 * dt),
            });
            // Over the two steps around the sample; the velocities are each centred half a
            // substep before their step's end, so this is the force at half a substep before
            // the sample, a lag of O(substep) against the string's own O(dt) error. The first
            // step is never part of an interval: over it the body's velocity goes from the
            // exact initial one to rapier's half-substep-centred one (4.0 N off on
            // slack-string), so a sample on step 1 takes the step after it.
            let force = if k == 2 {
                self::tension(p, &at, &next, &at, dt)
            } else {
                self::tension(p, &before, &next, &at, 2.0 * dt)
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
                    solver: SolverSpec::Engine(*config).id().to_string(),
                    t_s: grid.time(i),
                    message: format!(
                        "the engine's {} no longer finite: its bodies flew apart",
                        which.join(", ") + if which.len() == 1 { " is" } else { " are" }
                    ),
                });
            }
            record(i, &at, rate, force);
        }
        before = at;
        at = next;
    }
    Ok(Cost {
        wall_s: 0.0,
        steps: last_step,
        rhs_evals: None,
    })
}
