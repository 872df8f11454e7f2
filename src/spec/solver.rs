//! The solver registry: every solver this build knows is one [`SolverId`], and what kind of
//! solver it is (which settings it takes, which string model and precision an engine id means,
//! which series variant) is stated once, in [`SolverId::kind`]. The textual ids, `Display`,
//! `FromStr`, serde and the list of all ids are derived from the enum, so adding a solver is
//! one variant here, one implementation module under `solvers/` and its arm in
//! `solvers::build` (the compiler points at that arm).
//!
//! The validated settings a scenario gives each solver ([`SolverSpec`]) live here too, so that
//! the scenario can build them without importing the solvers.

use serde::{Deserialize, Serialize};
use strum::{Display, EnumIter, EnumString, IntoEnumIterator, IntoStaticStr, VariantNames};

/// Every solver of this build, in the order they run and are reported (`reference` first).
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
#[serde(rename_all = "kebab-case")]
#[strum(serialize_all = "kebab-case")]
pub enum SolverId {
    /// DOP853 on the exact equations: the yardstick.
    Reference,
    /// Classical RK4 on the exact equations.
    Rk4,
    /// Classical RK4 on the paper's eqs. (13)-(14) as printed.
    PaperOde,
    /// Classical RK4 on (13)-(14) with the errata fixed and the cubics restored, e = h/l: the
    /// exact equations truncated at e^3 in the paper's bookkeeping.
    PaperOdeConsistent,
    /// rapier2d-f64 with a bilateral distance joint.
    RapierDistance,
    /// rapier2d-f64 with a one-sided rope joint.
    RapierRope,
    /// rapier2d-f64 with a reduced-coordinate multibody in the anchor's frame.
    RapierMultibody,
    /// rapier2d (f32) with a bilateral distance joint.
    RapierDistanceF32,
    /// rapier2d (f32) with a one-sided rope joint.
    RapierRopeF32,
    /// rapier2d (f32) with a reduced-coordinate multibody in the anchor's frame.
    RapierMultibodyF32,
    /// The paper's series, eqs. (22)-(23), as printed.
    SeriesPrinted,
    /// The paper's method done right: errata fixed, e = h/l.
    SeriesCorrected,
    /// A valid expansion in the forcing amplitudes, exact in eps and mu.
    SeriesSmallForcing,
}

/// What kind of solver an id is, and so which settings it takes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SolverKind {
    /// Adaptive, with [`Tolerances`] (`[solvers].reference`).
    Reference,
    /// A fixed-step integrator with `dt` (`[solvers].<id> = { dt }`).
    FixedStep,
    /// The physics engine with this string model and precision (`[solvers].rapier`).
    Engine {
        string: StringModel,
        precision: Precision,
    },
    /// A closed-form series (`[solvers].series`).
    Series(SeriesVariant),
}

impl SolverId {
    /// The registry: what each id is. The one place that knows it.
    pub fn kind(self) -> SolverKind {
        use SolverKind::{Engine, FixedStep, Series};
        use {Precision::*, SeriesVariant as V, StringModel::*};
        match self {
            SolverId::Reference => SolverKind::Reference,
            SolverId::Rk4 | SolverId::PaperOde | SolverId::PaperOdeConsistent => FixedStep,
            SolverId::RapierDistance => Engine {
                string: Distance,
                precision: F64,
            },
            SolverId::RapierRope => Engine {
                string: Rope,
                precision: F64,
            },
            SolverId::RapierMultibody => Engine {
                string: Multibody,
                precision: F64,
            },
            SolverId::RapierDistanceF32 => Engine {
                string: Distance,
                precision: F32,
            },
            SolverId::RapierRopeF32 => Engine {
                string: Rope,
                precision: F32,
            },
            SolverId::RapierMultibodyF32 => Engine {
                string: Multibody,
                precision: F32,
            },
            SolverId::SeriesPrinted => Series(V::Printed),
            SolverId::SeriesCorrected => Series(V::Corrected),
            SolverId::SeriesSmallForcing => Series(V::SmallForcing),
        }
    }

    /// Every id, in run order.
    pub fn all() -> impl Iterator<Item = SolverId> {
        SolverId::iter()
    }

    /// The textual id (`rapier-distance-f32`).
    pub fn as_str(self) -> &'static str {
        self.into()
    }

    /// Every id, comma-separated, for messages.
    pub fn list() -> String {
        SolverId::all()
            .map(SolverId::as_str)
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// The engine id of `string` at `precision`.
    pub fn engine(string: StringModel, precision: Precision) -> SolverId {
        Self::find(SolverKind::Engine { string, precision })
    }

    /// The id of the series `variant`.
    pub fn series(variant: SeriesVariant) -> SolverId {
        Self::find(SolverKind::Series(variant))
    }

    fn find(kind: SolverKind) -> SolverId {
        SolverId::all()
            .find(|id| id.kind() == kind)
            .expect("the registry has an id for every engine and series kind (a test checks it)")
    }
}

/// How the string is modelled in the engine.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Display, EnumIter, IntoStaticStr,
)]
#[serde(rename_all = "kebab-case")]
#[strum(serialize_all = "kebab-case")]
pub enum StringModel {
    /// A bilateral distance constraint |O1 O2| = l (a stiff acceleration-based motor).
    Distance,
    /// rapier's one-sided rope joint: |O1 O2| <= l, so the string can go slack.
    Rope,
    /// Reduced coordinates: fixed root, revolute, massless string link, revolute, body, in the
    /// anchor's frame.
    Multibody,
}

/// Which rapier build runs: `rapier2d-f64` or `rapier2d` (f32).
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Display, EnumIter, IntoStaticStr,
)]
#[serde(rename_all = "kebab-case")]
#[strum(serialize_all = "kebab-case")]
pub enum Precision {
    F64,
    F32,
}

/// Which analytic series.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Display, EnumIter, IntoStaticStr,
)]
#[serde(rename_all = "kebab-case")]
#[strum(serialize_all = "kebab-case")]
pub enum SeriesVariant {
    /// Eqs. (23) and (22) exactly as printed, e = l/h.
    Printed,
    /// The paper's method done right, e = h/l; accurate only where mu is small.
    Corrected,
    /// Exact in eps, mu and omega_n, expanded in the forcing to `order` 1, 2 or 3.
    SmallForcing,
}

impl SeriesVariant {
    /// The name used in ids (`series-<name>`) and in `initial.from`.
    pub fn name(self) -> &'static str {
        self.into()
    }
}

/// A series variant with its truncation order (which only `small-forcing` uses).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct SeriesSpec {
    pub variant: SeriesVariant,
    /// 1, 2 or 3: the order in the forcing amplitudes of `small-forcing`.
    pub order: u8,
}

/// Tolerances of an adaptive integrator (relative and absolute, per state component).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tolerances {
    pub rtol: f64,
    pub atol: f64,
}

/// A validated engine configuration.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct EngineConfig {
    /// Engine step, s; divides the sample interval.
    pub dt_s: f64,
    /// rapier's solver substeps per step (`num_solver_iterations`).
    pub substeps: usize,
    pub string: StringModel,
    pub precision: Precision,
}

/// The validated settings of one solver, as a scenario's `[solvers]` table chose them.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum SolverSpec {
    /// The reference's tolerances.
    Reference(Tolerances),
    /// A fixed-step integrator (`id.kind()` is [`SolverKind::FixedStep`]) with step `dt_s`, s.
    FixedStep { id: SolverId, dt_s: f64 },
    /// One engine formulation at one precision.
    Engine(EngineConfig),
    /// One series variant.
    Series(SeriesSpec),
}

impl SolverSpec {
    /// The solver's id, as used on the command line, in file names and in reports.
    pub fn id(&self) -> SolverId {
        match self {
            SolverSpec::Reference(_) => SolverId::Reference,
            SolverSpec::FixedStep { id, .. } => *id,
            SolverSpec::Engine(c) => SolverId::engine(c.string, c.precision),
            SolverSpec::Series(s) => SolverId::series(s.variant),
        }
    }

    /// The fixed step (s) of a fixed-step solver or the engine; `None` for the others.
    pub fn dt_s(&self) -> Option<f64> {
        match self {
            SolverSpec::FixedStep { dt_s, .. } => Some(*dt_s),
            SolverSpec::Engine(c) => Some(c.dt_s),
            SolverSpec::Reference(_) | SolverSpec::Series(_) => None,
        }
    }

    /// The same solver with step `dt_s` (s), for convergence studies; `None` when it has no
    /// fixed step.
    pub fn with_dt(&self, dt_s: f64) -> Option<SolverSpec> {
        match *self {
            SolverSpec::FixedStep { id, .. } => Some(SolverSpec::FixedStep { id, dt_s }),
            SolverSpec::Engine(c) => Some(SolverSpec::Engine(EngineConfig { dt_s, ..c })),
            SolverSpec::Reference(_) | SolverSpec::Series(_) => None,
        }
    }
}

/// How many dt levels a convergence study takes: dt, dt/2, ..., dt/2^(n-1). Three are the
/// fewest that give a self-convergence order; each level doubles the cost, so six at most.
pub const CONVERGENCE_LEVELS: std::ops::RangeInclusive<u32> = 3..=6;

/// The common output grid: samples at t_k = k `sample_s`, k = 0..=`n_intervals`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TimeGrid {
    /// Time between samples, s.
    pub sample_s: f64,
    /// Number of sample intervals; there are `n_intervals + 1` samples.
    pub n_intervals: usize,
}

impl TimeGrid {
    /// The sample times, s. Computed as k * sample so that no rounding error accumulates.
    pub fn times(&self) -> Vec<f64> {
        (0..=self.n_intervals)
            .map(|k| k as f64 * self.sample_s)
            .collect()
    }

    /// The time of sample `k`, s: k * sample, as in [`TimeGrid::times`].
    pub fn time(&self, k: usize) -> f64 {
        k as f64 * self.sample_s
    }

    /// The number of samples.
    pub fn n_samples(&self) -> usize {
        self.n_intervals + 1
    }

    /// The final time, s.
    pub fn duration_s(&self) -> f64 {
        self.n_intervals as f64 * self.sample_s
    }
}
