//! The verdict's classes: how a solver's max-abs error in one quantity, relative to the
//! reference's amplitude of that quantity, is judged. One definition, so that the verdict's
//! sentences, the index grid and the `[check]` results (which label a bound by the class of
//! the quantity it sits on) can never disagree about where "disagrees" begins.

use serde::Serialize;
use strum::IntoStaticStr;

/// Relative (to the response amplitude) max error below which a solver "agrees".
pub const AGREES: f64 = 1e-3;
/// Relative max error above which a solver "disagrees" (between: "approximates").
pub const DISAGREES: f64 = 5e-2;

/// The class of a relative max error.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, IntoStaticStr)]
#[serde(rename_all = "kebab-case")]
#[strum(serialize_all = "kebab-case")]
pub enum Class {
    Agrees,
    Approximates,
    Disagrees,
}

impl Class {
    /// The class of relative error `rel`. NaN (no amplitude to judge against) falls in
    /// `Disagrees`, so that the verdict never calls an unjudgeable quantity an agreement.
    pub fn of(rel: f64) -> Class {
        if rel < AGREES {
            Class::Agrees
        } else if rel < DISAGREES {
            Class::Approximates
        } else {
            Class::Disagrees
        }
    }

    /// `agrees`, `approximates` or `disagrees` (also the reports' CSS class).
    pub fn name(self) -> &'static str {
        self.into()
    }
}
