//! What is compared and how it is bounded: the four [`Quantity`]s of a trajectory, the error
//! [`Metric`]s, and a validated `[check]` [`Bound`].

use serde::{Deserialize, Serialize};
use strum::{Display, EnumIter, EnumString, IntoStaticStr, VariantNames};

use super::SolverId;

/// A compared quantity, in state order: the index into a [`crate::model::State`].
#[derive(
    Clone,
    Copy,
    Debug,
    PartialEq,
    Eq,
    PartialOrd,
    Ord,
    Hash,
    Serialize,
    Deserialize,
    Display,
    EnumString,
    EnumIter,
    IntoStaticStr,
    VariantNames,
)]
#[serde(rename_all = "snake_case")]
#[strum(serialize_all = "snake_case")]
pub enum Quantity {
    /// The string angle from the downward vertical, rad.
    Theta,
    /// The body angle (line O2 -> C) from the downward vertical, rad.
    Phi,
    /// d theta / dt, rad/s.
    ThetaDot,
    /// d phi / dt, rad/s.
    PhiDot,
}

impl Quantity {
    /// All four, in state order.
    pub const ALL: [Quantity; 4] = [
        Quantity::Theta,
        Quantity::Phi,
        Quantity::ThetaDot,
        Quantity::PhiDot,
    ];
    /// The two angles.
    pub const ANGLES: [Quantity; 2] = [Quantity::Theta, Quantity::Phi];

    /// The index of this quantity in a state `[theta, phi, theta_dot, phi_dot]`.
    pub fn index(self) -> usize {
        self as usize
    }

    /// The CSV column and JSON name.
    pub fn name(self) -> &'static str {
        self.into()
    }

    /// The unit of the quantity and of its errors.
    pub fn unit(self) -> &'static str {
        match self {
            Quantity::Theta | Quantity::Phi => "rad",
            Quantity::ThetaDot | Quantity::PhiDot => "rad/s",
        }
    }
}

/// Which error metric a bound limits.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Display, EnumIter, IntoStaticStr,
)]
#[serde(rename_all = "kebab-case")]
#[strum(serialize_all = "kebab-case")]
pub enum Metric {
    /// max |solver - reference| (rad or rad/s).
    MaxAbs,
    /// RMS of solver - reference over the samples (rad or rad/s).
    Rms,
    /// max-abs divided by the reference's max |quantity| (its amplitude); dimensionless.
    Relative,
}

impl Metric {
    pub fn name(self) -> &'static str {
        self.into()
    }
}

/// One validated `[check]` bound: `min <= metric(solver, quantity) <= max`, at least one of
/// the two given. An upper bound guards an agreement; a lower bound (alone, or with a ceiling
/// in a band) pins a known disagreement, so that a change that hides it is caught too. Which
/// of the two a bound guards is decided by the verdict's class of the measured quantity
/// (`analysis::checks`), not by its shape.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Bound {
    pub solver: SolverId,
    pub quantity: Quantity,
    pub metric: Metric,
    /// Upper limit, if any, in the metric's unit.
    pub max: Option<f64>,
    /// Lower limit, if any, in the metric's unit.
    pub min: Option<f64>,
}

impl Bound {
    /// "<= max", ">= min" or "[min, max]", as text.
    pub fn text(&self) -> String {
        match (self.min, self.max) {
            (Some(lo), Some(hi)) => format!("[{lo:e}, {hi:e}]"),
            (None, Some(hi)) => format!("<= {hi:e}"),
            (Some(lo), None) => format!(">= {lo:e}"),
            (None, None) => "none".into(),
        }
    }

    /// Whether only a lower limit is set: the bound documents a known disagreement. What its
    /// shape says when there is no measurement to classify (the solver did not run).
    pub fn pins_a_disagreement(&self) -> bool {
        self.min.is_some() && self.max.is_none()
    }
}
