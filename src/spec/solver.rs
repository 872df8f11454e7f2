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
    /// Box2D v3 with a rigid distance joint.
    #[strum(serialize = "box2d-distance")]
    #[serde(rename = "box2d-distance")]
    Box2dDistance,
    /// Box2D v3 with a rope: a distance joint limited to [min, l], its spring on at 0 Hz.
    #[strum(serialize = "box2d-rope")]
    #[serde(rename = "box2d-rope")]
    Box2dRope,
    /// MuJoCo in generalized coordinates, its RK4 integrator (cargo feature `mujoco`).
    MujocoRk4,
    /// MuJoCo in generalized coordinates, its semi-implicit Euler integrator (feature `mujoco`).
    MujocoEuler,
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
    /// A physics engine with this string model, precision and integrator
    /// (`[solvers].rapier`, `.box2d`, `.mujoco`).
    Engine(EngineModel),
    /// A closed-form series (`[solvers].series`).
    Series(SeriesVariant),
}

/// One engine formulation: which engine, how it models the string, in which precision, with
/// which integrator.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct EngineModel {
    pub engine: EngineName,
    pub string: StringModel,
    pub precision: Precision,
    pub integrator: Integrator,
}

impl SolverId {
    /// The registry: what each id is. The one place that knows it.
    pub fn kind(self) -> SolverKind {
        use SolverKind::{FixedStep, Series};
        use {EngineName::*, Integrator::*, Precision::*, SeriesVariant as V, StringModel::*};
        let engine = |engine, string, precision, integrator| {
            SolverKind::Engine(EngineModel {
                engine,
                string,
                precision,
                integrator,
            })
        };
        match self {
            SolverId::Reference => SolverKind::Reference,
            SolverId::Rk4 | SolverId::PaperOde | SolverId::PaperOdeConsistent => FixedStep,
            SolverId::RapierDistance => engine(Rapier, Distance, F64, Euler),
            SolverId::RapierRope => engine(Rapier, Rope, F64, Euler),
            SolverId::RapierMultibody => engine(Rapier, Multibody, F64, Euler),
            SolverId::RapierDistanceF32 => engine(Rapier, Distance, F32, Euler),
            SolverId::RapierRopeF32 => engine(Rapier, Rope, F32, Euler),
            SolverId::RapierMultibodyF32 => engine(Rapier, Multibody, F32, Euler),
            // Box2D's `double-precision` makes only world positions f64: an f32-class engine.
            SolverId::Box2dDistance => engine(Box2d, Distance, F32, Euler),
            SolverId::Box2dRope => engine(Box2d, Rope, F32, Euler),
            SolverId::MujocoRk4 => engine(Mujoco, Multibody, F64, Rk4),
            SolverId::MujocoEuler => engine(Mujoco, Multibody, F64, Euler),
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

    /// The id of an engine formulation, if the registry has one.
    pub fn engine(model: EngineModel) -> Option<SolverId> {
        SolverId::all().find(|id| id.kind() == SolverKind::Engine(model))
    }

    /// The engine formulation of an engine id.
    pub fn engine_model(self) -> Option<EngineModel> {
        match self.kind() {
            SolverKind::Engine(m) => Some(m),
            _ => None,
        }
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

/// Which physics engine.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Display, EnumIter, IntoStaticStr,
)]
#[serde(rename_all = "kebab-case")]
#[strum(serialize_all = "kebab-case")]
pub enum EngineName {
    /// rapier2d 0.36 (pure Rust), f64 or f32.
    Rapier,
    /// Box2D v3.2 (C, through `boxdd`).
    #[strum(serialize = "box2d")]
    #[serde(rename = "box2d")]
    Box2d,
    /// MuJoCo 3.17 (C, through `mujoco-rs`; cargo feature `mujoco`).
    Mujoco,
}

impl EngineName {
    /// The engine's name as its users know it, for reports.
    pub fn title(self) -> &'static str {
        match self {
            EngineName::Rapier => "rapier2d 0.36",
            EngineName::Box2d => "Box2D 3.2",
            EngineName::Mujoco => "MuJoCo 3.17",
        }
    }

    /// The solver kind an id of this engine is, for the solvers table.
    pub fn kind(self) -> &'static str {
        match self {
            EngineName::Rapier => "rapier2d engine",
            EngineName::Box2d => "Box2D v3 engine",
            EngineName::Mujoco => "MuJoCo engine",
        }
    }
}

/// How an engine integrates.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Display, EnumIter, IntoStaticStr,
)]
#[serde(rename_all = "kebab-case")]
#[strum(serialize_all = "kebab-case")]
pub enum Integrator {
    /// Semi-implicit (symplectic) Euler: velocity first, then position with the new velocity;
    /// rapier and Box2D do it once per substep.
    Euler,
    /// The classical fourth-order Runge-Kutta (MuJoCo's `RK4`).
    Rk4,
}

/// How the string is modelled in the engine.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Display, EnumIter, IntoStaticStr,
)]
#[serde(rename_all = "kebab-case")]
#[strum(serialize_all = "kebab-case")]
pub enum StringModel {
    /// A bilateral distance constraint |O1 O2| = l (rapier: a stiff acceleration-based motor;
    /// Box2D: a rigid distance joint).
    Distance,
    /// A one-sided rope: |O1 O2| <= l, so the string can go slack.
    Rope,
    /// Reduced coordinates: the string a hinge, rigid by construction (rapier: fixed root,
    /// revolute, massless link, revolute, body, in the anchor's frame; MuJoCo: hinges on one
    /// body with the anchor's slides prescribed).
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
    /// The engine's solver substeps per step (rapier's `num_solver_iterations`, Box2D's
    /// `subStepCount`; 1 for MuJoCo, which has none).
    pub substeps: usize,
    pub engine: EngineName,
    pub string: StringModel,
    pub precision: Precision,
    pub integrator: Integrator,
}

impl EngineConfig {
    /// The formulation this configuration runs.
    pub fn model(&self) -> EngineModel {
        EngineModel {
            engine: self.engine,
            string: self.string,
            precision: self.precision,
            integrator: self.integrator,
        }
    }

    /// rapier's formulation `string` in `precision` at step `dt_s` with `substeps`.
    pub fn rapier(
        string: StringModel,
        precision: Precision,
        dt_s: f64,
        substeps: usize,
    ) -> EngineConfig {
        let model = EngineModel {
            engine: EngineName::Rapier,
            string,
            precision,
            integrator: Integrator::Euler,
        };
        EngineConfig::new(model, dt_s, substeps)
    }

    /// A configuration of `model` at step `dt_s` with `substeps`.
    pub fn new(model: EngineModel, dt_s: f64, substeps: usize) -> EngineConfig {
        EngineConfig {
            dt_s,
            substeps,
            engine: model.engine,
            string: model.string,
            precision: model.precision,
            integrator: model.integrator,
        }
    }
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
            SolverSpec::Engine(c) => SolverId::engine(c.model())
                .expect("validation builds only registered engine formulations"),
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
