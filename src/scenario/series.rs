//! Validation of `[solvers].series` and the series' guards: a variant that divides by a
//! denominator within `min_denominator` of zero is refused, naming the denominator, its value
//! and the threshold, whether it is run as a solver or used as the initial state.

use super::Initial;
use super::raw::RawSeries;
use super::rules::Check;
use crate::error::InputError;
use crate::model::Groups;
use crate::spec::{SeriesSpec, SeriesVariant};

/// The default guard: a denominator smaller than this in magnitude amplifies the forcing more
/// than a thousandfold, far outside any expansion's reach.
pub const DEFAULT_MIN_DENOMINATOR: f64 = 1e-3;
/// The default small-forcing order.
pub const DEFAULT_ORDER: i64 = 3;

/// The validated `[solvers].series` table (defaults when absent).
pub(super) struct SeriesConfig {
    /// The variants to run as solvers, in the order given.
    pub specs: Vec<SeriesSpec>,
    pub order: u8,
    pub min_denominator: f64,
}

pub(super) fn config(c: &Check, raw: Option<&RawSeries>) -> Result<SeriesConfig, InputError> {
    let order = raw.and_then(|r| r.order).unwrap_or(DEFAULT_ORDER);
    if !(1..=3).contains(&order) {
        return Err(c.invalid("solvers.series.order", order, "must be 1, 2 or 3"));
    }
    let order = order as u8;
    let min_denominator = match raw.and_then(|r| r.min_denominator) {
        Some(v) => c.positive("solvers.series.min_denominator", v)?,
        None => DEFAULT_MIN_DENOMINATOR,
    };
    let mut specs = Vec::new();
    if let Some(raw) = raw {
        let variants = raw.variants.clone().unwrap_or_else(|| {
            vec![
                SeriesVariant::Printed,
                SeriesVariant::Corrected,
                SeriesVariant::SmallForcing,
            ]
        });
        c.distinct("solvers.series.variants", &variants)?;
        specs = variants
            .into_iter()
            .map(|variant| SeriesSpec { variant, order })
            .collect();
    }
    Ok(SeriesConfig {
        specs,
        order,
        min_denominator,
    })
}

/// A used series variant that does not exist at these parameters.
pub(super) struct Refusal {
    /// Where it is used: `solvers.series.variants[i]` or `initial.from`.
    pub key: String,
    pub spec: SeriesSpec,
    /// The denominator, its value and the threshold.
    pub rule: String,
}

/// Every used variant whose denominators come within `min_denominator` of zero, in the order
/// used (the solvers first, then the initial state).
pub(super) fn guard(gr: &Groups, config: &SeriesConfig, initial: &Initial) -> Vec<Refusal> {
    let mut used: Vec<(String, SeriesSpec)> = config
        .specs
        .iter()
        .enumerate()
        .map(|(i, v)| (format!("solvers.series.variants[{i}]"), *v))
        .collect();
    if let Initial::Series { series } = initial {
        used.push(("initial.from".into(), *series));
    }
    used.into_iter()
        .filter_map(|(key, spec)| {
            crate::series::denominators(spec, gr)
                .into_iter()
                .find(|(_, value)| value.abs() < config.min_denominator)
                .map(|(name, value)| Refusal {
                    key,
                    spec,
                    rule: format!(
                        "this series divides by {name} = {value:.3e}, within \
                         solvers.series.min_denominator = {:e} of zero: it does not exist here",
                        config.min_denominator
                    ),
                })
        })
        .collect()
}

impl Refusal {
    /// The refusal as the error a scenario file gets.
    pub fn error(&self, c: &Check) -> InputError {
        c.invalid(&self.key, format!("\"{}\"", self.spec.variant), &self.rule)
    }
}
