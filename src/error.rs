//! Typed errors of the library. Input errors (exit code 2 in the binary) carry the file, the
//! key path, the value and the rule a user needs to fix their scenario; run-time errors (exit
//! code 1) carry where and when a solver failed.

use thiserror::Error;

/// A scenario that cannot be run as written. Nothing has been computed or written when one of
/// these is returned.
#[derive(Debug, Error)]
pub enum InputError {
    /// The file (a scenario, sweep or claims file) could not be read.
    #[error("{file}: cannot read it: {source}")]
    Read {
        file: String,
        #[source]
        source: std::io::Error,
    },
    /// TOML syntax, an unknown or missing key, or a value of the wrong type; `message` keeps
    /// the parser's line and column.
    #[error("{file}: {key}{message}")]
    Schema {
        file: String,
        /// "`key.path`: " or empty when the error is at the top level.
        key: String,
        message: String,
    },
    /// A value that parses but breaks a rule.
    #[error("{file}: {key} = {value}: {rule}")]
    Invalid {
        file: String,
        key: String,
        value: String,
        rule: String,
    },
    /// The scenario asks for something the model cannot provide (for example a periodic orbit
    /// at a resonance).
    #[error("{file}: {key}: {message}")]
    Unsatisfiable {
        file: String,
        key: String,
        message: String,
    },
    /// A data file the scenario imports (`data`, as the scenario names it) that cannot be
    /// used: `at` is `:line:column` (or `:line`, or empty) in that file.
    #[error("{file}: {key} = {data:?}: {data}{at}: {message}")]
    Data {
        file: String,
        key: String,
        data: String,
        at: String,
        message: String,
    },
    /// A command-line argument that does not fit the scenario (for example `--solvers` naming a
    /// solver the scenario does not configure).
    #[error("{message}")]
    Argument { message: String },
    /// An output place that cannot be written as asked (a folder of another kind or of the
    /// user's, a link, a FIFO where a file goes, a name too long): `problem` says what stands
    /// there and what to do.
    #[error("{path}: {problem}")]
    Folder { path: String, problem: String },
}

/// A solver that failed while running a valid scenario.
#[derive(Debug, Error)]
pub enum SolveError {
    #[error("solver `{solver}` failed at t = {t_s} s: {message}")]
    Failed {
        solver: String,
        t_s: f64,
        message: String,
    },
}

/// Writing the outputs failed; the previous outputs, if any, are left as they were.
#[derive(Debug, Error)]
#[error("cannot write {path}: {source}")]
pub struct OutputError {
    pub path: String,
    #[source]
    pub source: std::io::Error,
}

impl InputError {
    /// An output place that a command refuses to write (exit code 2, before any work): what
    /// stands there and what to do.
    pub fn folder(path: &std::path::Path, problem: impl Into<String>) -> InputError {
        InputError::Folder {
            path: path.display().to_string(),
            problem: problem.into(),
        }
    }
}
