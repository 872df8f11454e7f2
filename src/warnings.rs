//! Warnings a user must see before trusting a comparison: closeness to a forced resonance or a
//! parametric tongue, a nearly degenerate inertia split, and a string that would go slack.
//! `explain` prints the model ones; `run` adds the trajectory ones; all go into summary.json.

use serde::Serialize;

use crate::model::{Groups, Params};
use crate::solvers::Trajectory;

/// A mode within this distance (in units of w) of an integer n is "near" the resonance
/// D_n = 0; the periodic response grows like 1/D_n there. 0.05 w is where a 1% forcing gives a
/// response about 20x its static value for a single mode.
pub const RESONANCE_WARN: f64 = 0.05;
/// With vertical forcing, 2 nu within this distance of an integer k is "near" a parametric
/// tongue, where the periodic orbit may be unstable (model.md: nu_slow = 0.4997 gives a
/// multiplier of modulus 1.032 at sigma = 0.02).
pub const TONGUE_WARN: f64 = 0.05;
/// Above this mu, det M = 1 - mu cos^2 can approach zero and the equations turn stiff.
pub const MU_WARN: f64 = 0.99;

/// One warning: a stable machine-readable code and a sentence with its numbers.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Warning {
    pub code: &'static str,
    pub message: String,
}

/// Warnings that follow from the parameters alone.
pub fn model_warnings(p: &Params, gr: &Groups) -> Vec<Warning> {
    let mut out = Vec::new();
    for (mode, nu) in [("slow", gr.nu_slow), ("fast", gr.nu_fast)] {
        for n in 1..=3 {
            let d = (nu - n as f64).abs();
            if d < RESONANCE_WARN {
                out.push(Warning {
                    code: "near-resonance",
                    message: format!(
                        "the {mode} mode nu = {nu:.5} w is {d:.2e} w from the forced resonance \
                         n = {n} (D{n} = {:.3e}); the periodic response is large and sensitive",
                        gr.resonance[n - 1]
                    ),
                });
            }
        }
        if p.b > 0.0 {
            for k in 1..=6 {
                let d = (2.0 * nu - k as f64).abs();
                if d < TONGUE_WARN {
                    out.push(Warning {
                        code: "parametric-tongue",
                        message: format!(
                            "2 nu = {:.5} for the {mode} mode is {d:.2e} from k = {k}: near a \
                             parametric tongue the periodic orbit may be unstable \
                             (sigma = {:.3e})",
                            2.0 * nu,
                            gr.sigma
                        ),
                    });
                }
            }
        }
    }
    if gr.mu > MU_WARN {
        out.push(Warning {
            code: "mu-near-one",
            message: format!(
                "mu = {:.6} is close to 1 (J/m = {:.3e} m^2 against h^2 = {:.3e} m^2): the \
                 mass matrix is nearly singular",
                gr.mu,
                p.gyration2(),
                p.h * p.h
            ),
        });
    }
    out
}

/// The first sample time at which the exact model's string tension is negative, if any.
pub fn first_slack_time(trajectory: &Trajectory) -> Option<f64> {
    let tension = trajectory.columns.iter().find(|c| c.name == "tension")?;
    tension
        .values
        .iter()
        .position(|&v| v < 0.0)
        .map(|k| trajectory.t[k])
}

/// The slack-string warning for one solver's trajectory.
pub fn slack_warning(solver: &str, trajectory: &Trajectory) -> Option<Warning> {
    first_slack_time(trajectory).map(|t| Warning {
        code: "string-slack",
        message: format!(
            "{solver}: the string tension first goes negative at t = {} s; a real string would \
             go slack there and the taut-string model no longer describes it",
            // Sample times are k * sample; rounding to the nanosecond drops the 1e-17 noise.
            (t * 1e9).round() / 1e9
        ),
    })
}
