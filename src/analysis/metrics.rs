//! Comparison of trajectories on the common grid: per quantity, the max-abs, RMS and relative
//! difference of a solver's trajectory against the reference's, computed once here and only
//! read downstream.

use serde::Serialize;

use crate::model::State;
use crate::spec::{Metric, Quantity};

/// Differences in one quantity (rad or rad/s; `relative` is dimensionless).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct QuantityError {
    /// max |solver - reference|.
    pub max_abs: f64,
    /// RMS of solver - reference over the samples.
    pub rms: f64,
    /// `max_abs` over the reference's amplitude max |quantity| (NaN when the reference is
    /// identically zero and the solver is too).
    pub relative: f64,
}

impl QuantityError {
    /// The value of `metric`.
    pub fn get(&self, metric: Metric) -> f64 {
        match metric {
            Metric::MaxAbs => self.max_abs,
            Metric::Rms => self.rms,
            Metric::Relative => self.relative,
        }
    }
}

/// Differences in every quantity, indexed by [`Quantity`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ErrorMetrics(pub [QuantityError; 4]);

impl ErrorMetrics {
    pub fn get(&self, q: Quantity) -> &QuantityError {
        &self.0[q.index()]
    }

    /// The larger of the theta and phi max-abs differences (rad): one number per comparison,
    /// as convergence studies use it.
    pub fn angle_error(&self) -> f64 {
        Quantity::ANGLES
            .iter()
            .map(|&q| self.get(q).max_abs)
            .fold(0.0, f64::max)
    }
}

impl Serialize for ErrorMetrics {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut map = s.serialize_map(Some(4))?;
        for q in Quantity::ALL {
            map.serialize_entry(q.name(), self.get(q))?;
        }
        map.end()
    }
}

/// Differences from a comparand, accumulated one sample at a time per quantity: the same
/// numbers [`against`] gives for the whole trajectories.
#[derive(Clone, Copy, Debug, Default)]
pub struct Accumulated {
    max_abs: [f64; 4],
    sum2: [f64; 4],
}

impl Accumulated {
    /// Adds one sample: the solver's state `x` and the comparand's `y`.
    pub fn add(&mut self, x: &State, y: &State) {
        for q in 0..4 {
            let d = (x[q] - y[q]).abs();
            self.max_abs[q] = self.max_abs[q].max(d);
            self.sum2[q] += d * d;
        }
    }

    /// The metrics over `n` samples, relative to the comparand's `amplitudes`.
    pub fn metrics(&self, n: usize, amplitudes: &[f64; 4]) -> ErrorMetrics {
        ErrorMetrics(std::array::from_fn(|q| QuantityError {
            max_abs: self.max_abs[q],
            rms: (self.sum2[q] / n as f64).sqrt(),
            relative: self.max_abs[q] / amplitudes[q],
        }))
    }
}

/// max |quantity| over whole `states`, per quantity (the analysis folds the same per sample;
/// tests compare the two): the response amplitudes relative errors use.
pub fn amplitudes(states: &[State]) -> [f64; 4] {
    states.iter().fold([0.0; 4], |mut m, x| {
        for (a, v) in m.iter_mut().zip(x) {
            *a = a.max(v.abs());
        }
        m
    })
}

/// The differences of `other` against `reference`, both whole on the same grid; `amplitudes`
/// are the reference's. The analysis accumulates the same per sample ([`Accumulated`]); tests
/// compare the two.
pub fn against(reference: &[State], other: &[State], amplitudes: &[f64; 4]) -> ErrorMetrics {
    debug_assert_eq!(reference.len(), other.len());
    let n = reference.len() as f64;
    ErrorMetrics(std::array::from_fn(|q| {
        let (max_abs, sum2) = reference
            .iter()
            .zip(other)
            .map(|(r, o)| (o[q] - r[q]).abs())
            .fold((0.0_f64, 0.0), |(m, s), d| (m.max(d), s + d * d));
        QuantityError {
            max_abs,
            rms: (sum2 / n).sqrt(),
            relative: max_abs / amplitudes[q],
        }
    }))
}
