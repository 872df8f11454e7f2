//! Scenario files: the TOML interface of solidpend (documented key by key in
//! `scenarios/README.md`). A file is parsed into the raw structures of [`raw`], then validated
//! once, in [`validate`] (the `[body]` table in [`body`], `[solvers].series` in [`series`],
//! `[check]` in [`checks`], the shared rules in [`rules`]), into a [`Scenario`] made of
//! [`crate::spec`] types whose every field is known good. Every rejection names the file, the
//! key path, the value and the rule.

mod body;
mod checks;
mod raw;
mod rules;
mod series;
mod validate;

use std::path::Path;

use serde::Serialize;

use crate::error::InputError;
use crate::model::{Groups, Params, State};
use crate::spec::{Body, Bound, SeriesSpec, SolverId, SolverSpec, TimeGrid};

pub use series::{DEFAULT_MIN_DENOMINATOR, DEFAULT_ORDER};

/// The largest scenario or sweep file read, bytes: the largest shipped file is under 5 KiB.
pub const MAX_INPUT_BYTES: u64 = 1 << 20;

/// Reads an input file (a scenario or a sweep): only a regular file of at most
/// [`MAX_INPUT_BYTES`], as UTF-8. A device, a pipe or a folder is refused before a byte is
/// read, so `run /dev/zero` cannot exhaust memory.
pub fn read_input(path: &Path) -> Result<String, InputError> {
    use std::io::Read as _;
    let file = path.display().to_string();
    let refuse = |rule: String| InputError::Argument {
        message: format!("{file}: {rule}"),
    };
    let meta = std::fs::metadata(path).map_err(|source| InputError::Read {
        file: file.clone(),
        source,
    })?;
    if !meta.is_file() {
        return Err(refuse(
            "not a regular file (a folder, device or pipe); give a .toml file".into(),
        ));
    }
    if meta.len() > MAX_INPUT_BYTES {
        return Err(refuse(format!(
            "{} bytes; an input file may hold at most {MAX_INPUT_BYTES} (1 MiB)",
            meta.len()
        )));
    }
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .and_then(|f| f.take(MAX_INPUT_BYTES + 1).read_to_end(&mut bytes))
        .map_err(|source| InputError::Read {
            file: file.clone(),
            source,
        })?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(refuse(format!(
            "grew past {MAX_INPUT_BYTES} bytes while being read; an input file may hold at most 1 MiB"
        )));
    }
    String::from_utf8(bytes).map_err(|e| {
        refuse(format!(
            "not UTF-8 text (an invalid byte at offset {})",
            e.utf8_error().valid_up_to()
        ))
    })
}

/// Deserializes TOML `text` into `T`, unknown keys and wrong types refused as
/// [`InputError::Schema`] naming `source`, the key path, and the parser's line and column:
/// the one reader of scenario and sweep files.
pub fn from_toml<T: serde::de::DeserializeOwned>(
    text: &str,
    source: &str,
) -> Result<T, InputError> {
    let deserializer = toml::Deserializer::parse(text).map_err(|e| InputError::Schema {
        file: source.to_string(),
        key: String::new(),
        message: e.to_string().trim_end().to_string(),
    })?;
    serde_path_to_error::deserialize(deserializer).map_err(|e| {
        let path = e.path().to_string();
        InputError::Schema {
            file: source.to_string(),
            key: if path == "." || path.is_empty() {
                String::new()
            } else {
                format!("in `{path}`: ")
            },
            message: e.into_inner().to_string().trim_end().to_string(),
        }
    })
}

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
        levels: Option<u32>,
        key: &str,
    ) -> Result<Scenario, InputError> {
        let c = rules::Check {
            file: &self.source.clone(),
        };
        self.convergence_levels = validate::convergence(&c, key, levels.map(i64::from), &self)?;
        Ok(self)
    }

    /// The spec of solver `id`, if this scenario configures it.
    pub fn find_solver(&self, id: SolverId) -> Option<&SolverSpec> {
        self.solvers.iter().find(|s| s.id() == id)
    }
}
