//! Validation of the solvers a user brings: `[solvers.formula.<name>]` (an analytic model as
//! expressions, compiled by [`crate::formula`] so that a syntax error, an unknown name or a
//! `let` cycle is refused here, naming the key path and the column) and
//! `[solvers.imported.<name>]` (a CSV file read, hashed, checked and put on the sample grid by
//! [`crate::import`], relative to the scenario file, before any solver runs).

use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::raw::{RawAngles, RawFormula, RawImported, RawTimeVar};
use super::rules::Check;
use super::text::{EXCERPT_CHARS, excerpt};
use crate::error::InputError;
use crate::formula::{Formula, Source};
use crate::import;
use crate::spec::{
    FormulaSpec, ImportSpec, Interpolation, Let, MAX_USER_NAME, SolverId, SolverSpec, TimeGrid,
    valid_user_name,
};

/// A compiler message is cut to this many characters (it may list every known name, about 200).
const MESSAGE_CHARS: usize = 600;

/// Two names of one kind that differ only in case would write files that collide on a
/// case-insensitive file system (`formula-x.csv`, `formula-X.csv`).
fn distinct_ignoring_case<'a>(
    c: &Check,
    table: &str,
    names: impl Iterator<Item = &'a String>,
) -> Result<(), InputError> {
    let mut seen: Vec<&str> = Vec::new();
    for n in names {
        if let Some(other) = seen.iter().find(|o| o.eq_ignore_ascii_case(n)) {
            return Err(c.invalid(
                &format!("solvers.{table}"),
                format!("{n:?}"),
                format!(
                    "differs from {other:?} only in case: their files would collide on a \
                     case-insensitive file system; rename one"
                ),
            ));
        }
        seen.push(n);
    }
    Ok(())
}

/// A name under `[solvers.formula]` or `[solvers.imported]` that cannot make an id.
fn name(c: &Check, table: &str, name: &str) -> Result<(), InputError> {
    if valid_user_name(name) {
        Ok(())
    } else {
        Err(c.invalid(
            &format!("solvers.{table}"),
            format!("{name:?}"),
            format!(
                "a name must be 1 to {MAX_USER_NAME} ASCII letters, digits, `-` or `_` (it \
                 makes the id `{table}-<name>` and file names)"
            ),
        ))
    }
}

/// Every formula, compiled once to check it; the spec keeps the text.
pub(super) fn formulas(
    c: &Check,
    raw: &std::collections::BTreeMap<String, RawFormula>,
) -> Result<Vec<SolverSpec>, InputError> {
    let mut out = Vec::new();
    distinct_ignoring_case(c, "formula", raw.keys())?;
    for (n, f) in raw {
        name(c, "formula", n)?;
        let key = format!("solvers.formula.{n}");
        let lets = f.lets.0.clone();
        let source = Source {
            key: &key,
            theta: &f.theta,
            phi: &f.phi,
            theta_dot: f.theta_dot.as_deref(),
            phi_dot: f.phi_dot.as_deref(),
            lets: &lets,
        };
        if let Err(e) = Formula::compile(&source) {
            let expression = expression_at(f, &lets, &key, &e.key);
            // The compiler's messages name the column where they have one.
            let rule = match e.column {
                Some(col) if !e.message.contains("column") => {
                    format!("column {col}: {}", e.message)
                }
                _ => e.message,
            };
            // Quoted as every message quotes a file's text: clipped, control characters escaped.
            return Err(c.invalid(
                &e.key,
                format!("\"{}\"", excerpt(&expression, EXCERPT_CHARS)),
                excerpt(&rule, MESSAGE_CHARS),
            ));
        }
        out.push(SolverSpec::Formula(Arc::new(FormulaSpec {
            id: SolverId::formula(n),
            description: f.description.clone(),
            theta: f.theta.clone(),
            phi: f.phi.clone(),
            theta_dot: f.theta_dot.clone(),
            phi_dot: f.phi_dot.clone(),
            lets: lets
                .into_iter()
                .map(|(name, expression)| Let { name, expression })
                .collect(),
        })));
    }
    Ok(out)
}

/// The expression a compile error's key names, to quote it.
fn expression_at(f: &RawFormula, lets: &[(String, String)], key: &str, at: &str) -> String {
    let field = at.strip_prefix(key).unwrap_or(at).trim_start_matches('.');
    match field {
        "theta" => f.theta.clone(),
        "phi" => f.phi.clone(),
        "theta_dot" => f.theta_dot.clone().unwrap_or_default(),
        "phi_dot" => f.phi_dot.clone().unwrap_or_default(),
        other => other
            .strip_prefix("let.")
            .and_then(|n| lets.iter().find(|(k, _)| k == n))
            .map(|(_, v)| v.clone())
            .unwrap_or_default(),
    }
}

/// Every imported trajectory, read and put on `grid`; `omega` (rad/s) turns tau into t.
pub(super) fn imports(
    c: &Check,
    raw: &std::collections::BTreeMap<String, RawImported>,
    grid: TimeGrid,
    omega: f64,
) -> Result<Vec<SolverSpec>, InputError> {
    let mut out = Vec::new();
    distinct_ignoring_case(c, "imported", raw.keys())?;
    for (n, r) in raw {
        name(c, "imported", n)?;
        let key = format!("solvers.imported.{n}");
        let path = resolve(c.file, &r.csv);
        let time = r.time.unwrap_or(RawTimeVar::T);
        let angles = r.angles.unwrap_or(RawAngles::Rad);
        let cols = r.columns.as_ref();
        let pick = |given: Option<&Option<String>>, default: &str| {
            given
                .and_then(Clone::clone)
                .unwrap_or_else(|| default.to_string())
        };
        let (time_given, other_time) = match time {
            RawTimeVar::T => (cols.map(|c| &c.t), cols.and_then(|c| c.tau.as_ref())),
            RawTimeVar::Tau => (cols.map(|c| &c.tau), cols.and_then(|c| c.t.as_ref())),
        };
        if let Some(other) = other_time {
            let (k, v) = match time {
                RawTimeVar::T => ("tau", "t"),
                RawTimeVar::Tau => ("t", "tau"),
            };
            return Err(c.invalid(
                &format!("{key}.columns.{k}"),
                format!("{other:?}"),
                format!(
                    "names the {k} column, but {key}.time = \"{v}\"; rename the {v} column instead"
                ),
            ));
        }
        let columns = [
            pick(time_given, &time.to_string()),
            pick(cols.map(|c| &c.theta), "theta"),
            pick(cols.map(|c| &c.phi), "phi"),
            pick(cols.map(|c| &c.theta_dot), "theta_dot"),
            pick(cols.map(|c| &c.phi_dot), "phi_dot"),
        ];
        let time_name = match time {
            RawTimeVar::T => "t",
            RawTimeVar::Tau => "tau",
        };
        let quantities = [time_name, "theta", "phi", "theta_dot", "phi_dot"];
        for i in 1..columns.len() {
            if let Some(j) = (0..i).find(|&j| columns[j] == columns[i]) {
                return Err(c.invalid(
                    &format!("{key}.columns"),
                    format!("{:?}", columns[i]),
                    format!(
                        "is the column of both {} and {}: each quantity needs its own",
                        quantities[j], quantities[i]
                    ),
                ));
            }
        }
        let request = import::Request {
            path: &path,
            shown: &r.csv,
            key: &key,
            time: match time {
                RawTimeVar::T => import::TimeVar::T,
                RawTimeVar::Tau => import::TimeVar::Tau,
            },
            columns: import::Columns {
                time: &columns[0],
                theta: &columns[1],
                phi: &columns[2],
                theta_dot: &columns[3],
                phi_dot: &columns[4],
            },
            angles: match angles {
                RawAngles::Rad => import::Angles::Rad,
                RawAngles::Deg => import::Angles::Deg,
            },
            omega,
        };
        let got = import::load(&request, |k| grid.time(k), grid.n_samples()).map_err(|e| {
            InputError::Data {
                file: c.file.to_string(),
                key: format!("{key}.csv"),
                data: r.csv.clone(),
                at: match (e.line, e.column) {
                    (Some(l), Some(col)) => format!(":{l}:{col}"),
                    (Some(l), None) => format!(":{l}"),
                    _ => String::new(),
                },
                message: e.message,
            }
        })?;
        out.push(import_spec(
            n,
            r.csv.clone(),
            time.to_string(),
            angles.to_string(),
            columns,
            got,
        ));
    }
    Ok(out)
}

/// `csv` relative to the folder of the scenario file `file` (the working folder for the
/// embedded default, which names no file).
fn resolve(file: &str, csv: &str) -> PathBuf {
    let csv = Path::new(csv);
    if csv.is_absolute() || file.starts_with('<') {
        return csv.to_path_buf();
    }
    match Path::new(file).parent() {
        Some(dir) => dir.join(csv),
        None => csv.to_path_buf(),
    }
}

impl super::Scenario {
    /// Adds a trajectory held in memory as the imported solver `imported-<name>`, exactly as
    /// `[solvers.imported.<name>]` adds a file's (the Python binding's `compare`): the same
    /// name rules, the same checks and the same resampling onto the scenario's grid
    /// ([`import::from_arrays`]). `key` names the trajectory in messages
    /// (`trajectories["mine"]`); the spec's `file` is `shown`, the arrays' description.
    pub fn with_arrays(
        mut self,
        name: &str,
        key: &str,
        shown: &str,
        arrays: &import::Arrays,
        time: import::TimeVar,
        angles: import::Angles,
    ) -> Result<super::Scenario, InputError> {
        let file = self.source.clone();
        let c = Check { file: &file };
        if !valid_user_name(name) {
            return Err(c.invalid(
                key,
                format!("{name:?}"),
                format!(
                    "a name must be 1 to {MAX_USER_NAME} ASCII letters, digits, `-` or `_` (it \
                     makes the id `imported-<name>` and file names)"
                ),
            ));
        }
        if let Some(other) = self
            .solvers
            .iter()
            .filter_map(|s| match s {
                SolverSpec::Imported(i) => i.id.user_name(),
                _ => None,
            })
            .find(|o| o.eq_ignore_ascii_case(name))
        {
            return Err(c.invalid(
                key,
                format!("{name:?}"),
                format!(
                    "the solver `imported-{other}` is already imported: names that differ only \
                     in case would write colliding files; rename one"
                ),
            ));
        }
        let grid = self.time;
        let got = import::from_arrays(
            arrays,
            shown,
            time,
            angles,
            self.params.omega,
            |k| grid.time(k),
            grid.n_samples(),
        )
        .map_err(|e| c.invalid(key, shown, e.message))?;
        let time_name = match time {
            import::TimeVar::T => "t",
            import::TimeVar::Tau => "tau",
        };
        let angles_name = match angles {
            import::Angles::Rad => "rad",
            import::Angles::Deg => "deg",
        };
        let columns = [time_name, "theta", "phi", "theta_dot", "phi_dot"].map(String::from);
        self.solvers.push(import_spec(
            name,
            shown.to_string(),
            time_name.to_string(),
            angles_name.to_string(),
            columns,
            got,
        ));
        // In registry order, as validation leaves them.
        self.solvers.sort_by_key(|s| s.id());
        Ok(self)
    }
}

/// The solver `imported-<name>` of a trajectory `got` put on the grid, as read from `file`.
fn import_spec(
    name: &str,
    file: String,
    time: String,
    angles: String,
    columns: [String; 5],
    got: import::Imported,
) -> SolverSpec {
    SolverSpec::Imported(Arc::new(ImportSpec {
        id: SolverId::imported(name),
        file,
        sha256: got.sha256,
        bytes: got.bytes,
        rows: got.rows,
        time,
        angles,
        columns,
        rates_given: got.rates_given,
        interpolation: match got.method {
            import::Method::Exact => Interpolation::Exact,
            import::Method::Hermite => Interpolation::Hermite,
            import::Method::Spline => Interpolation::Spline,
        },
        estimate: got.estimate,
        estimate_method: got.estimate_method.to_string(),
        states: Arc::new(got.states),
    }))
}
