//! Where a scenario comes from: `None` (the embedded default, `paper-h200`), a path (a `str`
//! naming a file, or any `os.PathLike`), TOML text (a `str` holding a newline or an `=`), or a
//! dict of the TOML's tables (turned into TOML text, then read as a file's text is). Text and
//! dicts are named `<string>` and `<dict>` in messages; a relative path inside them (an
//! imported CSV) is relative to the working folder, as for the embedded default.

use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

use solidpend::error::InputError as LibInputError;
use solidpend::scenario::Scenario;

use crate::input_error;

/// The name a scenario given as text or a dict takes when it sets none.
pub(crate) const DEFAULT_NAME: &str = "scenario";

/// Whether a `str` is TOML text rather than a path: a path has no newline and no `=`.
pub(crate) fn is_text(s: &str) -> bool {
    s.contains('\n') || s.contains('=')
}

/// The validated scenario `obj` names, holds or describes.
pub(crate) fn scenario(py: Python<'_>, obj: Option<&Bound<'_, PyAny>>) -> PyResult<Scenario> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return Ok(Scenario::embedded_default());
    };
    let parsed = if let Ok(d) = obj.cast::<PyDict>() {
        let text = dict_to_toml(d)?;
        py.detach(|| Scenario::parse(&text, "<dict>", Some(DEFAULT_NAME)))
    } else if let Ok(s) = obj.cast::<PyString>() {
        let s = s.to_str()?.to_string();
        if is_text(&s) {
            py.detach(|| Scenario::parse(&s, "<string>", Some(DEFAULT_NAME)))
        } else {
            py.detach(|| Scenario::load(std::path::Path::new(&s)))
        }
    } else if let Ok(path) = obj.extract::<std::path::PathBuf>() {
        py.detach(|| Scenario::load(&path))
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
    let table = table(d, "")?;
    toml::to_string(&table).map_err(|e| {
        input_error(LibInputError::Argument {
            message: format!("<dict>: cannot be written as TOML: {e}"),
        })
    })
}

fn table(d: &Bound<'_, PyDict>, prefix: &str) -> PyResult<toml::Table> {
    let mut t = toml::Table::new();
    for (k, v) in d.iter() {
        let key: String = k.extract().map_err(|_| {
            refuse(
                prefix,
                &k.repr().map(|r| r.to_string()).unwrap_or_default(),
                "a key must be a str",
            )
        })?;
        let path = if prefix.is_empty() {
            key.clone()
        } else {
            format!("{prefix}.{key}")
        };
        t.insert(key, value(&v, &path)?);
    }
    Ok(t)
}

fn value(v: &Bound<'_, PyAny>, path: &str) -> PyResult<toml::Value> {
    Ok(if v.is_instance_of::<PyBool>() {
        toml::Value::Boolean(v.extract()?)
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
        toml::Value::Table(table(d, path)?)
    } else if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let mut items = Vec::new();
        for (i, item) in v.try_iter()?.enumerate() {
            items.push(value(&item?, &format!("{path}[{i}]"))?);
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
