//! Warnings a user must see before trusting a comparison: closeness to a forced resonance or a
//! parametric tongue, a nearly degenerate inertia split, a string that would go slack, and a
//! series used outside its domain (amplitude, mu, the paper's eq. 25).
//! `explain` prints the model ones; `run` adds the trajectory ones; all go into summary.json.

use serde::Serialize;

use super::DiagnosticSummary;
use crate::model::{Groups, Params};
use crate::scenario::Scenario;
use crate::spec::{SeriesSpec, SeriesVariant, SolverId, SolverSpec, StringModel};

/// A mode within this distance (in units of w) of an integer n is "near" the resonance
/// D_n = 0; the periodic response grows like 1/D_n there. 0.05 w is where a 1% forcing gives a
/// response about 20x its static value for a single mode.
pub const RESONANCE_WARN: f64 = 0.05;
/// With vertical forcing, 2 nu within this distance of an integer k is "near" a parametric
/// tongue, where the periodic orbit may be unstable (docs/model.md: nu_slow = 0.4997 gives a
/// multiplier of modulus 1.032 at sigma = 0.02).
pub const TONGUE_WARN: f64 = 0.05;
/// Above this mu, det M = 1 - mu cos^2 can approach zero and the equations turn stiff.
pub const MU_WARN: f64 = 0.99;
/// The small-forcing expansion is measured accurate (1e-8 relative at order 3) for responses
/// below about 0.05 rad (`docs/series.md`).
pub const SMALL_FORCING_AMPLITUDE: f64 = 0.05;
/// The corrected series is the small-mu expansion of the valid solution; above this mu its
/// leading-order error is no longer small.
pub const CORRECTED_MU: f64 = 0.1;

/// One warning: a stable machine-readable code and a sentence with its numbers.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Warning {
    pub code: &'static str,
    pub message: String,
}

/// Every warning that follows from the scenario itself: the model's and its series'.
pub fn scenario_warnings(sc: &Scenario) -> Vec<Warning> {
    let mut out = model_warnings(&sc.params, &sc.groups, sc.time.duration_s());
    out.extend(series_warnings(&sc.params, &sc.groups, &sc.series_specs()));
    out
}

/// The paper's claimed domain, eq. (25): gamma -> 0, omega_n -> inf, Omega -> 0, delta -> 0,
/// sigma -> 0, eps -> inf, read as these bounds (each a condition and its text).
fn eq25_failures(gr: &Groups) -> Vec<String> {
    let checks = [
        (gr.eps >= 10.0, format!("eps = {:.3} (wants >= 10)", gr.eps)),
        (
            gr.gamma <= 0.01,
            format!("gamma = {:.3e} (wants <= 0.01)", gr.gamma),
        ),
        (
            gr.omega_n() >= 3.0,
            format!("omega_n = {:.3} (wants >= 3)", gr.omega_n()),
        ),
        (
            gr.big_omega() <= 1.0,
            format!("Omega = {:.3} (wants <= 1)", gr.big_omega()),
        ),
        (
            gr.delta <= 0.05,
            format!("delta = {:.3e} (wants <= 0.05)", gr.delta),
        ),
        (
            gr.sigma <= 0.05,
            format!("sigma = {:.3e} (wants <= 0.05)", gr.sigma),
        ),
    ];
    checks
        .into_iter()
        .filter(|(ok, _)| !ok)
        .map(|(_, s)| s)
        .collect()
}

/// Warnings about the series this scenario uses, as solvers or as its initial state.
pub fn series_warnings(p: &Params, gr: &Groups, specs: &[SeriesSpec]) -> Vec<Warning> {
    let mut out = Vec::new();
    for spec in specs {
        let v = spec.variant;
        match v {
            SeriesVariant::SmallForcing => {
                let amplitude = crate::series::harmonics(*spec, p, gr).amplitude_bound();
                if amplitude > SMALL_FORCING_AMPLITUDE {
                    out.push(Warning {
                        code: "series-amplitude",
                        message: format!(
                            "series-small-forcing: the response amplitude is up to {amplitude:.3} \
                             rad, above the {SMALL_FORCING_AMPLITUDE} rad where the expansion is \
                             accurate"
                        ),
                    });
                }
            }
            SeriesVariant::Corrected => {
                if gr.mu > CORRECTED_MU {
                    out.push(Warning {
                        code: "series-mu",
                        message: format!(
                            "series-corrected: mu = {:.3} is not small (> {CORRECTED_MU}); the \
                             corrected series is the small-mu expansion and is right at leading \
                             order only",
                            gr.mu
                        ),
                    });
                }
            }
            SeriesVariant::Printed => {}
        }
        if matches!(v, SeriesVariant::Printed | SeriesVariant::Corrected) {
            let failures = eq25_failures(gr);
            if !failures.is_empty() {
                out.push(Warning {
                    code: "series-domain",
                    message: format!(
                        "series-{v}: outside the paper's claimed domain, eq. (25): {}",
                        failures.join(", ")
                    ),
                });
            }
        }
    }
    out
}

/// Warnings that follow from the parameters and the run's length (s) alone.
pub fn model_warnings(p: &Params, gr: &Groups, duration_s: f64) -> Vec<Warning> {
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
    let run_tau = p.omega * duration_s;
    let slow_period_tau = std::f64::consts::TAU / gr.nu_slow;
    if run_tau < slow_period_tau {
        out.push(Warning {
            code: "run-shorter-than-slow-period",
            message: format!(
                "the run lasts {run_tau:.1} in tau, shorter than one period of the slow mode \
                 ({slow_period_tau:.1}): a comparison over it does not see a whole slow oscillation"
            ),
        });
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

/// Below this fraction of m g the model's tension is small enough for the rope's early
/// release at more than one substep to matter (`docs/engine.md`: on slack-string.toml at 4
/// substeps the rope lets go 11 ms early, as its tension falls through 2 N of 25).
pub const ROPE_LOW_TENSION: f64 = 0.5;

/// A rope run with more than one substep where the model's tension comes near zero: its
/// release there is early (a kinematic anchor's velocity changes only in a step's first
/// substep), so say so before anyone reads its slack times.
pub fn rope_substeps_warning(
    spec: &SolverSpec,
    min_tension_n: Option<f64>,
    p: &Params,
) -> Option<Warning> {
    let SolverSpec::Engine(c) = spec else {
        return None;
    };
    let low = min_tension_n? < ROPE_LOW_TENSION * p.m * p.g;
    (c.string == StringModel::Rope && c.substeps > 1 && low).then(|| Warning {
        code: "rope-substeps",
        message: format!(
            "{}: with {} substeps a kinematic anchor's velocity changes only in each step's \
             first substep, so where the string's tension is small (here down to {:.3} N, \
             m g = {:.3} N) the rope lets go early (measured 11 ms early on slack-string.toml at \
             4 substeps); time a slackening with substeps = 1",
            spec.id(),
            c.substeps,
            min_tension_n.unwrap_or(f64::NAN),
            p.m * p.g
        ),
    })
}

/// The slack-string warning for one solver's trajectory.
pub fn slack_warning(solver: SolverId, d: &DiagnosticSummary) -> Option<Warning> {
    d.first_slack_s.map(|t| Warning {
        code: "string-slack",
        message: format!(
            "{solver}: the string tension first goes negative at t = {} s; a real string would \
             go slack there and the taut-string model no longer describes it",
            // Sample times are k * sample; rounding to the nanosecond drops the 1e-17 noise.
            (t * 1e9).round() / 1e9
        ),
    })
}
