//! Engines against each other: every pair of engine solvers of a run that come from
//! *different* engines but model the string the *same* way (rapier-rope and box2d-rope,
//! rapier-multibody and mujoco-rk4, an f32 id against the other engine's), compared sample by
//! sample ([`EnginePair`]), and every engine solver's energy budget ([`EnergyBudget`]). Two
//! engines that agree with each other and not with the model point at physics the model leaves
//! out; one that stands apart from its partner points at its own defect. The report's verdict
//! on each pair is a pure function of these numbers (`render::report::engines`).
//!
//! To compare two engines their states must coexist: [`partnered`] names the engine solvers
//! that have a partner in the run, `execute` keeps only their states (32 B a sample each) and
//! [`Engines::measure`] computes the pairs after the runs, then drops them.

use serde::Serialize;

use super::metrics::{self, ErrorMetrics};
use super::{Compared, DiagnosticSummary, Finding};
use crate::model::{Params, State, diagnostics};
use crate::spec::{EngineModel, SolverId, StringModel};

/// Everything the report says about the engines of one run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Engines {
    /// Whether the anchor is fixed (a = b = 0): only then is the energy an invariant of the
    /// physics, so that an energy residual is an engine's energy error.
    pub anchor_fixed: bool,
    /// The oscillation energy scale E(0) - E_rest, J: the mechanical energy at t = 0 minus
    /// the potential energy of the body hanging at rest under O1(0) ([`energy_scale`]).
    pub energy_scale_j: f64,
    /// The run's duration, s.
    pub duration_s: f64,
    /// Whether the model's string tension stays positive along the reference: a rope never
    /// goes slack, so it is a rigid string and a rigid string's energy witnesses a rope's.
    pub reference_taut: bool,
    /// The first sample time at which the model's tension is negative (a real rope goes
    /// slack there), s.
    pub model_slack_s: Option<f64>,
    /// Every engine solver that ran, in registry order.
    pub solvers: Vec<EngineRun>,
    /// Every pair of engine solvers from different engines with the same string model, in
    /// registry order of (a, b), a before b.
    pub pairs: Vec<EnginePair>,
}

/// One engine solver's numbers, as the pairs' verdict reads them.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EngineRun {
    pub id: SolverId,
    pub model: EngineModel,
    /// Against the reference.
    pub error: ErrorMetrics,
    /// Its convergence study's finding, when the scenario asks for one.
    pub finding: Option<Finding>,
    /// `None` when the engine reports no energy residual (rapier's multibody works in the
    /// anchor's frame) or the energy scale is zero.
    pub energy: Option<EnergyBudget>,
    /// The fraction of samples at which its rope carried no force (`None` for a rigid string).
    pub slack_fraction: Option<f64>,
}

/// An engine's energy residual E(t) - E(0) - W(t) (W the anchor's work through the string, as
/// the engine estimates it), at the end and at its largest, absolute and over the oscillation
/// energy scale E(0) - E_rest. On a fixed anchor W = 0 and the residual is the energy error
/// itself; on a moving one it also holds the error of the work estimate, so the report cites
/// it only on fixed anchors.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct EnergyBudget {
    /// The residual at the last sample, J (negative: energy lost).
    pub final_j: f64,
    /// max |residual|, J.
    pub max_abs_j: f64,
    /// `final_j` over the energy scale (negative: lost).
    pub final_relative: f64,
    /// `max_abs_j` over the energy scale.
    pub max_relative: f64,
}

/// Two engine solvers of different engines with the same string model, sample by sample.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EnginePair {
    pub a: SolverId,
    pub b: SolverId,
    pub string: StringModel,
    /// max-abs and RMS of a - b per quantity; `relative` over the reference's amplitudes.
    pub difference: ErrorMetrics,
}

impl EnginePair {
    /// The pair (a, b) from their whole trajectories on the common grid; `amplitudes` are the
    /// reference's. Public so that a test can set two engines of one engine against each other
    /// as a stand-in, which [`partners`] never pairs.
    pub fn measure(
        a: SolverId,
        a_states: &[State],
        b: SolverId,
        b_states: &[State],
        amplitudes: &[f64; 4],
    ) -> EnginePair {
        let string = a
            .engine_model()
            .expect("pairs are of engine solvers")
            .string;
        EnginePair {
            a,
            b,
            string,
            difference: metrics::against(a_states, b_states, amplitudes),
        }
    }
}

impl Engines {
    /// The engine solver `id`, if it ran.
    pub fn find(&self, id: SolverId) -> Option<&EngineRun> {
        self.solvers.iter().find(|r| r.id == id)
    }

    /// The engines' numbers of a run on `params` from `initial`: every engine solver of
    /// `compared`, and every pair of partners among those whose states are `kept`.
    pub fn measure(
        params: &Params,
        initial: &State,
        duration_s: f64,
        reference: &DiagnosticSummary,
        amplitudes: &[f64; 4],
        compared: &[Compared],
        kept: &[(SolverId, Vec<State>)],
    ) -> Engines {
        let scale = energy_scale(params, initial);
        let solvers = compared
            .iter()
            .filter_map(|c| {
                let id = c.run.id();
                Some(EngineRun {
                    id,
                    model: id.engine_model()?,
                    error: c.error,
                    finding: c.convergence.as_ref().map(|s| s.finding),
                    energy: EnergyBudget::of(&c.run.diagnostics, scale),
                    slack_fraction: c.run.diagnostics.slack_fraction,
                })
            })
            .collect();
        let mut pairs = Vec::new();
        for (i, (a, xa)) in kept.iter().enumerate() {
            for (b, xb) in &kept[i + 1..] {
                if partners(*a, *b) {
                    pairs.push(EnginePair::measure(*a, xa, *b, xb, amplitudes));
                }
            }
        }
        Engines {
            anchor_fixed: params.a == 0.0 && params.b == 0.0,
            energy_scale_j: scale,
            duration_s,
            reference_taut: reference.min_tension_n.is_some_and(|t| t > 0.0),
            model_slack_s: reference.first_slack_s,
            solvers,
            pairs,
        }
    }
}

impl EnergyBudget {
    /// The budget of a solver's diagnostics over the energy scale `scale_j` (J); `None` when
    /// it reports no residual or the scale is not positive (a body started at rest on a fixed
    /// anchor has no oscillation energy to lose a fraction of).
    pub fn of(d: &DiagnosticSummary, scale_j: f64) -> Option<EnergyBudget> {
        let (final_j, max_abs_j) = (d.final_energy_residual_j?, d.max_abs_energy_residual_j?);
        (scale_j > 0.0).then(|| EnergyBudget {
            final_j,
            max_abs_j,
            final_relative: final_j / scale_j,
            max_relative: max_abs_j / scale_j,
        })
    }
}

/// Whether engine solvers `a` and `b` are partners: both engines, of different engines, with
/// the same string model (two ids of one engine share its defects, so they witness nothing
/// about each other).
pub fn partners(a: SolverId, b: SolverId) -> bool {
    match (a.engine_model(), b.engine_model()) {
        (Some(x), Some(y)) => x.engine != y.engine && x.string == y.string,
        _ => false,
    }
}

/// The ids among `ids` that have a partner among `ids`: the engine solvers whose states
/// `execute` keeps.
pub fn partnered(ids: &[SolverId]) -> Vec<SolverId> {
    ids.iter()
        .copied()
        .filter(|&a| ids.iter().any(|&b| partners(a, b)))
        .collect()
}

/// The oscillation energy scale E(0) - E_rest, J: the model's mechanical energy at the
/// initial state minus that of the body hanging straight down at rest under the anchor's
/// position O1(0), -m g (y_O1(0) + l + h) with y down. It is the energy the oscillation
/// holds above rest, so a residual over it is the fraction of that energy gained or lost.
pub fn energy_scale(p: &Params, initial: &State) -> f64 {
    let rest = -p.m * p.g * (p.anchor_position(0.0)[1] + p.l + p.h);
    diagnostics::energy(p, 0.0, initial) - rest
}
