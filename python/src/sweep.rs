//! `solidpend.sweep`: a sweep file's points run in memory, returned as points.csv's columns.

use std::path::PathBuf;
use std::sync::Mutex;
use std::sync::atomic::AtomicBool;

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use solidpend::sweep::{self as lib_sweep, Outcome, rows};

use crate::{input_error, work};

/// points.csv's columns that are text; `point` is an integer; every other column is a float
/// (NaN where the row measured nothing).
const TEXT: [&str; 3] = ["solver", "status", "message"];

/// `solidpend.sweep(sweep, jobs=None) -> dict`: every point of the sweep file run as
/// `solidpend sweep` runs it, as points.csv's columns: `point` (int64), one float64 array per
/// axis and group, `solver`, `status` and `message` (str arrays), the metrics and `steps`
/// (float64, NaN where the row measured none), in points.csv's row order (by point, then
/// solver). Nothing is written.
#[pyfunction]
#[pyo3(signature = (sweep, jobs=None))]
pub(crate) fn sweep<'py>(
    py: Python<'py>,
    sweep: PathBuf,
    jobs: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let pool = solidpend::analysis::pool(crate::args::jobs(jobs)?, "jobs").map_err(input_error)?;
    let plan = work::detached(py, || lib_sweep::read(&sweep).and_then(lib_sweep::plan))?
        .map_err(input_error)?;
    let text: Vec<u8> = work::detached(py, || {
        let indices: Vec<usize> = (1..=plan.sweep.len()).collect();
        let done = Mutex::new(Vec::<Outcome>::with_capacity(indices.len()));
        let stop = AtomicBool::new(false);
        pool.install(|| {
            lib_sweep::run(&plan, &indices, &stop, &|o| {
                done.lock().unwrap_or_else(|e| e.into_inner()).push(o);
            })
        });
        let mut done = done.into_inner().unwrap_or_else(|e| e.into_inner());
        // points.csv's order: by point; a point's rows in the order it made them.
        done.sort_by_key(|o| o.rows.first().map_or(0, |r| r.point));
        let mut text = rows::header_line(&plan.sweep);
        for o in &done {
            text.extend(rows::encode(&plan.sweep, &o.rows));
        }
        text
    })?;
    columns(py, &text)
}

/// points.csv's text as a dict of columns.
fn columns<'py>(py: Python<'py>, text: &[u8]) -> PyResult<Bound<'py, PyDict>> {
    let mut rdr = csv::Reader::from_reader(text);
    let header: Vec<String> = rdr
        .headers()
        .expect("points.csv has a header")
        .iter()
        .map(str::to_string)
        .collect();
    let mut fields: Vec<Vec<String>> = vec![Vec::new(); header.len()];
    for rec in rdr.records() {
        let rec = rec.expect("points.csv as written parses");
        for (column, f) in fields.iter_mut().zip(rec.iter()) {
            column.push(f.to_string());
        }
    }
    let numpy = py.import("numpy")?;
    let d = PyDict::new(py);
    for (name, column) in header.iter().zip(fields) {
        if TEXT.contains(&name.as_str()) {
            d.set_item(name, numpy.call_method1("array", (column, "str"))?)?;
        } else if name == "point" {
            let v: Vec<i64> = column
                .iter()
                .map(|f| f.parse().expect("a point is an integer"))
                .collect();
            d.set_item(name, PyArray1::from_vec(py, v))?;
        } else {
            let v: Vec<f64> = column
                .iter()
                .map(|f| {
                    if f.is_empty() {
                        f64::NAN
                    } else {
                        f.parse().expect("a number")
                    }
                })
                .collect();
            d.set_item(name, PyArray1::from_vec(py, v))?;
        }
    }
    Ok(d)
}
