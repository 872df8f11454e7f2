//! Sweeps: one base scenario varied over one to three axes, every point run through the same
//! solvers and reduced to its error metrics against the reference, so that a map shows where
//! each solver and series holds. [`spec`] reads the sweep file, [`point`] builds each point's
//! scenario, [`evaluate`] runs one point into [`rows::Row`]s (a failing point is rows with a
//! status, never the end of the sweep), [`run`] runs points on a worker pool, and [`summary`]
//! reduces the rows to what a report states (counts, slopes, regions). No I/O here beyond
//! reading the input files; the caller journals the rows and writes the outputs.

pub mod check;
pub mod journal;
pub mod point;
pub mod rows;
pub mod spec;
pub mod summary;

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::analysis::{self, ReferenceRun};
use crate::error::InputError;
use crate::model::Groups;
use crate::spec::{SolverId, SolverSpec};

pub use point::{Base, Point};
pub use rows::{Row, RowErrors, Status, Timing};
pub use spec::{Axis, Group, Sweep, Target};

/// What a sweep was made from: the texts of the sweep file and of its base scenario, kept in
/// the output folder (`sweep.json`) so that a resumed or merged sweep can be checked against
/// the one that started, and rebuilt without the files.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Record {
    /// The build that started the sweep: rows from another build may differ, so a resume or a
    /// merge across builds is refused.
    pub solidpend: String,
    pub sweep_file: String,
    pub sweep_text: String,
    pub base_file: String,
    pub base_text: String,
}

/// This build: the version and, from a checkout, the git commit.
pub fn build() -> String {
    format!(
        "solidpend {} (commit {})",
        env!("CARGO_PKG_VERSION"),
        option_env!("SOLIDPEND_GIT_COMMIT").unwrap_or("unknown: not built from a checkout")
    )
}

/// A sweep with every point built and validated once. Points are not kept: a worker rebuilds
/// the one it runs (microseconds), so memory does not grow with the number of points beyond
/// eight bytes a point, the fingerprint of its groups that rows read back are checked against
/// (rebuilding every point again to check a journal would double the time a finish takes).
#[derive(Clone, Debug)]
pub struct Plan {
    pub sweep: Sweep,
    pub record: Record,
    base: Base,
    fingerprints: Vec<u64>,
}

impl Plan {
    /// The fingerprint ([`rows::groups_fingerprint`]) of point `index`'s groups (1-based).
    pub fn groups_fingerprint(&self, index: usize) -> u64 {
        self.fingerprints[index - 1]
    }

    /// The sweep's identity: a SHA-256 (hex) of the build, the sweep's text and its base's
    /// text, stamped beside every shard so that a merge refuses a shard of another sweep of
    /// the same name (another base, another build).
    pub fn identity(&self) -> String {
        identity(&self.record)
    }

    /// Point `index` (1-based), built again; `plan` validated it, so this cannot fail.
    pub fn point(&self, index: usize) -> Point {
        self.base
            .point(&self.sweep, &self.record.sweep_file, index)
            .expect("plan() built and validated every point")
    }
}

/// Reads a sweep file and its base scenario.
pub fn read(path: &Path) -> Result<Record, InputError> {
    let sweep_file = path.display().to_string();
    let sweep_text = crate::scenario::read_input(path)?;
    let raw = spec::parse(&sweep_text, &sweep_file)?;
    let base_path: PathBuf = path.parent().unwrap_or(Path::new("")).join(&raw.base);
    let base_file = base_path.display().to_string();
    let base_text = crate::scenario::read_input(&base_path).map_err(|e| InputError::Invalid {
        file: sweep_file.clone(),
        key: "base".into(),
        value: format!("{:?}", raw.base),
        rule: format!("cannot be read (relative to the sweep file): {e}"),
    })?;
    Ok(Record {
        solidpend: build(),
        sweep_file,
        sweep_text,
        base_file,
        base_text,
    })
}

/// Validates a sweep and builds every point: a point that breaks a rule refuses the sweep.
pub fn plan(record: Record) -> Result<Plan, InputError> {
    let file = &record.sweep_file;
    let stem = Path::new(file)
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned());
    let sweep = spec::validate(
        spec::parse(&record.sweep_text, file)?,
        file,
        stem.as_deref(),
    )?;
    let base = Base::new(&sweep, file, &record.base_text, &record.base_file)?;
    let mut fingerprints = Vec::with_capacity(sweep.len());
    for i in 1..=sweep.len() {
        let point = base.point(&sweep, file, i)?;
        fingerprints.push(rows::groups_fingerprint(
            &sweep,
            &group_values(point.groups()),
        ));
    }
    Ok(Plan {
        sweep,
        record,
        base,
        fingerprints,
    })
}

/// See [`Plan::identity`]; each text is length-prefixed so that no two records hash alike by
/// moving bytes from one text to the next.
pub fn identity(record: &Record) -> String {
    use sha2::Digest as _;
    let mut h = sha2::Sha256::new();
    for part in [&record.solidpend, &record.sweep_text, &record.base_text] {
        h.update((part.len() as u64).to_le_bytes());
        h.update(part.as_bytes());
    }
    h.finalize().iter().map(|b| format!("{b:02x}")).collect()
}

/// Whether two records make the same plan (the same build, file and texts), so that a
/// folder's record need not be planned again (every point built) to be compared.
pub fn same_sweep(a: &Record, b: &Record) -> bool {
    a == b
}

/// The first difference between the sweep that started a folder and this one, if any, named
/// as a user would look for it.
pub fn difference(started: &Plan, now: &Plan) -> Option<String> {
    let (a, b) = (&started.sweep, &now.sweep);
    if a.name != b.name {
        return Some(format!("name: was {:?}, now {:?}", a.name, b.name));
    }
    if a.solvers != b.solvers {
        return Some(format!("solvers: was {:?}, now {:?}", a.solvers, b.solvers));
    }
    if a.metric != b.metric {
        return Some(format!("metric: was {}, now {}", a.metric, b.metric));
    }
    if a.axes.len() != b.axes.len() {
        return Some(format!(
            "axes: was {} [[axis]] tables, now {}",
            a.axes.len(),
            b.axes.len()
        ));
    }
    for (i, (x, y)) in a.axes.iter().zip(&b.axes).enumerate() {
        if x != y {
            return Some(format!(
                "axis[{i}]: was `{}` = {:?}, now `{}` = {:?}",
                x.name, x.coords, y.name, y.coords
            ));
        }
    }
    if a.set != b.set {
        return Some("[set]: its keys or values changed".into());
    }
    if started.record.solidpend != now.record.solidpend {
        return Some(format!(
            "it was started by {}, and this is {}: rows from two builds may differ",
            started.record.solidpend, now.record.solidpend
        ));
    }
    if started.record.base_text != now.record.base_text {
        return Some(format!(
            "the base scenario {} changed since the sweep started",
            now.record.base_file
        ));
    }
    None
}

/// Which points a run covers: all, or shard `k` of `n` (1-based: points k, k+n, k+2n, ...).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shard {
    All,
    Of { k: usize, n: usize },
}

impl Shard {
    /// Whether 1-based `point` is one of this shard's (`k` and `n` are checked: 1 <= k <= n).
    pub fn contains(self, point: usize) -> bool {
        match self {
            Shard::All => true,
            Shard::Of { k, n } => (point - 1) % n == k - 1,
        }
    }

    /// How many of `total` points are this shard's, counted without listing them.
    pub fn count(self, total: usize) -> usize {
        match self {
            Shard::All => total,
            Shard::Of { k, .. } if k > total => 0,
            Shard::Of { k, n } => (total - k) / n + 1,
        }
    }
}

/// One finished point: its rows (in [`Sweep::row_solvers`] order) and timings.
#[derive(Clone, Debug)]
pub struct Outcome {
    pub rows: Vec<Row>,
    pub timings: Vec<Timing>,
}

fn group_values(g: &Groups) -> [f64; 7] {
    [
        g.eps,
        g.delta,
        g.sigma,
        g.mu,
        g.gamma,
        g.omega_n2,
        g.big_omega2,
    ]
}

/// Runs one point: the reference, then every compared solver, each reduced to its error
/// metrics; trajectories are dropped before this returns.
pub fn evaluate(sweep: &Sweep, point: &Point) -> Outcome {
    let row = |solver, status, errors, steps, message: String| Row {
        point: point.index,
        coords: point.coords.clone(),
        groups: group_values(point.groups()),
        solver,
        status,
        errors,
        steps,
        message,
    };
    let all = |status: Status, message: &str| Outcome {
        rows: sweep
            .row_solvers()
            .into_iter()
            .map(|id| row(id, status, None, None, message.to_string()))
            .collect(),
        timings: Vec::new(),
    };
    if let Some(r) = point.refused.iter().find(|r| r.solver.is_none()) {
        return all(Status::Refused, &r.message);
    }
    let refused = |id: SolverId| {
        point
            .refused
            .iter()
            .find(|r| r.solver == Some(id))
            .map(|r| r.message.clone())
    };
    let selection: Vec<SolverId> = sweep
        .solvers
        .iter()
        .copied()
        .filter(|&id| refused(id).is_none())
        .collect();
    let prepared = match analysis::prepare(point.scenario.clone(), Some(&selection)) {
        Ok(p) => p,
        Err(e) => return all(Status::Refused, &message_of(&e.to_string(), point)),
    };
    let problem = prepared.problem();
    let reference_spec = prepared.specs[0].clone();
    let reference = match ReferenceRun::run(&reference_spec, &problem, None) {
        Ok(r) => r,
        Err(e) => return all(Status::Failed, &format!("the reference failed: {e}")),
    };
    let mut timings = vec![Timing {
        point: point.index,
        solver: SolverId::Reference,
        wall_s: reference.run.cost.wall_s,
    }];
    // A slack string: the taut-string model itself does not hold, so no comparison does.
    let slack = reference.run.diagnostics.first_slack_s.map(|t| {
        format!(
            "the string goes slack at t = {t} s (the exact model's tension {:.3e} N < 0): the \
             taut-string model does not hold here",
            reference.run.diagnostics.min_tension_n.unwrap_or(f64::NAN)
        )
    });
    let base_status = if slack.is_some() {
        Status::Failed
    } else {
        Status::Ok
    };
    let mut rows = vec![row(
        SolverId::Reference,
        base_status,
        None,
        Some(reference.run.cost.steps),
        slack.clone().unwrap_or_default(),
    )];
    for &id in &sweep.solvers {
        if let Some(message) = refused(id) {
            rows.push(row(id, Status::Refused, None, None, message));
            continue;
        }
        let spec: &SolverSpec = prepared
            .specs
            .iter()
            .find(|s| s.id() == id)
            .expect("prepare selected every unrefused solver");
        match reference.compare(spec, &problem, None) {
            Ok((run, e)) => {
                let q = |i: usize| e.0[i];
                timings.push(Timing {
                    point: point.index,
                    solver: id,
                    wall_s: run.cost.wall_s,
                });
                rows.push(row(
                    id,
                    base_status,
                    Some(RowErrors {
                        max_abs: [q(0).max_abs, q(1).max_abs, q(2).max_abs, q(3).max_abs],
                        relative: [q(0).relative, q(1).relative],
                        rms: [q(0).rms, q(1).rms],
                    }),
                    Some(run.cost.steps),
                    slack.clone().unwrap_or_default(),
                ));
            }
            Err(e) => rows.push(row(id, Status::Failed, None, None, e.to_string())),
        }
    }
    Outcome { rows, timings }
}

/// A refusal's message without the point's label, which the row already carries.
fn message_of(message: &str, point: &Point) -> String {
    message
        .strip_prefix(&point.scenario.source)
        .map(|m| m.trim_start_matches(": ").to_string())
        .unwrap_or_else(|| message.to_string())
}

/// Runs the points `indices` (1-based) on the current rayon pool (the caller sets its size,
/// `--jobs`), each worker building its point when it takes it, calling `done` (from the workers, in the order points finish) with each
/// outcome. Returns early, leaving the remaining points, once `stop` is set (a failed journal
/// write, for instance).
pub fn run(plan: &Plan, indices: &[usize], stop: &AtomicBool, done: &(dyn Fn(Outcome) + Sync)) {
    indices.par_iter().with_max_len(1).for_each(|&i| {
        if !stop.load(Ordering::Relaxed) {
            crate::interrupt::check();
            done(evaluate(&plan.sweep, &plan.point(i)));
        }
    });
}
