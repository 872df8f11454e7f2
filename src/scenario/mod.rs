//! Scenario files: the TOML interface of solidpend (documented key by key in
//! `scenarios/README.md`). A file is read as text and its TOML parsed in [`text`] into the raw
//! structures of [`raw`], then validated once, in [`validate`] (the `[body]` table in
//! [`body`], `[solvers].series` in [`series`], `[check]` in [`checks`], the shared rules in
//! [`rules`]), into a [`Scenario`] made of [`crate::spec`] types whose every field is known
//! good. Every rejection names the file, the key path, the value and the rule.

mod body;
mod checks;
mod raw;
mod rules;
mod series;
mod text;
mod user;
mod validate;

use std::path::Path;

use serde::Serialize;

use crate::error::InputError;
use crate::model::{Groups, Params, State};
use crate::spec::{Body, Bound, SeriesSpec, SolverId, SolverSpec, TimeGrid};

pub use series::{DEFAULT_MIN_DENOMINATOR, DEFAULT_ORDER};
pub use text::{EXCERPT_CHARS, MAX_INPUT_BYTES, excerpt, from_toml, read_input};

/// A series left out of a sweep point because it does not exist there
/// ([`Scenario::parse_point`]).
#[derive(Clone, Debug, PartialEq)]
pub struct SeriesRefusal {
    /// The refused solver; `None` when the refused series is the initial state, so that the
    /// scenario cannot start at all.
    pub solver: Option<SolverId>,
    /// The key, the variant, the denominator and the threshold.
    pub message: String,
}
pub use validate::{DEFAULT_G, DEFAULT_REFERENCE, MAX_NAME, MAX_SAMPLES, MAX_STEPS, MAX_SUBSTEPS};

/// The scenario run when `solidpend run` is given none: the paper's rod with h = 200.
pub const DEFAULT_SCENARIO: &str = include_str!("../../scenarios/paper-h200.toml");
/// How the embedded default is named in messages.
pub const DEFAULT_SOURCE: &str = "<embedded scenarios/paper-h200.toml>";

/// A validated scenario.
#[derive(Clone, Debug, Serialize)]
pub struct Scenario {
    /// `[A-Za-z0-9_-]+`; names the output folder.
    pub name: String,
    pub description: Option<String>,
    /// Where the scenario came from (a path, or the embedded default's label). Not part of
    /// the serialized scenario: a report depends on what a scenario says, not on the path it
    /// was read from (the path goes to `run.json`).
    #[serde(skip)]
    pub source: String,
    pub params: Params,
    #[serde(skip)]
    pub groups: Groups,
    /// How the body was given; a shape is kept for drawing and for the engine.
    pub body: Body,
    pub initial: Initial,
    pub time: TimeGrid,
    /// The solvers to run, in registry order (`reference` first).
    pub solvers: Vec<SolverSpec>,
    /// The `[check]` bounds, for `solidpend check`.
    pub checks: Vec<Bound>,
    /// `[convergence] levels`: rerun every fixed-step solver at dt/2, ..., dt/2^(levels-1)
    /// (`None`: one level, no study).
    pub convergence_levels: Option<u32>,
}

impl Scenario {
    /// Every series this scenario uses, as a solver or as its initial state.
    pub fn series_specs(&self) -> Vec<SeriesSpec> {
        let mut out: Vec<_> = self
            .solvers
            .iter()
            .filter_map(|s| match s {
                SolverSpec::Series(v) => Some(*v),
                _ => None,
            })
            .collect();
        if let Initial::Series { series } = self.initial
            && !out.contains(&series)
        {
            out.push(series);
        }
        out
    }
}

/// Where the numerical solvers start.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(tag = "from", rename_all = "kebab-case")]
pub enum Initial {
    /// This state at t = 0.
    State { state: State },
    /// The exact periodic orbit, found by Newton shooting.
    Periodic,
    /// The state of this series at t = 0.
    Series { series: SeriesSpec },
    /// The state of this formula solver of the scenario at t = 0.
    Formula { formula: SolverId },
}

impl Scenario {
    /// Reads and validates a scenario file.
    pub fn load(path: &Path) -> Result<Scenario, InputError> {
        let file = path.display().to_string();
        let text = read_input(path)?;
        let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned());
        Scenario::parse(&text, &file, stem.as_deref())
    }

    /// The embedded default scenario.
    pub fn embedded_default() -> Scenario {
        Scenario::parse(DEFAULT_SCENARIO, DEFAULT_SOURCE, Some("paper-h200"))
            .expect("the embedded default scenario is valid (a test checks it)")
    }

    /// Parses and validates scenario text. `source` names it in messages; `stem` is the
    /// default name when the file sets none.
    pub fn parse(text: &str, source: &str, stem: Option<&str>) -> Result<Scenario, InputError> {
        let raw = Self::raw(text, source)?;
        validate::validate(raw, source, stem, validate::Guard::Strict).map(|(s, _)| s)
    }

    /// Parses and validates scenario text as a sweep point: a series variant that does not
    /// exist at these parameters is left out of the solvers and returned as a refusal instead
    /// of refusing the scenario; a refused initial series is returned as a refusal of no
    /// solver, and such a scenario must not be run.
    pub fn parse_point(
        text: &str,
        source: &str,
        stem: Option<&str>,
    ) -> Result<(Scenario, Vec<SeriesRefusal>), InputError> {
        validate::validate(
            Self::raw(text, source)?,
            source,
            stem,
            validate::Guard::Defer,
        )
    }

    fn raw(text: &str, source: &str) -> Result<raw::RawScenario, InputError> {
        from_toml(text, source)
    }

    /// This scenario with a convergence study of `levels` levels (or none), checked as the
    /// `[convergence]` key is: `key` names where the request came from in a refusal.
    pub fn with_convergence(
        mut self,
        levels: Option<i64>,
        key: &str,
    ) -> Result<Scenario, InputError> {
        let c = rules::Check {
            file: &self.source.clone(),
        };
        self.convergence_levels = validate::convergence(&c, key, levels, &self)?;
        Ok(self)
    }

    /// Refuses a convergence study of `levels` levels of the solvers `ids` whose finest level
    /// would take more steps than any run may ([`MAX_STEPS`]): the limit `[convergence]` and
    /// `run --convergence` apply too. `key` names the request in the refusal.
    pub fn check_study_steps(
        &self,
        key: &str,
        levels: u32,
        ids: &[SolverId],
    ) -> Result<(), InputError> {
        let c = rules::Check { file: &self.source };
        let refined = self.solvers.iter().filter(|s| ids.contains(&s.id()));
        validate::finest_steps(&c, key, levels, self.time.duration_s(), refined)
    }

    /// The spec of solver `id`, if this scenario configures it.
    pub fn find_solver(&self, id: SolverId) -> Option<&SolverSpec> {
        self.solvers.iter().find(|s| s.id() == id)
    }
}
