//! The scenario file exactly as written: serde structures that mirror the TOML, with unknown
//! keys rejected and every choice (shape kind, `initial.from`, string models, precisions,
//! series variants, check solvers, quantities and metrics) deserialized straight into its enum,
//! so that a wrong value is refused with the list of valid ones generated from the enum.
//! Nothing here is checked beyond types; `validate` turns these into a
//! [`Scenario`](super::Scenario).

use std::collections::BTreeMap;
use std::fmt;
use std::marker::PhantomData;
use std::str::FromStr;
use std::sync::LazyLock;

use serde::Deserialize;
use serde::de::value::{MapAccessDeserializer, SeqAccessDeserializer, StrDeserializer};
use serde::de::{self, Deserializer, MapAccess, SeqAccess, Visitor};
use strum::VariantNames;

use crate::spec::{
    Integrator, Metric, Precision, Quantity, SeriesVariant, SolverId, SolverKind, StringModel,
    Tolerances,
};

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
    pub convergence: Option<RawConvergence>,
    /// `[check.<solver>] <quantity> = bound`: CI regression bounds.
    pub check: Option<RawChecks>,
}

/// `[check]`: per solver, per quantity, a bound.
pub type RawChecks = BTreeMap<Key<SolverId>, BTreeMap<Key<Quantity>, RawBound>>;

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

/// Exactly two numbers, `[x, y]`. serde's `[f64; 2]` reads the first two elements of a longer
/// array and drops the rest without a word; this refuses a 3-D point or an extra element.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pair(pub [f64; 2]);

impl<'de> Deserialize<'de> for Pair {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Pair, D::Error> {
        let v = Vec::<f64>::deserialize(d)?;
        match v.as_slice() {
            [x, y] => Ok(Pair([*x, *y])),
            _ => Err(de::Error::invalid_length(
                v.len(),
                &"exactly 2 numbers [x, y] (a point or size in the plane)",
            )),
        }
    }
}

/// The outline kinds a `[body.shape]` may name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, strum::Display)]
#[serde(rename_all = "kebab-case")]
#[strum(serialize_all = "kebab-case")]
pub enum RawShapeKind {
    Ball,
    Cuboid,
    Polygon,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawShape {
    pub kind: RawShapeKind,
    pub radius: Option<f64>,
    pub half_extents: Option<Pair>,
    pub points: Option<Vec<Pair>>,
    pub density: f64,
    pub attach: Pair,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawAnchor {
    pub a: f64,
    pub b: f64,
    pub omega: f64,
}

/// Where the numerical solvers start, as `initial.from` names it: a fixed choice, or
/// `formula-<name>`, a formula solver of the scenario.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InitialFrom {
    Fixed(FixedFrom),
    /// `formula-<name>` (a valid name; whether the scenario defines it is checked later).
    Formula(SolverId),
}

/// The choices of `initial.from` that are not a formula.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, strum::Display, strum::EnumString, strum::VariantNames,
)]
#[strum(serialize_all = "kebab-case")]
pub enum FixedFrom {
    State,
    Periodic,
    SeriesPrinted,
    SeriesCorrected,
    SeriesSmallForcing,
}

/// Every value `initial.from` takes, for the message refusing another.
static FROM_VALUES: LazyLock<Vec<&'static str>> = LazyLock::new(|| {
    let mut v = FixedFrom::VARIANTS.to_vec();
    v.push("formula-<name>");
    v
});

impl<'de> Deserialize<'de> for InitialFrom {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = String::deserialize(d)?;
        if let Ok(fixed) = s.parse::<FixedFrom>() {
            return Ok(InitialFrom::Fixed(fixed));
        }
        match s.parse::<SolverId>() {
            Ok(id @ SolverId::Formula(_)) => Ok(InitialFrom::Formula(id)),
            _ => Err(de::Error::unknown_variant(&s, &FROM_VALUES)),
        }
    }
}

impl fmt::Display for InitialFrom {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        match self {
            InitialFrom::Fixed(x) => x.fmt(f),
            InitialFrom::Formula(id) => id.fmt(f),
        }
    }
}

impl InitialFrom {
    /// The series this choice starts from, if it names one.
    pub fn series(self) -> Option<SeriesVariant> {
        match self {
            InitialFrom::Fixed(FixedFrom::SeriesPrinted) => Some(SeriesVariant::Printed),
            InitialFrom::Fixed(FixedFrom::SeriesCorrected) => Some(SeriesVariant::Corrected),
            InitialFrom::Fixed(FixedFrom::SeriesSmallForcing) => Some(SeriesVariant::SmallForcing),
            _ => None,
        }
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawInitial {
    pub from: Option<InitialFrom>,
    pub theta: Option<f64>,
    pub phi: Option<f64>,
    pub theta_dot: Option<f64>,
    pub phi_dot: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawConvergence {
    pub levels: i64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawTime {
    pub duration: f64,
    pub sample: f64,
}

/// The `[solvers]` table: `reference`, `rapier` and `series` have tables of their own; every
/// fixed-step solver of the registry is configured under its id (`rk4 = { dt }`).
#[derive(Debug, Default)]
pub struct RawSolvers {
    pub reference: Option<Tolerances>,
    /// The fixed-step solvers, in the order given.
    pub fixed: Vec<(SolverId, RawFixedStep)>,
    pub rapier: Option<RawRapier>,
    pub box2d: Option<RawBox2d>,
    pub mujoco: Option<RawMujoco>,
    pub series: Option<RawSeries>,
    /// `[solvers.formula.<name>]`, by name.
    pub formula: BTreeMap<String, RawFormula>,
    /// `[solvers.imported.<name>]`, by name.
    pub imported: BTreeMap<String, RawImported>,
}

/// `[solvers.formula.<name>]`: an analytic model as expressions.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawFormula {
    pub description: Option<String>,
    pub theta: String,
    pub phi: String,
    pub theta_dot: Option<String>,
    pub phi_dot: Option<String>,
    /// `[solvers.formula.<name>.let]`: named sub-expressions, in the order written.
    #[serde(rename = "let", default)]
    pub lets: Lets,
}

/// A `let` table's entries in the order the file writes them (a map would sort them).
#[derive(Debug, Default)]
pub struct Lets(pub Vec<(String, String)>);

impl<'de> Deserialize<'de> for Lets {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Lets;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a table of named expressions (`A1 = \"delta * eps\"`)")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Lets, A::Error> {
                let mut out = Vec::new();
                while let Some((k, v)) = map.next_entry::<String, String>()? {
                    out.push((k, v));
                }
                Ok(Lets(out))
            }
        }
        d.deserialize_map(V)
    }
}

/// `[solvers.imported.<name>]`: a trajectory from a CSV file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawImported {
    /// The file, relative to the scenario file.
    pub csv: String,
    pub time: Option<RawTimeVar>,
    pub columns: Option<RawColumns>,
    pub angles: Option<RawAngles>,
}

/// The file's time variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, strum::Display)]
#[serde(rename_all = "kebab-case")]
#[strum(serialize_all = "kebab-case")]
pub enum RawTimeVar {
    /// t, s.
    T,
    /// tau = w t, rad.
    Tau,
}

/// The file's angle unit.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, strum::Display)]
#[serde(rename_all = "kebab-case")]
#[strum(serialize_all = "kebab-case")]
pub enum RawAngles {
    Rad,
    Deg,
}

/// `columns = { theta = "q0", ... }`: the file's name for each quantity (default: its own).
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawColumns {
    pub t: Option<String>,
    pub tau: Option<String>,
    pub theta: Option<String>,
    pub phi: Option<String>,
    pub theta_dot: Option<String>,
    pub phi_dot: Option<String>,
}

/// The keys `[solvers]` accepts, generated from the registry.
static SOLVER_KEYS: LazyLock<Vec<&'static str>> = LazyLock::new(|| {
    let mut keys = vec!["reference"];
    keys.extend(
        SolverId::all()
            .filter(|id| id.kind() == SolverKind::FixedStep)
            .map(SolverId::as_str),
    );
    keys.extend(["rapier", "box2d", "mujoco", "series", "formula", "imported"]);
    keys
});

impl<'de> Deserialize<'de> for RawSolvers {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = RawSolvers;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a table of solver settings")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<RawSolvers, A::Error> {
                let mut out = RawSolvers::default();
                while let Some(key) = map.next_key::<String>()? {
                    match key.as_str() {
                        "reference" => out.reference = Some(map.next_value()?),
                        "rapier" => out.rapier = Some(map.next_value()?),
                        "box2d" => out.box2d = Some(map.next_value()?),
                        "mujoco" => out.mujoco = Some(map.next_value()?),
                        "series" => out.series = Some(map.next_value()?),
                        "formula" => out.formula = map.next_value()?,
                        "imported" => out.imported = map.next_value()?,
                        other => match other.parse::<SolverId>() {
                            Ok(id) if id.kind() == SolverKind::FixedStep => {
                                out.fixed.push((id, map.next_value()?));
                            }
                            _ => return Err(de::Error::unknown_field(other, &SOLVER_KEYS)),
                        },
                    }
                }
                Ok(out)
            }
        }
        d.deserialize_map(V)
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSeries {
    pub variants: Option<Vec<SeriesVariant>>,
    pub order: Option<i64>,
    pub min_denominator: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawRapier {
    pub dt: f64,
    pub substeps: Option<i64>,
    pub strings: Option<Vec<StringModel>>,
    /// `"f64"`, `"f32"` or a list of both.
    pub precision: Option<OneOrMany<Precision>>,
}

/// `[solvers].box2d = { dt, substeps, strings }`: Box2D v3's distance joint and rope.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawBox2d {
    pub dt: f64,
    pub substeps: Option<i64>,
    pub strings: Option<Vec<StringModel>>,
}

/// `[solvers].mujoco = { dt, integrators }`: MuJoCo in generalized coordinates.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawMujoco {
    pub dt: f64,
    pub integrators: Option<Vec<Integrator>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawFixedStep {
    pub dt: f64,
}

/// A table key that names an enum value. Read as a string first, so that the key path in a
/// message keeps the key's name (serde_path_to_error records only string keys), then parsed;
/// an unknown name is refused with the list generated from the enum.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct Key<T>(pub T);

impl<'de, T: FromStr + VariantNames> Deserialize<'de> for Key<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = String::deserialize(d)?;
        s.parse()
            .map(Key)
            .map_err(|_| de::Error::unknown_variant(&s, T::VARIANTS))
    }
}

/// A value written either alone or as a list (`precision = "f32"` or `["f64", "f32"]`).
#[derive(Debug)]
pub struct OneOrMany<T>(pub Vec<T>);

impl<'de, T: Deserialize<'de>> Deserialize<'de> for OneOrMany<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V<T>(PhantomData<T>);
        impl<'de, T: Deserialize<'de>> Visitor<'de> for V<T> {
            type Value = OneOrMany<T>;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a value or a list of values")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<Self::Value, E> {
                T::deserialize(StrDeserializer::<E>::new(v)).map(|t| OneOrMany(vec![t]))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<Self::Value, A::Error> {
                Vec::<T>::deserialize(SeqAccessDeserializer::new(seq)).map(OneOrMany)
            }
        }
        d.deserialize_any(V(PhantomData))
    }
}

/// A bound as written: a number (an upper limit on the max-abs error) or a table
/// `{ max, min, metric }`. Deserialized by hand rather than as an untagged enum, so that an
/// error inside the table (an unknown key, a misspelt metric) keeps serde's precise message.
#[derive(Debug, PartialEq)]
pub enum RawBound {
    Max(f64),
    Table(RawBoundTable),
}

#[derive(Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawBoundTable {
    pub max: Option<f64>,
    pub min: Option<f64>,
    pub metric: Option<Metric>,
}

impl<'de> Deserialize<'de> for RawBound {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = RawBound;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str(
                    "a number (an upper limit on the max-abs error) or a table { max, min, metric }",
                )
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<RawBound, E> {
                Ok(RawBound::Max(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<RawBound, E> {
                Ok(RawBound::Max(v as f64))
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<RawBound, A::Error> {
                RawBoundTable::deserialize(MapAccessDeserializer::new(map)).map(RawBound::Table)
            }
        }
        d.deserialize_any(V)
    }
}
