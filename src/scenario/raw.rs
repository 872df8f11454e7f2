//! The scenario file exactly as written: serde structures that mirror the TOML, with unknown
//! keys rejected. Nothing here is checked beyond types; `validate` turns these into a
//! [`Scenario`](super::Scenario).

use std::collections::BTreeMap;

use serde::Deserialize;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawScenario {
    pub name: Option<String>,
    pub description: Option<String>,
    pub g: Option<f64>,
    pub string: RawString,
    pub body: RawBody,
    pub anchor: RawAnchor,
    pub initial: Option<RawInitial>,
    pub time: RawTime,
    pub solvers: Option<RawSolvers>,
    /// `[check.<solver>] <quantity> = bound`: CI regression bounds.
    pub check: Option<BTreeMap<String, BTreeMap<String, RawBound>>>,
}

/// A bound on one error metric, as written: a number (an upper limit on the max-abs error) or
/// a table `{ max, min, metric }`. Kept as a TOML value so that `checks` can say exactly what
/// is wrong with it.
pub type RawBound = toml::Value;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawString {
    pub length: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawBody {
    pub mass: Option<f64>,
    pub inertia: Option<f64>,
    pub com_distance: Option<f64>,
    pub shape: Option<RawShape>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawShape {
    pub kind: String,
    pub radius: Option<f64>,
    pub half_extents: Option<[f64; 2]>,
    pub points: Option<Vec<[f64; 2]>>,
    pub density: f64,
    pub attach: [f64; 2],
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawAnchor {
    pub a: f64,
    pub b: f64,
    pub omega: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawInitial {
    pub from: Option<String>,
    pub theta: Option<f64>,
    pub phi: Option<f64>,
    pub theta_dot: Option<f64>,
    pub phi_dot: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawTime {
    pub duration: f64,
    pub sample: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSolvers {
    pub reference: Option<RawTolerances>,
    pub rk4: Option<RawFixedStep>,
    #[serde(rename = "paper-ode")]
    pub paper_ode: Option<RawFixedStep>,
    pub rapier: Option<RawRapier>,
    pub series: Option<RawSeries>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSeries {
    pub variants: Option<Vec<String>>,
    pub order: Option<i64>,
    pub min_denominator: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawRapier {
    pub dt: f64,
    pub substeps: Option<i64>,
    pub strings: Option<Vec<String>>,
    pub precision: Option<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawTolerances {
    pub rtol: f64,
    pub atol: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawFixedStep {
    pub dt: f64,
}
