//! Where a scenario comes from: `None` (the embedded default, `paper-h200`), a path (every
//! `str`, and any `os.PathLike`), a dict of the TOML's tables (turned into TOML text, then read
//! as a file's text is; nested at most [`MAX_DEPTH`] deep, so a dict that contains itself is
//! refused rather than followed), or a [`Given`] scenario, `solidpend.Scenario`, whose
//! `from_toml` is the one door for TOML text. Every function that takes a scenario takes all
//! of these. Text and dicts are named `<string>` and `<dict>` in messages; a relative path
//! inside them (an imported CSV) is relative to the working folder, as for the embedded
//! default. Anything else (bytes among them) is refused quoting a clipped, escaped excerpt of
//! it (`crate::shown`), never the whole value.

use std::path::{Path, PathBuf};

use pyo3::prelude::*;
use pyo3::types::{PyByteArray, PyBytes, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

use solidpend::error::InputError as LibInputError;
use solidpend::scenario::{EXCERPT_CHARS, Scenario, excerpt};

use crate::{input_error, shown, work};

/// The name a scenario given as text or a dict takes when it sets none.
pub(crate) const DEFAULT_NAME: &str = "scenario";

/// How deep a dict scenario's tables and arrays may nest: a scenario's deepest key is three
/// tables down (`solvers.formula.<name>.let`), so 64 is far beyond any scenario and far short of
/// the native stack's limit.
pub(crate) const MAX_DEPTH: usize = 64;

/// What a `str` that could not be read as a path is told when it looks like the TOML text
/// the binding once read from a `str` (it holds a newline or an `=`).
const TEXT_DOOR: &str =
    "a str is always a path: give TOML text as solidpend.Scenario.from_toml(text)";

/// `solidpend.Scenario`: a scenario read and validated once (its imported files read then),
/// to pass to `explain`, `run` or `compare` as any other source is. `Scenario(source)` takes
/// what those functions take; `Scenario.from_toml(text)` reads TOML text.
#[pyclass(frozen, module = "solidpend", name = "Scenario")]
#[derive(Clone)]
pub(crate) struct Given {
    pub(crate) scenario: Scenario,
    /// The file it was read from, made absolute when it was read (an `os.chdir` later does
    /// not change which file `Run.write` protects); `None` for text, a dict or the default.
    pub(crate) file: Option<PathBuf>,
}

#[pymethods]
impl Given {
    #[new]
    #[pyo3(signature = (source=None))]
    fn new(py: Python<'_>, source: Option<&Bound<'_, PyAny>>) -> PyResult<Given> {
        scenario(py, source)
    }

    /// The scenario in TOML text, named `<string>` in messages.
    #[staticmethod]
    fn from_toml(py: Python<'_>, text: &Bound<'_, PyAny>) -> PyResult<Given> {
        let Ok(text) = text.cast::<PyString>() else {
            return Err(refused("text", text, "must be a str of TOML text"));
        };
        let text = text.to_str()?.to_string();
        let parsed = work::detached(py, || {
            Scenario::parse(&text, "<string>", Some(DEFAULT_NAME))
        })?;
        Ok(Given {
            scenario: parsed.map_err(input_error)?,
            file: None,
        })
    }

    /// The scenario's name: `Run.write` makes `<out>/<name>`.
    #[getter]
    fn name(&self) -> &str {
        &self.scenario.name
    }

    /// Where it came from, as messages name it: the path as given, `<string>`, `<dict>` or the
    /// embedded default's label.
    #[getter]
    fn source(&self) -> &str {
        &self.scenario.source
    }

    fn __repr__(&self) -> String {
        format!(
            "<solidpend.Scenario {} from {}>",
            self.scenario.name,
            excerpt(&self.scenario.source, EXCERPT_CHARS)
        )
    }
}

/// The refusal of `obj` given as argument `name`, quoting a clipped excerpt of it; bytes are
/// told how to give what they most likely hold.
fn refused(name: &str, obj: &Bound<'_, PyAny>, rule: &str) -> PyErr {
    let bytes = obj.is_instance_of::<PyBytes>() || obj.is_instance_of::<PyByteArray>();
    let rule = if bytes {
        "bytes are neither a path nor text: give TOML text as \
         solidpend.Scenario.from_toml(data.decode()), or a path as a str or os.PathLike"
    } else {
        rule
    };
    input_error(LibInputError::Argument {
        message: format!("{name} = {}: {rule}", shown(obj)),
    })
}

/// The validated scenario `obj` names, holds or describes.
pub(crate) fn scenario(py: Python<'_>, obj: Option<&Bound<'_, PyAny>>) -> PyResult<Given> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return Ok(Given {
            scenario: Scenario::embedded_default(),
            file: None,
        });
    };
    if let Ok(given) = obj.cast::<Given>() {
        return Ok(given.get().clone());
    }
    // Validation reads the files a scenario imports: long enough to want Ctrl-C.
    if let Ok(d) = obj.cast::<PyDict>() {
        let text = dict_to_toml(d)?;
        let parsed = work::detached(py, || Scenario::parse(&text, "<dict>", Some(DEFAULT_NAME)))?;
        return Ok(Given {
            scenario: parsed.map_err(input_error)?,
            file: None,
        });
    }
    let (path, from_str) = if let Ok(s) = obj.cast::<PyString>() {
        (PathBuf::from(s.to_str()?), true)
    } else if obj.is_instance_of::<PyBytes>() {
        // `os.fspath` would take bytes as a path; they are far likelier a file's content.
        return Err(refused("scenario", obj, ""));
    } else if let Ok(path) = obj.extract::<PathBuf>() {
        (path, false)
    } else {
        return Err(refused(
            "scenario",
            obj,
            "expected a path (a str or os.PathLike), a dict of the scenario's tables, a \
             solidpend.Scenario (TOML text: Scenario.from_toml(text)) or None",
        ));
    };
    let loaded = work::detached(py, || Scenario::load(&path))?;
    let scenario = loaded.map_err(|e| match e {
        LibInputError::Read { source, .. } if from_str && looks_like_text(&path) => {
            // Text of many lines is quoted as a file's line is; a path of one is named whole.
            let s = path.to_string_lossy();
            let named = if s.contains('\n') {
                excerpt(&s, EXCERPT_CHARS)
            } else {
                s.into_owned()
            };
            input_error(LibInputError::Argument {
                message: format!("{named}: cannot read it: {source}; {TEXT_DOOR}"),
            })
        }
        e => input_error(e),
    })?;
    // Absolute now: a later `os.chdir` must not make `write` miss the file it protects.
    let file = std::path::absolute(&path).unwrap_or(path);
    Ok(Given {
        scenario,
        file: Some(file),
    })
}

/// Whether a path that could not be read holds a newline or an `=`, as TOML text does: what
/// the binding read as text before every `str` became a path.
fn looks_like_text(path: &Path) -> bool {
    let s = path.to_string_lossy();
    s.contains('\n') || s.contains('=')
}

/// A dict of TOML tables as TOML text. Values may be bool, int, float, str, lists, tuples and
/// dicts (numpy's scalars among them, through `float` and `int`); anything else is refused
/// naming its key path.
pub(crate) fn dict_to_toml(d: &Bound<'_, PyDict>) -> PyResult<String> {
    let table = table(d, "", 0)?;
    toml::to_string(&table).map_err(|e| {
        input_error(LibInputError::Argument {
            message: format!("<dict>: cannot be written as TOML: {e}"),
        })
    })
}

fn table(d: &Bound<'_, PyDict>, prefix: &str, depth: usize) -> PyResult<toml::Table> {
    let mut t = toml::Table::new();
    for (k, v) in d.iter() {
        let key: String = k.extract().map_err(|_| {
            let shown = k.repr().map(|r| r.to_string()).unwrap_or_default();
            refuse(
                &format!("{prefix}[{shown}]"),
                &v.repr().map(|r| r.to_string()).unwrap_or_default(),
                "a key must be a str",
            )
        })?;
        let path = if prefix.is_empty() {
            key.clone()
        } else {
            format!("{prefix}.{key}")
        };
        t.insert(key, value(&v, &path, depth)?);
    }
    Ok(t)
}

fn value(v: &Bound<'_, PyAny>, path: &str, depth: usize) -> PyResult<toml::Value> {
    let nested = v.is_instance_of::<PyDict>()
        || v.is_instance_of::<PyList>()
        || v.is_instance_of::<PyTuple>();
    if nested && depth >= MAX_DEPTH {
        return Err(refuse(
            path,
            "...",
            &format!(
                "nested more than {MAX_DEPTH} tables or arrays deep (a dict or list that \
                 contains itself?)"
            ),
        ));
    }
    Ok(if crate::args::is_bool(v) {
        toml::Value::Boolean(v.is_truthy()?)
    } else if v.is_instance_of::<PyInt>() {
        match v.extract::<i64>() {
            Ok(i) => toml::Value::Integer(i),
            Err(_) => {
                return Err(refuse(
                    path,
                    &v.repr()?.to_string(),
                    "does not fit TOML's 64-bit integers",
                ));
            }
        }
    } else if v.is_instance_of::<PyFloat>() {
        toml::Value::Float(v.extract()?)
    } else if let Ok(s) = v.cast::<PyString>() {
        toml::Value::String(s.to_str()?.to_string())
    } else if let Ok(d) = v.cast::<PyDict>() {
        toml::Value::Table(table(d, path, depth + 1)?)
    } else if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let mut items = Vec::new();
        for (i, item) in v.try_iter()?.enumerate() {
            items.push(value(&item?, &format!("{path}[{i}]"), depth + 1)?);
        }
        toml::Value::Array(items)
    } else if let Ok(i) = v.call_method0("__index__").and_then(|i| i.extract::<i64>()) {
        // numpy's integer scalars.
        toml::Value::Integer(i)
    } else if let Ok(x) = v.call_method0("__float__").and_then(|x| x.extract::<f64>()) {
        toml::Value::Float(x)
    } else {
        return Err(refuse(
            path,
            &v.repr()?.to_string(),
            "a TOML value must be a bool, int, float, str, list or dict",
        ));
    })
}

fn refuse(key: &str, value: &str, rule: &str) -> PyErr {
    input_error(LibInputError::Invalid {
        file: "<dict>".into(),
        key: key.into(),
        value: value.into(),
        rule: rule.into(),
    })
}
