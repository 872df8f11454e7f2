//! The claims file's vocabulary: the measures, trends, groups and tests a claim names, and the
//! validated [`ClaimsFile`] that [`read`](super::read::read) makes of a file.

use serde::{Deserialize, Serialize};
use strum::{Display, IntoStaticStr, VariantNames};

use crate::scenario::Scenario;
use crate::spec::{Quantity, SolverId};

/// The default tolerance of a `constant` trend: the values' spread over their largest
/// magnitude.
pub const DEFAULT_TOLERANCE: f64 = 0.1;

/// What is measured of a world's run.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Display, IntoStaticStr, VariantNames,
)]
#[serde(rename_all = "kebab-case")]
#[strum(serialize_all = "kebab-case")]
pub enum MeasureKind {
    /// max |x| over the run.
    Amplitude,
    /// The number of oscillations: zero crossings of x minus its mean over the run, halved.
    Waves,
    /// max |x - x_against| / max |x_against|: the relative max-abs difference from another
    /// world.
    Error,
    /// The largest Floquet multiplier modulus of the world's own equations' periodic orbit.
    Floquet,
    /// A dimensionless group of the scenario (the same in every world).
    Group,
}

/// A trend over the scenarios, in the claims file's order.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Display, IntoStaticStr, VariantNames,
)]
#[serde(rename_all = "kebab-case")]
#[strum(serialize_all = "kebab-case")]
pub enum Trend {
    /// Every value larger than the one before.
    Increasing,
    /// Every value smaller than the one before.
    Decreasing,
    /// (max - min) <= tolerance x max |value|.
    Constant,
}

/// The groups a `group` measure can name (`solidpend explain` prints them).
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Display, IntoStaticStr, VariantNames,
)]
#[serde(rename_all = "snake_case")]
#[strum(serialize_all = "snake_case")]
pub enum GroupName {
    /// h / l.
    Eps,
    /// a / h.
    Delta,
    /// b / h.
    Sigma,
    /// h^2 / (h^2 + J/m).
    Mu,
    /// l^2 / (h^2 + J/m).
    Gamma,
    /// sqrt(g / (l w^2)).
    OmegaN,
    /// sqrt(g h / ((h^2 + J/m) w^2)).
    BigOmega,
}

impl GroupName {
    /// Its value in `g`.
    pub fn of(self, g: &crate::model::Groups) -> f64 {
        match self {
            GroupName::Eps => g.eps,
            GroupName::Delta => g.delta,
            GroupName::Sigma => g.sigma,
            GroupName::Mu => g.mu,
            GroupName::Gamma => g.gamma,
            GroupName::OmegaN => g.omega_n(),
            GroupName::BigOmega => g.big_omega(),
        }
    }
}

/// What a claim measures.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(tag = "measure", rename_all = "kebab-case")]
pub enum Measure {
    Amplitude {
        quantity: Quantity,
    },
    Waves {
        quantity: Quantity,
    },
    Error {
        quantity: Quantity,
        against: SolverId,
    },
    Floquet,
    Group {
        group: GroupName,
    },
}

/// How a claim's values are judged.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Test {
    Trend { trend: Trend, tolerance: f64 },
    Bound { min: Option<f64>, max: Option<f64> },
}

/// One checked statement of the paper.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Claim {
    pub id: String,
    /// The paper's words.
    pub text: String,
    /// Where the paper says it.
    pub section: Option<String>,
    pub measure: Measure,
    pub test: Test,
}

/// A statement of the paper that is not checked, and why.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Unchecked {
    pub text: String,
    pub section: Option<String>,
    pub why: String,
}

/// A validated claims file with its scenarios loaded.
#[derive(Clone, Debug)]
pub struct ClaimsFile {
    pub name: String,
    /// The file as given.
    pub file: String,
    pub source: String,
    pub description: Option<String>,
    /// The scenarios in the file's order (the order trends are judged in), each with the path
    /// the file gives.
    pub scenarios: Vec<(String, Scenario)>,
    pub worlds: Vec<SolverId>,
    pub claims: Vec<Claim>,
    pub unchecked: Vec<Unchecked>,
}
