//! summary.json: the scenario's inputs, derived groups, initial state (with the periodic
//! orbit's Floquet multipliers), warnings, and per solver its cost and its max-abs and RMS
//! difference against the reference.

use serde::Serialize;

use crate::model::{Groups, State};
use crate::periodic::PeriodicOrbit;
use crate::run::{Outcome, SolverSummary};
use crate::scenario::Scenario;
use crate::warnings::Warning;

#[derive(Serialize)]
struct Summary<'a> {
    solidpend_version: &'static str,
    scenario: &'a Scenario,
    groups: GroupsOut,
    initial: InitialOut<'a>,
    warnings: &'a [Warning],
    solvers: Vec<SolverSummary<'a>>,
}

#[derive(Serialize)]
struct GroupsOut {
    #[serde(flatten)]
    groups: Groups,
    omega_n: f64,
    big_omega: f64,
}

#[derive(Serialize)]
struct InitialOut<'a> {
    /// [theta, phi, theta_dot, phi_dot] at t = 0, rad and rad/s.
    state: State,
    periodic_orbit: Option<&'a PeriodicOrbit>,
}

/// The JSON bytes of `outcome`'s summary.
pub fn render(outcome: &Outcome) -> Vec<u8> {
    let prepared = &outcome.prepared;
    let groups = prepared.scenario.groups;
    let summary = Summary {
        solidpend_version: env!("CARGO_PKG_VERSION"),
        scenario: &prepared.scenario,
        groups: GroupsOut {
            omega_n: groups.omega_n(),
            big_omega: groups.big_omega(),
            groups,
        },
        initial: InitialOut {
            state: prepared.initial,
            periodic_orbit: prepared.orbit.as_ref(),
        },
        warnings: &outcome.warnings,
        solvers: outcome.solver_summaries(),
    };
    let mut bytes = serde_json::to_vec_pretty(&summary).expect("the summary serializes");
    bytes.push(b'\n');
    bytes
}
