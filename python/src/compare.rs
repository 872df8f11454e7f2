//! `solidpend.compare`: the user's arrays, each run as the imported solver `imported-<name>`
//! through `Scenario::with_arrays` and `import::from_arrays`, the checks, unit conversions and
//! resampling of a CSV file's import. A trajectory dict holds a time (`t` or `tau`), `theta`,
//! `phi`, optionally both rates and `angles`; the diagnostics a `Run.trajectory` also holds
//! (`tension`, `energy_residual`, `drift`, `slack`) are ignored, unread, as an imported file's
//! other columns are (`import::read` keeps only the time, angle and rate columns), so a run's
//! own trajectory passes back as it is. Any other key is refused, as a likely typo.

use numpy::PyReadonlyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use solidpend::error::InputError as LibInputError;
use solidpend::import::{Angles, Arrays, TimeVar};
use solidpend::scenario::Scenario;
use solidpend::spec::SolverId;

use crate::run::{Run, execute};
use crate::{args, input_error, shown, source, work};

/// The keys a trajectory dict of `compare` may have.
const TRAJECTORY_KEYS: [&str; 7] = ["t", "tau", "theta", "phi", "theta_dot", "phi_dot", "angles"];

/// The keys of a `Run.trajectory` beyond the state, ignored: a solidpend CSV's diagnostic
/// columns, which the CSV door ignores as it does any column it does not use.
const IGNORED_KEYS: [&str; 4] = ["tension", "energy_residual", "drift", "slack"];

/// Every refusal names the scenario, the trajectory's key and the value, as a file's do.
struct Refuse<'a> {
    file: &'a str,
}

impl Refuse<'_> {
    fn at(&self, key: &str, value: String, rule: &str) -> PyErr {
        input_error(LibInputError::Invalid {
            file: self.file.to_string(),
            key: key.to_string(),
            value,
            rule: rule.to_string(),
        })
    }
}

/// `solidpend.compare(scenario, trajectories, solvers=None, convergence=None, jobs=None) ->
/// Run`: each trajectory (`{"t": ..., "theta": ..., "phi": ...}`, optionally `theta_dot`,
/// `phi_dot`, `tau` instead of `t`, `"angles": "deg"`) run as the imported solver
/// `imported-<name>`, exactly as `[solvers.imported.<name>]` imports a CSV file.
#[pyfunction]
#[pyo3(signature = (scenario, trajectories, solvers=None, convergence=None, jobs=None))]
pub(crate) fn compare(
    py: Python<'_>,
    scenario: Option<&Bound<'_, PyAny>>,
    trajectories: &Bound<'_, PyDict>,
    solvers: Option<&Bound<'_, PyAny>>,
    convergence: Option<&Bound<'_, PyAny>>,
    jobs: Option<&Bound<'_, PyAny>>,
) -> PyResult<Run> {
    let mut selection = args::solvers(solvers)?;
    let (convergence, jobs) = (args::convergence(convergence)?, args::jobs(jobs)?);
    let mut given = source::scenario(py, scenario)?;
    let file = given.scenario.source.clone();
    let refuse = Refuse { file: &file };
    if trajectories.is_empty() {
        return Err(refuse.at(
            "trajectories",
            "{}".into(),
            "give at least one, as {\"name\": {\"t\": ..., \"theta\": ..., \"phi\": ...}}",
        ));
    }
    for (name, t) in trajectories.iter() {
        let Ok(name) = name.extract::<String>() else {
            return Err(refuse.at("trajectories", shown(&name), "a name must be a str"));
        };
        let key = format!("trajectories[{name:?}]");
        let t = t.cast::<PyDict>().map_err(|_| {
            refuse.at(
                &key,
                shown(&t),
                "must be a dict of arrays, {\"t\": ..., \"theta\": ..., \"phi\": ...}",
            )
        })?;
        given.scenario = import(py, given.scenario, &name, &key, t, &refuse)?;
        if let Some(sel) = selection.as_mut() {
            sel.push(SolverId::imported(&name));
        }
    }
    execute(py, "compare", given, selection, convergence, jobs)
}

/// `sc` with the trajectory `t` of `name` (given as `key`) imported.
fn import(
    py: Python<'_>,
    sc: Scenario,
    name: &str,
    key: &str,
    t: &Bound<'_, PyDict>,
    refuse: &Refuse,
) -> PyResult<Scenario> {
    check_keys(t, key, refuse)?;
    let numpy = py.import("numpy")?;
    let column = |k: &str| column(&numpy, t, key, k, refuse);
    let (time, time_var) = match (column("t")?, column("tau")?) {
        (Some(_), Some(_)) => {
            return Err(refuse.at(key, "{...}".into(), "gives both t and tau; give one"));
        }
        (Some(t), None) => (t, TimeVar::T),
        (None, Some(tau)) => (tau, TimeVar::Tau),
        (None, None) => {
            return Err(refuse.at(
                key,
                "{...}".into(),
                "needs a time array, t (s) or tau (rad)",
            ));
        }
    };
    let need =
        |k: &str| column(k)?.ok_or_else(|| refuse.at(key, "{...}".into(), &format!("needs {k}")));
    let (theta, phi) = (need("theta")?, need("phi")?);
    let rates = match (column("theta_dot")?, column("phi_dot")?) {
        (Some(a), Some(b)) => Some([a, b]),
        (None, None) => None,
        _ => {
            return Err(refuse.at(
                key,
                "{...}".into(),
                "gives one rate without the other: give theta_dot and phi_dot, or neither",
            ));
        }
    };
    let angles = match t.get_item("angles")? {
        None => Angles::Rad,
        Some(a) => match a.extract::<String>().ok().as_deref() {
            Some("rad") => Angles::Rad,
            Some("deg") => Angles::Deg,
            _ => {
                return Err(refuse.at(
                    &format!("{key}.angles"),
                    shown(&a),
                    "expected \"rad\" or \"deg\"",
                ));
            }
        },
    };
    let arrays = Arrays {
        time: time.as_slice()?,
        theta: theta.as_slice()?,
        phi: phi.as_slice()?,
        rates: match &rates {
            Some([a, b]) => Some([a.as_slice()?, b.as_slice()?]),
            None => None,
        },
    };
    // Reading and resampling a long trajectory takes a while: off the GIL, Ctrl-C honoured.
    work::detached(py, || {
        sc.with_arrays(name, key, "<arrays>", &arrays, time_var, angles)
    })?
    .map_err(input_error)
}

/// Column `k` of trajectory `t` (given as `key`) as a 1-D float64 array, from anything numpy
/// reads as real numbers; `None` when the dict has no such key.
fn column<'py>(
    numpy: &Bound<'py, PyModule>,
    t: &Bound<'py, PyDict>,
    key: &str,
    k: &str,
    refuse: &Refuse,
) -> PyResult<Option<PyReadonlyArray1<'py, f64>>> {
    let Some(v) = t.get_item(k)? else {
        return Ok(None);
    };
    let at = format!("{key}.{k}");
    let a = numpy
        .call_method1("asarray", (&v,))
        .map_err(|e| refuse.at(&at, shown(&v), &format!("not an array of numbers: {e}")))?;
    let kind: String = a.getattr("dtype")?.getattr("kind")?.extract()?;
    if !matches!(kind.as_str(), "f" | "i" | "u") {
        let dtype = a.getattr("dtype")?.str()?.to_string();
        return Err(refuse.at(
            &at,
            shown(&v),
            &format!("must be an array of real numbers, not of {dtype}"),
        ));
    }
    let a = numpy.call_method1("ascontiguousarray", (a, "float64"))?;
    a.extract::<PyReadonlyArray1<f64>>()
        .map(Some)
        .map_err(|_| refuse.at(&at, shown(&v), "must be one-dimensional"))
}

/// Refuses a key of trajectory `t` (given as `key`) that is neither read nor ignored.
fn check_keys(t: &Bound<'_, PyDict>, key: &str, refuse: &Refuse) -> PyResult<()> {
    for k in t.keys() {
        let known = k.extract::<String>().is_ok_and(|k| {
            TRAJECTORY_KEYS.contains(&k.as_str()) || IGNORED_KEYS.contains(&k.as_str())
        });
        if !known {
            return Err(refuse.at(
                key,
                shown(&k),
                &format!(
                    "is not a key of a trajectory; the keys are {} (and a run's diagnostics, {}, \
                     ignored as an imported file's other columns are)",
                    TRAJECTORY_KEYS.join(", "),
                    IGNORED_KEYS.join(", ")
                ),
            ));
        }
    }
    Ok(())
}
