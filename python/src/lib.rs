//! `solidpend._native`, the Python extension: the library's commands (`explain`, `run`,
//! `compare`, `sweep`, `claims`) as functions over the same crate the binary runs, with no
//! semantics of their own. Scenarios come in as a path (every `str` is one), a dict, a
//! `solidpend.Scenario` (TOML text through `Scenario.from_toml`) or `None` (`source`); the
//! work runs with the GIL released on a thread of its own while the calling thread waits and
//! runs Python's signal handlers every [`POLL`] (`work`), so Ctrl-C raises `KeyboardInterrupt`
//! within a sample; a trajectory is handed to numpy without a copy (`run`). Bad input raises
//! `solidpend.InputError`, a `ValueError`, with the message the CLI prints after `error: `.

mod args;
mod compare;
mod kept;
mod run;
mod source;
mod sweep;
mod work;

use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use solidpend::claims::{self as lib_claims, ClaimsError};
use solidpend::error::InputError as LibInputError;

create_exception!(
    solidpend,
    InputError,
    PyValueError,
    "Input solidpend refuses before any work (a scenario, sweep or claims file, an argument, an \
     array): the message names the file, the key and the value, as the command line's does."
);

create_exception!(
    solidpend,
    OutputError,
    pyo3::exceptions::PyOSError,
    "An output that could not be written (a full disk, a permission): the previous report \
     folder, if any, is left as it was."
);

/// A library refusal as the Python exception.
pub(crate) fn input_error(e: LibInputError) -> PyErr {
    InputError::new_err(e.to_string())
}

/// A Python value as a message quotes it: its `repr`, control characters escaped and cut to
/// the library's [`EXCERPT_CHARS`](solidpend::scenario::EXCERPT_CHARS), as the CLI's messages
/// quote a file's line, so a scenario given as bytes or a long str is never echoed whole.
pub(crate) fn shown(obj: &Bound<'_, PyAny>) -> String {
    let repr = obj.repr().map(|r| r.to_string()).unwrap_or_default();
    solidpend::scenario::excerpt(&repr, solidpend::scenario::EXCERPT_CHARS)
}

/// A JSON document as the dict (or list) `json.loads` makes of its text: the same values a
/// reader of the file the CLI writes gets.
pub(crate) fn json_to_py<'py>(
    py: Python<'py>,
    v: &serde_json::Value,
) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(v).expect("a serde_json::Value always serializes");
    py.import("json")?.call_method1("loads", (text,))
}

/// `solidpend.explain(scenario=None)`: the scenario as validated, its derived groups (with the
/// mode frequencies and resonance distances), `omega_n`, `big_omega` and every warning, as
/// `solidpend explain --format json` prints them; nothing runs.
#[pyfunction]
#[pyo3(signature = (scenario=None))]
fn explain<'py>(
    py: Python<'py>,
    scenario: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let given = source::scenario(py, scenario)?;
    json_to_py(py, &solidpend::render::explain::value(&given.scenario))
}

/// `solidpend.claims(file, jobs=None)`: judge a claims file's claims in each of its worlds; the
/// ledger as claims.json holds it.
#[pyfunction]
#[pyo3(signature = (file, jobs=None))]
fn claims<'py>(
    py: Python<'py>,
    file: std::path::PathBuf,
    jobs: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let pool = solidpend::analysis::pool(args::jobs(jobs)?, "jobs").map_err(input_error)?;
    let spec = work::detached(py, || lib_claims::read(&file))?.map_err(input_error)?;
    let ledger = work::detached(py, move || {
        pool.install(|| lib_claims::evaluate(spec, &|_| {}))
    })?;
    match ledger {
        Ok(ledger) => json_to_py(py, &solidpend::render::claims::json(&ledger)),
        Err(ClaimsError::Input(e)) => Err(input_error(e)),
        Err(ClaimsError::Solve(e)) => Err(run::SolverError::new_err(e.to_string())),
    }
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("InputError", py.get_type::<InputError>())?;
    m.add("SolverError", py.get_type::<run::SolverError>())?;
    m.add("OutputError", py.get_type::<OutputError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("library_version", solidpend::sweep::build())?;
    m.add_function(wrap_pyfunction!(explain, m)?)?;
    m.add_function(wrap_pyfunction!(run::run, m)?)?;
    m.add_function(wrap_pyfunction!(compare::compare, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(claims, m)?)?;
    m.add_class::<run::Run>()?;
    m.add_class::<source::Given>()?;
    Ok(())
}
