//! Importing a trajectory computed by another tool (MuJoCo, Chrono, NDSolve, a lab's
//! measurements) from a CSV file, to compare it with solidpend's reference on solidpend's
//! sample grid: [`load`] reads and validates the file (`read`), puts it on the grid and
//! estimates the interpolation error that costs (`resample`, over the not-a-knot spline of
//! `spline`, written here rather than taken from a crate: it is a few lines and its formulation
//! is stated where it is written).
//!
//! The file is a CSV with a header line naming its columns (any order, other columns ignored,
//! `#` lines skipped, spaces around fields trimmed): the time (t in s, or tau = w t in rad),
//! the string angle theta and the body angle phi, and optionally both rates theta_dot and
//! phi_dot. Angles are in the file's angle unit ([`Angles`]); the rates are derivatives with
//! respect to the file's time variable ([`TimeVar`]) in the file's angle unit: deg per tau
//! with `Tau` and `Deg`. Everything is converted to s, rad and rad/s as it is read.
//!
//! The file is streamed, never held whole: one reused `csv::ByteRecord`, every byte hashed
//! (SHA-256, so a report can name exactly the file it compared) and counted on the way, and
//! only the used columns kept, as `f64` vectors (40 bytes a row with rates).

mod arrays;
mod read;
mod resample;
mod spline;
#[cfg(test)]
mod tests;

use std::fmt;
use std::path::Path;

/// The file's time variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TimeVar {
    /// The time t, s.
    T,
    /// The dimensionless time tau = w t (rad): divided by w on reading; rates in d/dtau are
    /// multiplied by w.
    Tau,
}

/// The unit of the file's angles and rates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Angles {
    Rad,
    /// Degrees (rates in degrees per unit of the file's time variable): converted to radians.
    Deg,
}

/// The names of the columns in the file's header.
#[derive(Clone, Copy, Debug)]
pub struct Columns<'a> {
    /// The time, t or tau.
    pub time: &'a str,
    pub theta: &'a str,
    pub phi: &'a str,
    pub theta_dot: &'a str,
    pub phi_dot: &'a str,
}

impl Columns<'static> {
    /// The default names: `t` (or `tau`), `theta`, `phi`, `theta_dot`, `phi_dot`.
    pub fn defaults(time: TimeVar) -> Self {
        Columns {
            time: match time {
                TimeVar::T => "t",
                TimeVar::Tau => "tau",
            },
            theta: "theta",
            phi: "phi",
            theta_dot: "theta_dot",
            phi_dot: "phi_dot",
        }
    }
}

/// What to import and how to read it.
#[derive(Clone, Copy, Debug)]
pub struct Request<'a> {
    /// The file, already resolved (relative to the scenario file, by the caller).
    pub path: &'a Path,
    /// The path as the user wrote it: every message names the file by it.
    pub shown: &'a str,
    /// The TOML key prefix for messages (`solvers.imported.mujoco-rk4`): a missing column's
    /// message names `<key>.columns.<quantity>`.
    pub key: &'a str,
    pub time: TimeVar,
    /// Column names in the file for t-or-tau, theta, phi, theta_dot, phi_dot (the caller fills
    /// the defaults, [`Columns::defaults`]). The rates are optional: the rate columns are used
    /// only if both are in the header; one without the other is an error.
    pub columns: Columns<'a>,
    pub angles: Angles,
    /// w, rad/s: turns tau into t and d/dtau into d/dt (unused with [`TimeVar::T`]).
    pub omega: f64,
}

/// The largest file imported, bytes: 512 MiB. A 10^6-row file with five columns at full f64
/// precision (about 22 characters a field) is about 115 MB, so this admits such a run with 4x
/// to spare, while a path naming something else huge (a disk image, a log) is refused before it
/// is hashed and parsed for minutes. The memory held is 40 bytes a row with rates, 24 without
/// (about 2 GB for the densest file this size admits, five 1-character fields a row).
pub const MAX_BYTES: u64 = 512 << 20;

/// Why a file cannot be imported; `Display` is `file:line:col: message` (line and column
/// omitted when the fault has none).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ImportError {
    /// The file as the user wrote it.
    pub file: String,
    /// The 1-based file line (the header is line 1).
    pub line: Option<u64>,
    /// The 1-based field index in that line.
    pub column: Option<u64>,
    pub message: String,
}

impl fmt::Display for ImportError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:", self.file)?;
        if let Some(line) = self.line {
            write!(f, "{line}:")?;
            if let Some(column) = self.column {
                write!(f, "{column}:")?;
            }
        }
        write!(f, " {}", self.message)
    }
}

impl std::error::Error for ImportError {}

/// How the file's values were put on the grid.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Every grid time is a file time (to 1e-9 of the duration, 1e-12 s at t = 0): the values
    /// as they are; the rates the file's if given, else the spline's derivative there.
    Exact,
    /// Cubic Hermite for theta and phi with the file's rates; the rates by a not-a-knot spline
    /// of the rate columns.
    Hermite,
    /// A not-a-knot cubic spline of theta and phi; the rates its derivative.
    Spline,
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Method::Exact => "exact",
            Method::Hermite => "hermite",
            Method::Spline => "spline",
        })
    }
}

/// An imported trajectory, validated and on the grid: what the caller keeps.
#[derive(Clone, Debug)]
pub struct Imported {
    /// The SHA-256 of the file's bytes, lowercase hex.
    pub sha256: String,
    /// The file's size, bytes.
    pub bytes: u64,
    /// Its data rows.
    pub rows: u64,
    /// Whether it gave both rates.
    pub rates_given: bool,
    pub method: Method,
    /// On the grid: theta, phi (rad), theta_dot, phi_dot (rad/s).
    pub states: Vec<[f64; 4]>,
    /// The estimated largest absolute interpolation error on the grid of each quantity, in the
    /// order of `states` (0 where the file's values are used as they are).
    pub estimate: [f64; 4],
    /// One sentence saying how `estimate` was obtained.
    pub estimate_method: &'static str,
}

/// Reads, validates and resamples the file `req` names onto the `n_samples` grid times
/// `grid_times(k)` (increasing, from the run's start to its end). The file must cover them
/// (to 1e-9 of the duration at either end) with at least 4 rows.
pub fn load(
    req: &Request,
    grid_times: impl Fn(usize) -> f64,
    n_samples: usize,
) -> Result<Imported, ImportError> {
    let table = read::read(req)?;
    place(
        table,
        ("the file starts", "the file ends"),
        req.shown,
        req.time,
        req.omega,
        grid_times,
        n_samples,
    )
}

/// A trajectory held in memory (the Python binding's `compare`), column by column, in the
/// units of `time` and `angles` as a file's would be ([`Request`]); the rates optional, both or
/// neither.
#[derive(Clone, Copy, Debug)]
pub struct Arrays<'a> {
    pub time: &'a [f64],
    pub theta: &'a [f64],
    pub phi: &'a [f64],
    pub rates: Option<[&'a [f64]; 2]>,
}

/// [`load`] for a trajectory in memory: the same checks (finite values, strictly increasing
/// times, at least 4 of them, covering the run) and the same resampling. `shown` names the
/// trajectory in messages, which name a value by its column and 0-based index
/// (`theta[17]`). Its `sha256` is that of the columns' little-endian bytes, in the order time,
/// theta, phi (then theta_dot, phi_dot), and `bytes` their size: the same arrays give the same
/// hash.
pub fn from_arrays(
    arrays: &Arrays,
    shown: &str,
    time: TimeVar,
    angles: Angles,
    omega: f64,
    grid_times: impl Fn(usize) -> f64,
    n_samples: usize,
) -> Result<Imported, ImportError> {
    let table = arrays::read(arrays, shown, time, angles, omega)?;
    place(
        table,
        ("the arrays start", "the arrays end"),
        shown,
        time,
        omega,
        grid_times,
        n_samples,
    )
}

/// A read table checked against the run's span and put on its grid; `noun` is how messages
/// say that it starts and ends (`the file starts`, `the file ends`).
fn place(
    table: read::Table,
    noun: (&str, &str),
    shown: &str,
    time: TimeVar,
    omega: f64,
    grid_times: impl Fn(usize) -> f64,
    n_samples: usize,
) -> Result<Imported, ImportError> {
    let err = |line: Option<u64>, column: Option<u64>, message: String| ImportError {
        file: shown.to_string(),
        line,
        column,
        message,
    };
    let rows = table.t.len();
    if rows < 4 {
        return Err(err(
            None,
            None,
            format!(
                "{rows} data row{}; at least 4 are needed (a not-a-knot cubic spline has 4 \
                 coefficients an interval)",
                if rows == 1 { "" } else { "s" }
            ),
        ));
    }
    let (start, end) = match n_samples {
        0 => (0.0, 0.0),
        n => (grid_times(0), grid_times(n - 1)),
    };
    let tol = (1e-9 * (end - start)).max(1e-12);
    let (first, last) = (table.t[0], table.t[rows - 1]);
    let when = |t_s: f64| match time {
        TimeVar::T => format!("t = {t_s} s"),
        TimeVar::Tau => format!("tau = {} (t = {t_s} s)", t_s * omega),
    };
    let needs = format!("the run needs t = {start} s to {end} s (to {:.1e} s)", tol);
    if n_samples > 0 && first > start + tol {
        return Err(err(
            table.lines.map(|l| l.0),
            None,
            format!(
                "{} at {}, after the run's start: {needs}",
                noun.0,
                when(first)
            ),
        ));
    }
    if n_samples > 0 && last < end - tol {
        return Err(err(
            table.lines.map(|l| l.1),
            None,
            format!(
                "{} at {}, before the run's end: {needs}",
                noun.1,
                when(last)
            ),
        ));
    }
    let knots = resample::Knots {
        t: &table.t,
        angles: [&table.theta, &table.phi],
        rates: table
            .rates
            .as_ref()
            .map(|[a, b]| [a.as_slice(), b.as_slice()]),
    };
    let r = resample::resample(&knots, &grid_times, n_samples, tol);
    // Finite values can still interpolate to an overflow (a time of 1e155 s, cubed).
    const NAMES: [&str; 4] = ["theta", "phi", "theta_dot", "phi_dot"];
    if let Some((k, q)) = r
        .states
        .iter()
        .enumerate()
        .find_map(|(k, s)| s.iter().position(|v| !v.is_finite()).map(|q| (k, q)))
    {
        return Err(err(
            None,
            None,
            format!(
                "put on the sample grid, {} at t = {} s is {} (the file's values or spacing \
                 overflow double precision when interpolated)",
                NAMES[q],
                grid_times(k),
                r.states[k][q]
            ),
        ));
    }
    Ok(Imported {
        sha256: table.sha256,
        bytes: table.bytes,
        rows: rows as u64,
        rates_given: table.rates.is_some(),
        method: r.method,
        states: r.states,
        estimate: r.estimate,
        estimate_method: r.estimate_method,
    })
}
