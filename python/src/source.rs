//! Where a scenario comes from: `None` (the embedded default, `paper-h200`), a path (any
//! `os.PathLike`, or a `str` that names an existing file or holds no newline and no `=`), TOML
//! text (any other `str`), or a dict of the TOML's tables (turned into TOML text, then read as a
//! file's text is; nested at most [`MAX_DEPTH`] deep, so a dict that contains itself is
//! refused rather than followed). Text and
//! dicts are named `<string>` and `<dict>` in messages; a relative path inside them (an
//! imported CSV) is relative to the working folder, as for the embedded default.

use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

use solidpend::error::InputError as LibInputError;
use solidpend::scenario::Scenario;

use crate::{input_error, work};

/// The name a scenario given as text or a dict takes when it sets none.
pub(crate) const DEFAULT_NAME: &str = "scenario";

/// How deep a dict scenario's tables and arrays may nest: a scenario's deepest key is three
/// tables down (`solvers.formula.<name>.let`), so 64 is far beyond any scenario and far short of
/// the native stack's limit.
pub(crate) const MAX_DEPTH: usize = 64;

/// Whether a `str` is TOML text rather than a path: not the name of an existing file, and
/// holding a newline or an `=` (which no TOML document lacks and few paths have).
pub(crate) fn is_text(s: &str) -> bool {
    (s.contains('\n') || s.contains('=')) && !std::path::Path::new(s).is_file()
}

/// The validated scenario `obj` names, holds or describes.
pub(crate) fn scenario(py: Python<'_>, obj: Option<&Bound<'_, PyAny>>) -> PyResult<Scenario> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return Ok(Scenario::embedded_default());
    };
    // Validation reads the files a scenario imports: long enough to want Ctrl-C.
    let parsed = if let Ok(d) = obj.cast::<PyDict>() {
        let text = dict_to_toml(d)?;
        work::detached(py, || Scenario::parse(&text, "<dict>", Some(DEFAULT_NAME)))?
    } else if let Ok(s) = obj.cast::<PyString>() {
        let s = s.to_str()?.to_string();
        if is_text(&s) {
            work::detached(py, || Scenario::parse(&s, "<string>", Some(DEFAULT_NAME)))?
        } else {
            work::detached(py, || Scenario::load(std::path::Path::new(&s)))?
        }
    } else if let Ok(path) = obj.extract::<std::path::PathBuf>() {
        work::detached(py, || Scenario::load(&path))?
    } else {
        return Err(input_error(LibInputError::Argument {
            message: format!(
                "scenario = {}: expected a path, TOML text or a dict of the scenario's tables",
                obj.repr()?
            ),
        }));
    };
    parsed.map_err(input_error)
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
    let numpy_bool = v
        .get_type()
        .name()
        .is_ok_and(|n| n == "bool" || n == "bool_");
    Ok(if v.is_instance_of::<PyBool>() || numpy_bool {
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
