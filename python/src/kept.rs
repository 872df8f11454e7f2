//! A run's outputs kept in memory, column by column, as the solvers make them: [`Kept`] is the
//! binding's `Streams` (each column reserved at the grid's length once, so it never grows by
//! copying), and [`arrays`] hands each column to numpy as it is (`PyArray1::from_vec`: numpy's
//! array points at the Rust buffer, no copy), read-only. An output the analysis discards (its
//! solver failed) is not dropped but set aside, its spare room given back: its samples before
//! the failure are what `Run.trajectory` gives for a failed solver.

use std::collections::BTreeMap;
use std::sync::Mutex;

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{IntoPyDict, PyDict};

use solidpend::analysis::Streams;
use solidpend::solvers::{Sample, Samples};

/// The column names of a trajectory dict, in the CSV's order.
pub(crate) const STATE_NAMES: [&str; 5] = ["t", "theta", "phi", "theta_dot", "phi_dot"];

/// One output's samples, column by column: t (s), theta, phi (rad), theta_dot, phi_dot
/// (rad/s), then the diagnostics the solver provides.
#[derive(Default)]
pub(crate) struct Columns {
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

    /// The samples held, without the room reserved for the rest of the grid.
    fn shrunk(mut self) -> Columns {
        self.t.shrink_to_fit();
        self.q.iter_mut().for_each(Vec::shrink_to_fit);
        for c in [
            &mut self.tension,
            &mut self.energy_residual,
            &mut self.drift,
        ] {
            c.iter_mut().for_each(Vec::shrink_to_fit);
        }
        self.slack.iter_mut().for_each(Vec::shrink_to_fit);
        self
    }

    /// How many samples it holds, and the times of its first and last.
    pub(crate) fn span(&self) -> (usize, Option<(f64, f64)>) {
        let ends = self.t.first().zip(self.t.last()).map(|(a, b)| (*a, *b));
        (self.t.len(), ends)
    }
}

/// Every output of a run, kept in memory as [`Columns`].
pub(crate) struct Kept {
    n_samples: usize,
    kept: Mutex<BTreeMap<String, Columns>>,
    /// The outputs the analysis discarded, as they stood when their solver failed.
    discarded: Mutex<BTreeMap<String, Columns>>,
}

impl Kept {
    /// Room for outputs of `n_samples` samples each.
    pub(crate) fn new(n_samples: usize) -> Kept {
        Kept {
            n_samples,
            kept: Mutex::new(BTreeMap::new()),
            discarded: Mutex::new(BTreeMap::new()),
        }
    }

    /// The complete outputs, and the discarded ones, by name.
    pub(crate) fn into_parts(self) -> (BTreeMap<String, Columns>, BTreeMap<String, Columns>) {
        let take =
            |m: Mutex<BTreeMap<String, Columns>>| m.into_inner().unwrap_or_else(|e| e.into_inner());
        (take(self.kept), take(self.discarded))
    }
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
    /// Set aside, not dropped: a failed solver's samples so far (its sink is closed before
    /// the analysis learns of the failure, so they are all here).
    fn discard(&self, name: &str) {
        let mut kept = self.kept.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(c) = kept.remove(name) {
            let mut discarded = self.discarded.lock().unwrap_or_else(|e| e.into_inner());
            // A solver that failed early holds a few samples in room for the whole grid.
            discarded.insert(name.to_string(), c.shrunk());
        }
    }
    /// An anonymous file in the system's temporary folder, as the library's `Collect` uses.
    fn scratch(&self) -> Option<std::fs::File> {
        tempfile::tempfile().ok()
    }
}

/// One output's columns as a dict of read-only numpy arrays, each owning its Rust buffer.
pub(crate) fn arrays<'py>(py: Python<'py>, c: Columns) -> PyResult<Bound<'py, PyDict>> {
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
