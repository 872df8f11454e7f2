//! The solver registry: every solver this build knows is one [`SolverId`], and what kind of
//! solver it is (which settings it takes, which string model and precision an engine id means,
//! which series variant) is stated once, in [`SolverId::kind`]. The textual ids, `Display`,
//! `FromStr`, serde and the list of all ids come from one table ([`BUILTIN`]), so adding a
//! solver is one variant here and its row, one implementation module under `solvers/` and its
//! arm in `solvers::build` (the compiler points at that arm).
//!
//! Two kinds of id are the user's, named in a scenario: `formula-<name>` (an analytic model
//! typed in as expressions) and `imported-<name>` (a trajectory read from a CSV file). Their
//! names are interned ([`UserName`]), so that an id stays `Copy` and its text `&'static str`.
//!
//! The validated settings a scenario gives each solver ([`SolverSpec`]) live here too, so that
//! the scenario can build them without importing the solvers.

use std::collections::BTreeSet;
use std::fmt;
use std::str::FromStr;
use std::sync::{Arc, Mutex};

use serde::{Deserialize, Deserializer, Serialize, Serializer};
use strum::{Display, EnumIter, IntoStaticStr, VariantNames};

/// Every solver of this build, in the order they run and are reported (`reference` first),
/// then the user's formulas and imported trajectories, each kind in the order of its names.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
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
    Box2dDistance,
    /// Box2D v3 with a rope: a distance joint limited to [min, l], its spring on at 0 Hz.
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
    /// An analytic model written in the scenario as expressions (`[solvers.formula.<name>]`).
    Formula(UserName),
    /// A trajectory computed elsewhere, read from a CSV file (`[solvers.imported.<name>]`).
    Imported(UserName),
}

/// Every built-in id with its text, in run order: the one table the text, `Display`,
/// `FromStr`, serde and [`SolverId::all`] come from.
pub const BUILTIN: [(SolverId, &str); 17] = [
    (SolverId::Reference, "reference"),
    (SolverId::Rk4, "rk4"),
    (SolverId::PaperOde, "paper-ode"),
    (SolverId::PaperOdeConsistent, "paper-ode-consistent"),
    (SolverId::RapierDistance, "rapier-distance"),
    (SolverId::RapierRope, "rapier-rope"),
    (SolverId::RapierMultibody, "rapier-multibody"),
    (SolverId::RapierDistanceF32, "rapier-distance-f32"),
    (SolverId::RapierRopeF32, "rapier-rope-f32"),
    (SolverId::RapierMultibodyF32, "rapier-multibody-f32"),
    (SolverId::Box2dDistance, "box2d-distance"),
    (SolverId::Box2dRope, "box2d-rope"),
    (SolverId::MujocoRk4, "mujoco-rk4"),
    (SolverId::MujocoEuler, "mujoco-euler"),
    (SolverId::SeriesPrinted, "series-printed"),
    (SolverId::SeriesCorrected, "series-corrected"),
    (SolverId::SeriesSmallForcing, "series-small-forcing"),
];

/// The prefix of a formula solver's id.
pub const FORMULA_PREFIX: &str = "formula-";
/// The prefix of an imported trajectory's id.
pub const IMPORTED_PREFIX: &str = "imported-";
/// The longest name a user may give a formula or an imported trajectory.
pub const MAX_USER_NAME: usize = 48;

/// The full id of a user-named solver (`formula-first-harmonic`), interned: the same text is
/// the same `&'static str`, so that a [`SolverId`] stays `Copy`. Ordered by its text. The
/// interner keeps every distinct id it is given for the life of the process (a few bytes per
/// name a scenario declares).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct UserName(&'static str);

impl UserName {
    fn intern(id: &str) -> UserName {
        static IDS: Mutex<BTreeSet<&'static str>> = Mutex::new(BTreeSet::new());
        let mut ids = IDS.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(&known) = ids.get(id) {
            return UserName(known);
        }
        let leaked: &'static str = Box::leak(id.to_owned().into_boxed_str());
        ids.insert(leaked);
        UserName(leaked)
    }

    /// The name the user gave, without the kind's prefix.
    pub fn name(self) -> &'static str {
        match self.0.split_once('-') {
            Some((_, name)) => name,
            None => self.0,
        }
    }
}

/// Whether `name` may name a formula or an imported trajectory: 1 to [`MAX_USER_NAME`] ASCII
/// letters, digits, `-` and `_`.
pub fn valid_user_name(name: &str) -> bool {
    !name.is_empty()
        && name.len() <= MAX_USER_NAME
        && name
            .bytes()
            .all(|b| b.is_ascii_alphanumeric() || b == b'-' || b == b'_')
}

impl fmt::Display for SolverId {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// An id that is neither built in nor a valid user-named one.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnknownSolver;

impl fmt::Display for UnknownSolver {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("unknown solver id")
    }
}

impl std::error::Error for UnknownSolver {}

impl FromStr for SolverId {
    type Err = UnknownSolver;
    fn from_str(s: &str) -> Result<SolverId, UnknownSolver> {
        if let Some((id, _)) = BUILTIN.iter().find(|(_, text)| *text == s) {
            return Ok(*id);
        }
        if let Some(name) = s.strip_prefix(FORMULA_PREFIX)
            && valid_user_name(name)
        {
            return Ok(SolverId::Formula(UserName::intern(s)));
        }
        if let Some(name) = s.strip_prefix(IMPORTED_PREFIX)
            && valid_user_name(name)
        {
            return Ok(SolverId::Imported(UserName::intern(s)));
        }
        Err(UnknownSolver)
    }
}

impl VariantNames for SolverId {
    /// The built-in ids; a scenario adds `formula-<name>` and `imported-<name>`.
    const VARIANTS: &'static [&'static str] = &{
        let mut out = [""; BUILTIN.len()];
        let mut i = 0;
        while i < BUILTIN.len() {
            out[i] = BUILTIN[i].1;
            i += 1;
        }
        out
    };
}

impl Serialize for SolverId {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.as_str())
    }
}

impl<'de> Deserialize<'de> for SolverId {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<SolverId, D::Error> {
        let s = String::deserialize(d)?;
        s.parse()
            .map_err(|_| serde::de::Error::unknown_variant(&s, SolverId::VARIANTS))
    }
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
    /// The user's analytic model (`[solvers.formula.<name>]`).
    Formula,
    /// A trajectory read from a file (`[solvers.imported.<name>]`).
    Imported,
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
            SolverId::Formula(_) => SolverKind::Formula,
            SolverId::Imported(_) => SolverKind::Imported,
        }
    }

    /// Every built-in id, in run order (a scenario's formulas and imports come after).
    pub fn all() -> impl Iterator<Item = SolverId> {
        BUILTIN.into_iter().map(|(id, _)| id)
    }

    /// The textual id (`rapier-distance-f32`, `formula-first-harmonic`).
    pub fn as_str(self) -> &'static str {
        match self {
            SolverId::Formula(n) | SolverId::Imported(n) => n.0,
            builtin => {
                BUILTIN
                    .iter()
                    .find(|(id, _)| *id == builtin)
                    .expect("every built-in id has a row in BUILTIN (a test checks it)")
                    .1
            }
        }
    }

    /// The id of the formula named `name` (a valid user name).
    pub fn formula(name: &str) -> SolverId {
        SolverId::Formula(UserName::intern(&format!("{FORMULA_PREFIX}{name}")))
    }

    /// The id of the imported trajectory named `name` (a valid user name).
    pub fn imported(name: &str) -> SolverId {
        SolverId::Imported(UserName::intern(&format!("{IMPORTED_PREFIX}{name}")))
    }

    /// The name the user gave a formula or an imported trajectory (`first-harmonic`).
    pub fn user_name(self) -> Option<&'static str> {
        match self {
            SolverId::Formula(n) | SolverId::Imported(n) => Some(n.name()),
            _ => None,
        }
    }

    /// Whether this id names a solver the user defined in a scenario.
    pub fn is_user(self) -> bool {
        matches!(self, SolverId::Formula(_) | SolverId::Imported(_))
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

/// A formula solver as the scenario wrote it: the expressions' text, checked (parsed, names
/// resolved, `let` order found) by `formula` when the scenario is validated, and compiled
/// again from this text when the solver is built.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FormulaSpec {
    pub id: SolverId,
    pub description: Option<String>,
    /// rad.
    pub theta: String,
    /// rad.
    pub phi: String,
    /// rad/s; `None`: the exact time derivative of `theta`.
    pub theta_dot: Option<String>,
    /// rad/s; `None`: the exact time derivative of `phi`.
    pub phi_dot: Option<String>,
    /// The named sub-expressions, in the order written.
    pub lets: Vec<Let>,
}

/// One `let` of a formula: `name = "expression"`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Let {
    pub name: String,
    pub expression: String,
}

/// How an imported trajectory was put on the sample grid.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Display, IntoStaticStr)]
#[serde(rename_all = "kebab-case")]
#[strum(serialize_all = "kebab-case")]
pub enum Interpolation {
    /// Every sample time is one of the file's times: its values are used as they are.
    Exact,
    /// Cubic Hermite on the file's angles and rates.
    Hermite,
    /// A not-a-knot cubic spline through the file's angles; the rates are its derivative.
    Spline,
}

impl Interpolation {
    /// The method as a report names it.
    pub fn describe(self) -> &'static str {
        match self {
            Interpolation::Exact => "none (the file's own values at the sample times)",
            Interpolation::Hermite => "cubic Hermite on the file's angles and rates",
            Interpolation::Spline => "not-a-knot cubic spline (rates: its derivative)",
        }
    }
}

/// An imported trajectory, read and checked when the scenario was validated, already on the
/// scenario's sample grid.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ImportSpec {
    pub id: SolverId,
    /// The file as the scenario names it (relative to the scenario file).
    pub file: String,
    /// The SHA-256 of the file's bytes, hex.
    pub sha256: String,
    pub bytes: u64,
    /// Data rows (the header not counted).
    pub rows: u64,
    /// `t` (s) or `tau` (rad): the file's time variable.
    pub time: String,
    /// `rad` or `deg`: the file's angle unit.
    pub angles: String,
    /// The file's column for each quantity.
    pub columns: [String; 5],
    /// Whether the file gave the rates.
    pub rates_given: bool,
    pub interpolation: Interpolation,
    /// The estimated largest interpolation error on the grid of theta, phi (rad), theta_dot,
    /// phi_dot (rad/s); 0 when [`Interpolation::Exact`].
    pub estimate: [f64; 4],
    /// How `estimate` was obtained, in one sentence.
    pub estimate_method: String,
    /// The states on the sample grid.
    #[serde(skip)]
    pub states: Arc<Vec<[f64; 4]>>,
}

/// The validated settings of one solver, as a scenario's `[solvers]` table chose them.
#[derive(Clone, Debug, PartialEq, Serialize)]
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
    /// The user's analytic model.
    Formula(Arc<FormulaSpec>),
    /// A trajectory computed elsewhere.
    Imported(Arc<ImportSpec>),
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
            SolverSpec::Formula(f) => f.id,
            SolverSpec::Imported(i) => i.id,
        }
    }

    /// The fixed step (s) of a fixed-step solver or the engine; `None` for the others.
    pub fn dt_s(&self) -> Option<f64> {
        match self {
            SolverSpec::FixedStep { dt_s, .. } => Some(*dt_s),
            SolverSpec::Engine(c) => Some(c.dt_s),
            SolverSpec::Reference(_)
            | SolverSpec::Series(_)
            | SolverSpec::Formula(_)
            | SolverSpec::Imported(_) => None,
        }
    }

    /// The same solver with step `dt_s` (s), for convergence studies; `None` when it has no
    /// fixed step.
    pub fn with_dt(&self, dt_s: f64) -> Option<SolverSpec> {
        match *self {
            SolverSpec::FixedStep { id, .. } => Some(SolverSpec::FixedStep { id, dt_s }),
            SolverSpec::Engine(c) => Some(SolverSpec::Engine(EngineConfig { dt_s, ..c })),
            SolverSpec::Reference(_)
            | SolverSpec::Series(_)
            | SolverSpec::Formula(_)
            | SolverSpec::Imported(_) => None,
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
