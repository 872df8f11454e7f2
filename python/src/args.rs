//! The keyword arguments the functions share, checked as the CLI checks its flags and refused
//! with `InputError` naming the argument as the caller gave it (a clipped excerpt of it,
//! `crate::shown`): `jobs` and `convergence` take whatever `operator.index` takes (an int, a
//! numpy integer scalar or 0-d array) but not a bool (Python's, which it counts as an int, or
//! numpy's), `solvers` a list or tuple of ids (not one str, which Python would iterate letter
//! by letter).

use pyo3::prelude::*;
use pyo3::types::{PyBool, PyString};

use solidpend::error::InputError as LibInputError;
use solidpend::spec::SolverId;

use crate::{input_error, shown};

fn argument(message: String) -> PyErr {
    input_error(LibInputError::Argument { message })
}

/// Whether `obj` is a bool: Python's, or numpy's (`numpy.bool_`, named `bool` in numpy 2).
pub(crate) fn is_bool(obj: &Bound<'_, PyAny>) -> bool {
    obj.is_instance_of::<PyBool>()
        || obj
            .get_type()
            .name()
            .is_ok_and(|n| n == "bool" || n == "bool_")
}

/// A whole number given as `name` (what `operator.index` takes, but not a bool), or `None`.
fn whole(obj: Option<&Bound<'_, PyAny>>, name: &str, what: &str) -> PyResult<Option<i128>> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return Ok(None);
    };
    let refuse = || {
        argument(format!(
            "{name} = {}: must be a whole number ({what}) or None",
            shown(obj)
        ))
    };
    if is_bool(obj) {
        return Err(refuse());
    }
    let operator = obj.py().import("operator")?;
    let n = operator
        .call_method1("index", (obj,))
        .map_err(|_| refuse())?;
    // Beyond i128 is as refused as anything beyond the range the caller checks, on its side.
    Ok(Some(n.extract::<i128>().unwrap_or_else(|_| {
        if n.lt(0).unwrap_or(false) {
            i128::MIN
        } else {
            i128::MAX
        }
    })))
}

/// `jobs`: the worker threads; 0 and too many are refused by the library's pool, with its
/// messages (`jobs 0: at least one worker is needed`), a negative number as 0 is.
pub(crate) fn jobs(obj: Option<&Bound<'_, PyAny>>) -> PyResult<Option<usize>> {
    match whole(obj, "jobs", "of worker threads")? {
        None => Ok(None),
        Some(n) if n < 0 => Err(argument(format!("jobs {n}: at least one worker is needed"))),
        Some(n) => match usize::try_from(n) {
            Ok(n) => Ok(Some(n)),
            // More than usize holds: the pool's refusal of too many, with the number given.
            Err(_) => Err(input_error(solidpend::analysis::too_many_jobs(n, "jobs"))),
        },
    }
}

/// `convergence`: the levels of a study, checked by the scenario as `[convergence]` is and
/// named `convergence` there (a number beyond i64 is refused as i64's extremes are).
pub(crate) fn convergence(obj: Option<&Bound<'_, PyAny>>) -> PyResult<Option<i64>> {
    Ok(
        whole(obj, "convergence", "of levels, 3 to 6, or 1 for none")?
            .map(|n| i64::try_from(n).unwrap_or(if n < 0 { i64::MIN } else { i64::MAX })),
    )
}

/// `solvers`: a list or tuple of solver ids, with the CLI's message for an unknown one.
pub(crate) fn solvers(obj: Option<&Bound<'_, PyAny>>) -> PyResult<Option<Vec<SolverId>>> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return Ok(None);
    };
    if obj.is_instance_of::<PyString>() {
        return Err(argument(format!(
            "solvers = {}: a list of solver ids, such as [{}], not one str",
            shown(obj),
            shown(obj)
        )));
    }
    let items = obj.try_iter().map_err(|_| {
        argument(format!(
            "solvers = {}: a list of solver ids, such as [\"rk4\"]",
            shown(obj)
        ))
    })?;
    let mut ids = Vec::new();
    for item in items {
        let item = item?;
        let Ok(s) = item.cast::<PyString>() else {
            return Err(argument(format!(
                "solvers: {} is not a solver id (a str)",
                shown(&item)
            )));
        };
        let s = s.to_str()?;
        ids.push(s.parse::<SolverId>().map_err(|_| {
            argument(format!(
                "solvers: unknown solver `{}`; known solvers are {}",
                solidpend::scenario::excerpt(s, solidpend::scenario::EXCERPT_CHARS),
                SolverId::list()
            ))
        })?);
    }
    Ok(Some(ids))
}
