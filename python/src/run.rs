//! `solidpend.run`, and the [`Run`] it and `compare` return.
//!
//! A run's samples are collected column by column as the solvers make them (`kept`) and each
//! column is handed to numpy without a copy, read-only, because every call of
//! `Run.trajectory` returns the same arrays. A failed solver's samples before its failure are
//! kept too: `trajectory` returns them with a `RuntimeWarning` naming the failure, and
//! `trajectories` and `write` leave them out, as the CLI writes no CSV for a failed solver.
//! `Run.write` writes the report folder the CLI writes, its CSVs from those columns through
//! the CLI's own CSV writer, so the files are the same bytes.

use std::collections::BTreeMap;
use std::ffi::CString;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyRuntimeWarning};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use solidpend::analysis::{self, Analysis};
use solidpend::error::{InputError as LibInputError, SolveError};
use solidpend::output::{self, Kind};
use solidpend::render::{self, Invocation, csv::Csv};
use solidpend::scenario::{EXCERPT_CHARS, Scenario, excerpt};
use solidpend::solvers::{Sample, Samples};
use solidpend::spec::SolverId;

use crate::kept::{Columns, Kept, STATE_NAMES, arrays};
use crate::source::Given;
use crate::{args, input_error, source, work};

create_exception!(
    solidpend,
    SolverError,
    PyRuntimeError,
    "The reference failed, so nothing could be compared (as the CLI's exit code 1 with no \
     report). Any other solver's failure is reported in `Run.failed`, not raised."
);

/// A finished run: the analysis (what summary.json states), every output's arrays, and how it
/// was asked for.
#[pyclass(frozen, module = "solidpend")]
pub struct Run {
    analysis: Analysis,
    invocation: Invocation,
    /// Each output (a solver id, or `<id>.extrapolated`) and its dict of read-only arrays.
    trajectories: Vec<(String, Py<PyDict>)>,
    /// Each solver that failed, with its samples before the failure and the warning that
    /// `trajectory` gives with them.
    partial: Vec<(String, Py<PyDict>, CString)>,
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

    /// The complete outputs `trajectory` takes, the report's CSV files: every solver that ran,
    /// then `<id>.extrapolated` for each convergence study's Richardson extrapolation. (A
    /// failed solver's samples before its failure are taken by its id too: see `failed`.)
    #[getter]
    fn trajectories(&self) -> Vec<String> {
        self.trajectories.iter().map(|(n, _)| n.clone()).collect()
    }

    /// The samples of output `id` (a solver id, or `<id>.extrapolated`): a dict of 1-D
    /// float64 arrays `t` (s), `theta`, `phi` (rad), `theta_dot`, `phi_dot` (rad/s) and the
    /// solver's diagnostics, `tension` (N), `energy_residual` (J), `drift` (m) and `slack`
    /// (bool), whichever it provides. The arrays are read-only views of the run's own memory
    /// (no copy); every call returns the same ones. `numpy.array(a)` copies one to change it.
    /// A solver that failed gives its samples before the failure, with a `RuntimeWarning`
    /// saying where it failed (`formula-pole failed at t = 1 s: ...`).
    fn trajectory<'py>(&self, py: Python<'py>, id: &str) -> PyResult<Bound<'py, PyDict>> {
        if let Some((_, d)) = self.trajectories.iter().find(|(n, _)| n == id) {
            return d.bind(py).copy();
        }
        if let Some((_, d, warning)) = self.partial.iter().find(|(n, ..)| n == id) {
            let category = py.get_type::<PyRuntimeWarning>();
            PyErr::warn(py, category.as_any(), warning, 1)?;
            return d.bind(py).copy();
        }
        Err(input_error(LibInputError::Argument {
            message: format!(
                "trajectory(\"{}\"): no such output in scenario {}; it has {}",
                excerpt(id, EXCERPT_CHARS),
                self.analysis.scenario.name,
                self.trajectories
                    .iter()
                    .map(|(n, _)| n.as_str())
                    .chain(self.partial.iter().map(|(n, ..)| n.as_str()))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        }))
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

/// Prepares and executes `given` (everything refused before anything runs) into a [`Run`].
pub(crate) fn execute(
    py: Python<'_>,
    call: &str,
    given: Given,
    selection: Option<Vec<SolverId>>,
    convergence: Option<i64>,
    jobs: Option<usize>,
) -> PyResult<Run> {
    let pool = solidpend::analysis::pool(jobs, "jobs").map_err(input_error)?;
    let Given {
        scenario: sc,
        file: input,
    } = given;
    let sc = match convergence {
        None => sc,
        Some(1) => sc
            .with_convergence(None, "convergence")
            .map_err(input_error)?,
        Some(n) => sc
            .with_convergence(Some(n), "convergence")
            .map_err(input_error)?,
    };
    let invocation = invocation(call, &sc);
    // Newton shooting for a periodic orbit can take a while: Ctrl-C is honoured.
    let prepared = work::detached(py, || {
        analysis::prepare_as(sc, selection.as_deref(), "solvers")
    })?
    .map_err(input_error)?;
    let kept = Kept::new(prepared.scenario.time.n_samples());
    let result: Result<Analysis, SolveError> = work::detached(py, || {
        pool.install(|| analysis::execute(prepared, &|_| {}, &kept))
    })?;
    let analysis = result.map_err(|e| SolverError::new_err(e.to_string()))?;
    let summary = String::from_utf8(render::summary::render(&analysis)).expect("JSON is UTF-8");
    let (mut kept, discarded) = kept.into_parts();
    // In the order of the report's CSV files.
    let mut trajectories = Vec::new();
    for file in render::csv_names(&analysis) {
        let name = file.trim_end_matches(".csv").to_string();
        if let Some(c) = kept.remove(&name) {
            trajectories.push((name, arrays(py, c)?.unbind()));
        }
    }
    let partial = partial(py, &analysis, discarded)?;
    Ok(Run {
        analysis,
        invocation,
        trajectories,
        partial,
        summary,
        input,
    })
}

/// Each solver that failed, not only its convergence study (whose run is complete): its
/// samples before the failure (`discarded` by the analysis) and the warning they come with.
fn partial(
    py: Python<'_>,
    analysis: &Analysis,
    mut discarded: BTreeMap<String, Columns>,
) -> PyResult<Vec<(String, Py<PyDict>, CString)>> {
    let mut partial = Vec::new();
    for f in analysis
        .failed
        .iter()
        .filter(|f| analysis.find(f.solver).is_none())
    {
        let name = f.solver.to_string();
        let Some(c) = discarded.remove(&name) else {
            continue;
        };
        let held = match c.span() {
            (1, Some((t, _))) => format!("holds the one sample before the failure, t = {t} s"),
            (n, Some((first, last))) => {
                format!("holds the {n} samples before the failure, t = {first} to {last} s")
            }
            (_, None) => "is empty: it failed at the first sample".to_string(),
        };
        let warning = format!("{}; its trajectory {held}", f.sentence());
        let warning = CString::new(warning.replace('\0', "\\0")).expect("no NUL left");
        partial.push((name, arrays(py, c)?.unbind(), warning));
    }
    Ok(partial)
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
    let given = source::scenario(py, scenario)?;
    execute(py, "run", given, selection, convergence, jobs)
}
