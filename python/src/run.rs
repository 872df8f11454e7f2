//! `solidpend.run` and `solidpend.compare`, and the [`Run`] they return.
//!
//! A run's samples are collected column by column as the solvers make them ([`Kept`], each
//! column reserved at the grid's length once, so it never grows by copying) and each column
//! is handed to numpy as it is (`PyArray1::from_vec`: numpy's array points at the Rust
//! buffer, no copy), read-only, because every call of `Run.trajectory` returns the same
//! arrays. `Run.write` writes the report folder the CLI writes, its CSVs from those columns
//! through the CLI's own CSV writer, so the files are the same bytes.

use std::collections::BTreeMap;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::create_exception;
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::{IntoPyDict, PyDict, PyList};

use solidpend::analysis::{self, Analysis, Streams};
use solidpend::error::{InputError as LibInputError, SolveError};
use solidpend::import::{Angles, Arrays, TimeVar};
use solidpend::output::{self, Kind};
use solidpend::render::{self, Invocation, csv::Csv};
use solidpend::scenario::Scenario;
use solidpend::solvers::{Sample, Samples};
use solidpend::spec::SolverId;

use crate::{args, input_error, source, work};

create_exception!(
    solidpend,
    SolverError,
    PyRuntimeError,
    "The reference failed, so nothing could be compared (as the CLI's exit code 1 with no \
     report). Any other solver's failure is reported in `Run.failed`, not raised."
);

/// One output's samples, column by column: t (s), theta, phi (rad), theta_dot, phi_dot
/// (rad/s), then the diagnostics the solver provides.
#[derive(Default)]
struct Columns {
    t: Vec<f64>,
    q: [Vec<f64>; 4],
    tension: Option<Vec<f64>>,
    energy_residual: Option<Vec<f64>>,
    drift: Option<Vec<f64>>,
    slack: Option<Vec<bool>>,
}

impl Columns {
    fn with_capacity(n: usize) -> Columns {
        Columns {
            t: Vec::with_capacity(n),
            q: std::array::from_fn(|_| Vec::with_capacity(n)),
            ..Columns::default()
        }
    }
}

/// Every output of a run, kept in memory as [`Columns`].
struct Kept {
    n_samples: usize,
    kept: Mutex<BTreeMap<String, Columns>>,
}

struct Sink<'a> {
    into: &'a Kept,
    name: String,
    columns: Columns,
}

impl Samples for Sink<'_> {
    fn push(&mut self, s: &Sample) {
        let n = self.into.n_samples;
        let c = &mut self.columns;
        let first = c.t.is_empty();
        c.t.push(s.t);
        for (column, v) in c.q.iter_mut().zip(s.state) {
            column.push(v);
        }
        for (column, value) in [
            (&mut c.tension, s.tension),
            (&mut c.energy_residual, s.energy_residual),
            (&mut c.drift, s.drift),
        ] {
            if first && value.is_some() {
                *column = Some(Vec::with_capacity(n));
            }
            if let (Some(col), Some(v)) = (column.as_mut(), value) {
                col.push(v);
            }
        }
        if first && s.slack.is_some() {
            c.slack = Some(Vec::with_capacity(n));
        }
        if let (Some(col), Some(v)) = (c.slack.as_mut(), s.slack) {
            col.push(v);
        }
    }
}

impl Drop for Sink<'_> {
    fn drop(&mut self) {
        let mut kept = self.into.kept.lock().unwrap_or_else(|e| e.into_inner());
        kept.insert(
            std::mem::take(&mut self.name),
            std::mem::take(&mut self.columns),
        );
    }
}

impl Streams for Kept {
    fn open(&self, name: &str) -> Option<Box<dyn Samples + Send + '_>> {
        Some(Box::new(Sink {
            into: self,
            name: name.to_string(),
            columns: Columns::with_capacity(self.n_samples),
        }))
    }
    fn discard(&self, name: &str) {
        let mut kept = self.kept.lock().unwrap_or_else(|e| e.into_inner());
        kept.remove(name);
    }
    /// An anonymous file in the system's temporary folder, as the library's `Collect` uses.
    fn scratch(&self) -> Option<std::fs::File> {
        tempfile::tempfile().ok()
    }
}

/// The column names of a trajectory dict, in the CSV's order.
const STATE_NAMES: [&str; 5] = ["t", "theta", "phi", "theta_dot", "phi_dot"];

/// A finished run: the analysis (what summary.json states), every output's arrays, and how it
/// was asked for.
#[pyclass(frozen, module = "solidpend")]
pub struct Run {
    analysis: Analysis,
    invocation: Invocation,
    /// Each output (a solver id, or `<id>.extrapolated`) and its dict of read-only arrays.
    trajectories: Vec<(String, Py<PyDict>)>,
    /// summary.json's text.
    summary: String,
    /// The scenario file, when it came from one: `write` refuses to write over it.
    input: Option<PathBuf>,
}

#[pymethods]
impl Run {
    /// The scenario's name: the report folder `write` makes is `<out>/<name>`.
    #[getter]
    fn name(&self) -> &str {
        &self.analysis.scenario.name
    }

    /// summary.json's content as a dict (a new one at each call).
    #[getter]
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        py.import("json")?
            .call_method1("loads", (self.summary.as_str(),))
    }

    /// The ids of the solvers that ran, `reference` first, in the report's order.
    #[getter]
    fn solvers(&self) -> Vec<String> {
        self.analysis.runs().map(|r| r.id().to_string()).collect()
    }

    /// The solvers that failed: a list of dicts `{"solver", "t_s", "message", "sentence"}`.
    #[getter]
    fn failed<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let list = PyList::empty(py);
        for f in &self.analysis.failed {
            let d = PyDict::new(py);
            d.set_item("solver", f.solver.to_string())?;
            d.set_item("t_s", f.t_s)?;
            d.set_item("message", &f.message)?;
            d.set_item("sentence", f.sentence())?;
            list.append(d)?;
        }
        Ok(list)
    }

    /// The warnings' messages, as the CLI prints them after `warning: <name>: `.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.analysis
            .warnings
            .iter()
            .map(|w| w.message.clone())
            .collect()
    }

    /// The error table: a dict of columns `solver`, `quantity` (lists of str) and `max_abs`,
    /// `rms`, `relative` (float64 arrays), one row per compared solver and quantity, the
    /// values summary.json's `error_vs_reference` holds (rad, rad/s; relative: over the
    /// reference's amplitude). `pandas.DataFrame(run.errors)` makes it a table.
    #[getter]
    fn errors<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let summary: serde_json::Value =
            serde_json::from_str(&self.summary).expect("summary.json is JSON");
        let (mut solver, mut quantity) = (Vec::new(), Vec::new());
        let mut values: [Vec<f64>; 3] = Default::default();
        const METRICS: [&str; 3] = ["max_abs", "rms", "relative"];
        for s in summary["solvers"].as_array().into_iter().flatten() {
            let Some(errors) = s["error_vs_reference"].as_object() else {
                continue;
            };
            for q in &STATE_NAMES[1..] {
                solver.push(s["id"].as_str().unwrap_or_default().to_string());
                quantity.push(q.to_string());
                for (column, m) in values.iter_mut().zip(METRICS) {
                    // A NaN is written as null.
                    column.push(errors[*q][m].as_f64().unwrap_or(f64::NAN));
                }
            }
        }
        let d = PyDict::new(py);
        d.set_item("solver", solver)?;
        d.set_item("quantity", quantity)?;
        for (column, m) in values.into_iter().zip(METRICS) {
            d.set_item(m, PyArray1::from_vec(py, column))?;
        }
        Ok(d)
    }

    /// The names `trajectory` takes: every solver that ran, then `<id>.extrapolated` for each
    /// convergence study's Richardson extrapolation.
    #[getter]
    fn trajectories(&self) -> Vec<String> {
        self.trajectories.iter().map(|(n, _)| n.clone()).collect()
    }

    /// The samples of output `id` (a solver id, or `<id>.extrapolated`): a dict of 1-D
    /// float64 arrays `t` (s), `theta`, `phi` (rad), `theta_dot`, `phi_dot` (rad/s) and the
    /// solver's diagnostics, `tension` (N), `energy_residual` (J), `drift` (m) and `slack`
    /// (bool), whichever it provides. The arrays are read-only views of the run's own memory
    /// (no copy); every call returns the same ones. `numpy.array(a)` copies one to change it.
    fn trajectory<'py>(&self, py: Python<'py>, id: &str) -> PyResult<Bound<'py, PyDict>> {
        match self.trajectories.iter().find(|(n, _)| n == id) {
            Some((_, d)) => d.bind(py).copy(),
            None => Err(input_error(LibInputError::Argument {
                message: format!(
                    "trajectory({id:?}): no such output in scenario {}; it has {}",
                    self.analysis.scenario.name,
                    self.trajectories
                        .iter()
                        .map(|(n, _)| n.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            })),
        }
    }

    /// Writes the report folder `<out>/<name>` that `solidpend run` writes (the CSVs,
    /// summary.json, run.json, report.md, report.html and the figures), with the same
    /// refusals: only a folder solidpend made for a run report is replaced, atomically, never
    /// one holding the scenario file. Returns the folder's path.
    #[pyo3(signature = (out=None))]
    fn write(&self, py: Python<'_>, out: Option<PathBuf>) -> PyResult<String> {
        // `""` is the working folder, as `--out ""` is for the CLI's probe.
        let out = match out {
            None => PathBuf::from("reports"),
            Some(p) if p.as_os_str().is_empty() => PathBuf::from("."),
            Some(p) => p,
        };
        let name = self.analysis.scenario.name.clone();
        let folder = out.join(&name);
        let inputs: Vec<&Path> = self.input.iter().map(PathBuf::as_path).collect();
        output::check_writable(&out, "out")
            .and_then(|()| output::check_names(&out))
            .and_then(|()| output::check_folder(&folder, Kind::RunReport, &inputs).map(|_| ()))
            .map_err(input_error)?;
        // The arrays are borrowed here, with the GIL, as slices: they are read-only, so
        // nothing changes them while the writing thread reads them.
        let mut borrowed = Vec::new();
        for (n, d) in &self.trajectories {
            borrowed.push(Borrowed::of(n, d.bind(py))?);
        }
        let slices = borrowed
            .iter()
            .map(Borrowed::slices)
            .collect::<PyResult<Vec<_>>>()?;
        let files = render::scenario_files(&self.analysis, &self.invocation);
        let written = work::detached(py, || -> Result<PathBuf, solidpend::error::OutputError> {
            let staging = output::Staging::begin(&out, &name, Kind::RunReport)?;
            for out in &slices {
                write_csv(&staging, &folder, out)?;
            }
            staging.commit(&files)
        })?;
        let dir = written.map_err(|e| crate::OutputError::new_err(e.to_string()))?;
        Ok(dir.display().to_string())
    }

    fn __repr__(&self) -> String {
        let a = &self.analysis;
        format!(
            "<solidpend.Run {}: {} solvers ran, {} failed>",
            a.scenario.name,
            a.runs().count(),
            a.failed.len()
        )
    }
}

/// One output's arrays, borrowed (read-only) from its dict.
struct Borrowed<'py> {
    name: &'py str,
    cols: Vec<(&'static str, PyReadonlyArray1<'py, f64>)>,
    slack: Option<PyReadonlyArray1<'py, bool>>,
}

impl<'py> Borrowed<'py> {
    fn of(name: &'py str, d: &Bound<'py, PyDict>) -> PyResult<Borrowed<'py>> {
        let mut cols = Vec::new();
        for key in STATE_NAMES
            .iter()
            .chain(&["tension", "energy_residual", "drift"])
        {
            if let Some(a) = d.get_item(key)? {
                cols.push((*key, a.extract::<PyReadonlyArray1<f64>>()?));
            }
        }
        let slack = match d.get_item("slack")? {
            Some(a) => Some(a.extract::<PyReadonlyArray1<bool>>()?),
            None => None,
        };
        Ok(Borrowed { name, cols, slack })
    }

    fn slices(&self) -> PyResult<Slices<'_>> {
        Ok(Slices {
            name: self.name,
            cols: self
                .cols
                .iter()
                .map(|(k, a)| Ok((*k, a.as_slice()?)))
                .collect::<PyResult<_>>()?,
            slack: self.slack.as_ref().map(|a| a.as_slice()).transpose()?,
        })
    }
}

/// One output's columns as slices, for the writing thread.
struct Slices<'a> {
    name: &'a str,
    cols: Vec<(&'static str, &'a [f64])>,
    slack: Option<&'a [bool]>,
}

/// One output's CSV, through the CLI's writer, into the staging folder: the same bytes as
/// the file `solidpend run` streams. Checks for Ctrl-C at every sample.
fn write_csv(
    staging: &output::Staging,
    folder: &Path,
    out: &Slices,
) -> Result<(), solidpend::error::OutputError> {
    let (cols, slack) = (&out.cols, out.slack);
    let file = format!("{}.csv", out.name);
    let err = |source| solidpend::error::OutputError {
        path: folder.join(&file).display().to_string(),
        source,
    };
    let get = |key: &str| cols.iter().find(|(k, _)| *k == key).map(|(_, v)| *v);
    let state = |k: &str| get(k).expect("every trajectory dict has t and the four states");
    let t = state("t");
    let q = ["theta", "phi", "theta_dot", "phi_dot"].map(state);
    let (tension, energy, drift) = (get("tension"), get("energy_residual"), get("drift"));
    let mut csv = Csv::new(BufWriter::with_capacity(1 << 16, staging.create(&file)?));
    for k in 0..t.len() {
        solidpend::interrupt::check();
        csv.push(&Sample {
            k,
            t: t[k],
            state: [q[0][k], q[1][k], q[2][k], q[3][k]],
            tension: tension.map(|c| c[k]),
            energy_residual: energy.map(|c| c[k]),
            drift: drift.map(|c| c[k]),
            slack: slack.map(|c| c[k]),
        });
    }
    csv.finish()
        .and_then(|w| w.into_inner().map_err(|e| e.into_error()))
        .map(|_| ())
        .map_err(err)
}

/// How a run was asked for, for run.json.
fn invocation(call: &str, sc: &Scenario) -> Invocation {
    let now = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    Invocation {
        command: vec![
            "python".into(),
            format!("solidpend.{call}"),
            sc.source.clone(),
        ],
        started_utc: render::utc(now),
    }
}

/// Prepares and executes `sc` (everything refused before anything runs) into a [`Run`].
fn execute(
    py: Python<'_>,
    call: &str,
    sc: Scenario,
    selection: Option<Vec<SolverId>>,
    convergence: Option<i64>,
    jobs: Option<usize>,
) -> PyResult<Run> {
    let pool = solidpend::analysis::pool(jobs, "jobs").map_err(input_error)?;
    let sc = match convergence {
        None => sc,
        Some(1) => sc
            .with_convergence(None, "convergence")
            .map_err(input_error)?,
        Some(n) => sc
            .with_convergence(Some(n), "convergence")
            .map_err(input_error)?,
    };
    // Absolute now: a later `os.chdir` must not make `write` miss the file it protects.
    let input = (!sc.source.starts_with('<'))
        .then(|| std::path::absolute(&sc.source).unwrap_or_else(|_| PathBuf::from(&sc.source)));
    let invocation = invocation(call, &sc);
    // Newton shooting for a periodic orbit can take a while: Ctrl-C is honoured.
    let prepared = work::detached(py, || {
        analysis::prepare_as(sc, selection.as_deref(), "solvers")
    })?
    .map_err(input_error)?;
    let kept = Kept {
        n_samples: prepared.scenario.time.n_samples(),
        kept: Mutex::new(BTreeMap::new()),
    };
    let result: Result<Analysis, SolveError> = work::detached(py, || {
        pool.install(|| analysis::execute(prepared, &|_| {}, &kept))
    })?;
    let analysis = result.map_err(|e| SolverError::new_err(e.to_string()))?;
    let summary = String::from_utf8(render::summary::render(&analysis)).expect("JSON is UTF-8");
    let mut kept = kept.kept.into_inner().unwrap_or_else(|e| e.into_inner());
    // In the order of the report's CSV files.
    let mut trajectories = Vec::new();
    for file in render::csv_names(&analysis) {
        let name = file.trim_end_matches(".csv").to_string();
        if let Some(c) = kept.remove(&name) {
            trajectories.push((name, arrays(py, c)?.unbind()));
        }
    }
    Ok(Run {
        analysis,
        invocation,
        trajectories,
        summary,
        input,
    })
}

/// One output's columns as a dict of read-only numpy arrays, each owning its Rust buffer.
fn arrays<'py>(py: Python<'py>, c: Columns) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let readonly = |a: Bound<'py, PyAny>| -> PyResult<Bound<'py, PyAny>> {
        a.call_method("setflags", (), Some(&[("write", false)].into_py_dict(py)?))?;
        Ok(a)
    };
    let [theta, phi, theta_dot, phi_dot] = c.q;
    for (key, v) in STATE_NAMES
        .iter()
        .zip([c.t, theta, phi, theta_dot, phi_dot])
    {
        d.set_item(key, readonly(PyArray1::from_vec(py, v).into_any())?)?;
    }
    for (key, v) in [
        ("tension", c.tension),
        ("energy_residual", c.energy_residual),
        ("drift", c.drift),
    ] {
        if let Some(v) = v {
            d.set_item(key, readonly(PyArray1::from_vec(py, v).into_any())?)?;
        }
    }
    if let Some(v) = c.slack {
        d.set_item("slack", readonly(PyArray1::from_vec(py, v).into_any())?)?;
    }
    Ok(d)
}

/// `solidpend.run(scenario=None, solvers=None, convergence=None, jobs=None) -> Run`: what
/// `solidpend run` does for one scenario, kept in memory.
#[pyfunction]
#[pyo3(signature = (scenario=None, solvers=None, convergence=None, jobs=None))]
pub(crate) fn run(
    py: Python<'_>,
    scenario: Option<&Bound<'_, PyAny>>,
    solvers: Option<&Bound<'_, PyAny>>,
    convergence: Option<&Bound<'_, PyAny>>,
    jobs: Option<&Bound<'_, PyAny>>,
) -> PyResult<Run> {
    let selection = args::solvers(solvers)?;
    let (convergence, jobs) = (args::convergence(convergence)?, args::jobs(jobs)?);
    let sc = source::scenario(py, scenario)?;
    execute(py, "run", sc, selection, convergence, jobs)
}

/// The keys a trajectory dict of `compare` may have.
const TRAJECTORY_KEYS: [&str; 7] = ["t", "tau", "theta", "phi", "theta_dot", "phi_dot", "angles"];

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
    let mut sc = source::scenario(py, scenario)?;
    let file = sc.source.clone();
    // Every refusal names the scenario, the trajectory's key and the value, as a file's do.
    let refuse = |key: &str, value: String, rule: &str| {
        input_error(LibInputError::Invalid {
            file: file.clone(),
            key: key.to_string(),
            value,
            rule: rule.to_string(),
        })
    };
    if trajectories.is_empty() {
        return Err(refuse(
            "trajectories",
            "{}".into(),
            "give at least one, as {\"name\": {\"t\": ..., \"theta\": ..., \"phi\": ...}}",
        ));
    }
    let numpy = py.import("numpy")?;
    let repr = |v: &Bound<'_, PyAny>| {
        let r = v.repr().map(|r| r.to_string()).unwrap_or_default();
        if r.chars().count() > 60 {
            format!("{}...", r.chars().take(60).collect::<String>())
        } else {
            r
        }
    };
    for (name, t) in trajectories.iter() {
        let Ok(name) = name.extract::<String>() else {
            return Err(refuse("trajectories", repr(&name), "a name must be a str"));
        };
        let key = format!("trajectories[{name:?}]");
        let t = t.cast::<PyDict>().map_err(|_| {
            refuse(
                &key,
                repr(&t),
                "must be a dict of arrays, {\"t\": ..., \"theta\": ..., \"phi\": ...}",
            )
        })?;
        for k in t.keys() {
            if !k
                .extract::<String>()
                .is_ok_and(|k| TRAJECTORY_KEYS.contains(&k.as_str()))
            {
                return Err(refuse(
                    &key,
                    repr(&k),
                    &format!(
                        "is not a key of a trajectory; the keys are {}",
                        TRAJECTORY_KEYS.join(", ")
                    ),
                ));
            }
        }
        // Each column as a 1-D float64 array, from anything numpy reads as real numbers.
        let column = |k: &str| -> PyResult<Option<PyReadonlyArray1<'_, f64>>> {
            let Some(v) = t.get_item(k)? else {
                return Ok(None);
            };
            let at = format!("{key}.{k}");
            let a = numpy
                .call_method1("asarray", (&v,))
                .map_err(|e| refuse(&at, repr(&v), &format!("not an array of numbers: {e}")))?;
            let kind: String = a.getattr("dtype")?.getattr("kind")?.extract()?;
            if !matches!(kind.as_str(), "f" | "i" | "u") {
                let dtype = a.getattr("dtype")?.str()?.to_string();
                return Err(refuse(
                    &at,
                    repr(&v),
                    &format!("must be an array of real numbers, not of {dtype}"),
                ));
            }
            let a = numpy.call_method1("ascontiguousarray", (a, "float64"))?;
            a.extract::<PyReadonlyArray1<f64>>()
                .map(Some)
                .map_err(|_| refuse(&at, repr(&v), "must be one-dimensional"))
        };
        let (time, time_var) = match (column("t")?, column("tau")?) {
            (Some(_), Some(_)) => {
                return Err(refuse(
                    &key,
                    "{...}".into(),
                    "gives both t and tau; give one",
                ));
            }
            (Some(t), None) => (t, TimeVar::T),
            (None, Some(tau)) => (tau, TimeVar::Tau),
            (None, None) => {
                return Err(refuse(
                    &key,
                    "{...}".into(),
                    "needs a time array, t (s) or tau (rad)",
                ));
            }
        };
        let need =
            |k: &str| column(k)?.ok_or_else(|| refuse(&key, "{...}".into(), &format!("needs {k}")));
        let (theta, phi) = (need("theta")?, need("phi")?);
        let rates = match (column("theta_dot")?, column("phi_dot")?) {
            (Some(a), Some(b)) => Some([a, b]),
            (None, None) => None,
            _ => {
                return Err(refuse(
                    &key,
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
                    return Err(refuse(
                        &format!("{key}.angles"),
                        repr(&a),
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
        sc = work::detached(py, || {
            sc.with_arrays(&name, &key, "<arrays>", &arrays, time_var, angles)
        })?
        .map_err(input_error)?;
        if let Some(sel) = selection.as_mut() {
            sel.push(SolverId::imported(&name));
        }
    }
    execute(py, "compare", sc, selection, convergence, jobs)
}
