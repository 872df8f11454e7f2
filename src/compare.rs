//! Comparison of trajectories on the common grid: per quantity, the max-abs and RMS difference
//! of a solver's trajectory against the reference's.

use serde::Serialize;

use crate::solvers::Trajectory;

/// The four compared quantities, in state order and CSV column names.
pub const QUANTITIES: [&str; 4] = ["theta", "phi", "theta_dot", "phi_dot"];

/// Differences in one quantity (rad or rad/s).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Difference {
    pub max_abs: f64,
    pub rms: f64,
}

/// Differences in every quantity, in [`QUANTITIES`] order.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ErrorMetrics(pub [Difference; 4]);

impl Serialize for ErrorMetrics {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut map = s.serialize_map(Some(4))?;
        for (name, d) in QUANTITIES.iter().zip(&self.0) {
            map.serialize_entry(name, d)?;
        }
        map.end()
    }
}

/// max |quantity `q`| over a trajectory: the response amplitude that relative errors use.
pub fn amplitude(trajectory: &Trajectory, q: usize) -> f64 {
    trajectory
        .states
        .iter()
        .fold(0.0_f64, |m, x| m.max(x[q].abs()))
}

/// The larger of the theta and phi max-abs differences (rad): one number per comparison, as
/// convergence studies use it.
pub fn angle_error(metrics: &ErrorMetrics) -> f64 {
    metrics.0[0].max_abs.max(metrics.0[1].max_abs)
}

/// The differences of `other` against `reference`; both are on the same grid.
pub fn against(reference: &Trajectory, other: &Trajectory) -> ErrorMetrics {
    debug_assert_eq!(reference.t.len(), other.t.len());
    let n = reference.states.len() as f64;
    ErrorMetrics(std::array::from_fn(|q| {
        let (max_abs, sum2) = reference
            .states
            .iter()
            .zip(&other.states)
            .map(|(r, o)| (o[q] - r[q]).abs())
            .fold((0.0_f64, 0.0), |(m, s), d| (m.max(d), s + d * d));
        Difference {
            max_abs,
            rms: (sum2 / n).sqrt(),
        }
    }))
}
