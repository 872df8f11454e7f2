//! `solidpend diff OLD NEW`: what changed between two runs (report folders, sweeps, claims
//! ledgers, or folders of them), printed as text, Markdown, JSON or HTML, optionally written
//! to `DIR/diff/` and as JUnit XML. Exit 0 when nothing regressed, 1 when a value regressed
//! (with `--strict`, when anything changed), 2 on bad input. `check --baseline` calls
//! [`against_baseline`] with its runs in memory.

use std::path::{Path, PathBuf};

use clap::ValueEnum;

use solidpend::diff::{self, Build, Diff, Doc, DocKind, Side};
use solidpend::error::InputError;
use solidpend::output::{self, Kind};
use solidpend::render;

use super::CliError;

/// `--format` of `diff`.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum DiffFormat {
    Text,
    Json,
    Md,
    Html,
}

/// The name of the folder `--out DIR` writes.
const FOLDER: &str = "diff";

pub(super) struct Options<'a> {
    pub tolerance: f64,
    pub format: DiffFormat,
    pub junit: Option<&'a Path>,
    pub out: Option<&'a Path>,
    pub strict: bool,
}

/// This binary's build, for a side it computes itself.
pub(super) fn this_build() -> Build {
    Build {
        version: env!("CARGO_PKG_VERSION").to_string(),
        commit: option_env!("SOLIDPEND_GIT_COMMIT").map(str::to_string),
    }
}

/// The canonical path of `p`, or of its nearest existing ancestor joined with the rest (a
/// file or folder not made yet is placed where it will be).
fn placed(p: &Path) -> Option<PathBuf> {
    let mut rest = Vec::new();
    let mut at = p.to_path_buf();
    if at.as_os_str().is_empty() {
        at = PathBuf::from(".");
    }
    loop {
        if let Ok(real) = at.canonicalize() {
            return Some(rest.iter().rev().fold(real, |acc, c| acc.join(c)));
        }
        rest.push(at.file_name()?.to_os_string());
        at = match at.parent() {
            Some(q) if !q.as_os_str().is_empty() => q.to_path_buf(),
            _ => PathBuf::from("."),
        };
    }
}

/// Whether `p` is, or would be made, inside (or at) one of `inputs`: a folder, or the folder
/// of a file given as an input (a summary.json's report folder).
fn inside_any(p: &Path, inputs: &[&Path]) -> Option<PathBuf> {
    let target = placed(p)?;
    inputs.iter().find_map(|i| {
        // Placed, not canonicalized: `--out`'s DIR/diff is an input of `--junit` before it
        // exists.
        let i = placed(i)?;
        let root = if i.is_file() {
            i.parent()?.to_path_buf()
        } else {
            i
        };
        target.starts_with(&root).then_some(root)
    })
}

/// How every JUnit file solidpend writes begins (`check` and `diff`): only such a file is
/// replaced by `--junit`.
const JUNIT_HEAD: &str =
    "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"solidpend ";

/// `--junit FILE`, before any work: refused when it is one of `files` (the scenarios read), a
/// folder, a symbolic link, a FIFO or a device, a file of the user's (anything but a JUnit
/// file solidpend wrote, which it replaces), or inside one of `folders` (the reports read,
/// made there or already there).
pub(super) fn check_junit(path: &Path, folders: &[&Path], files: &[&Path]) -> Result<(), CliError> {
    let refuse = |why: String| {
        Err(CliError::Input(InputError::Argument {
            message: format!("--junit {}: {why}", path.display()),
        }))
    };
    output::check_names(path)?;
    let same = |a: &Path| match (a.canonicalize(), path.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    };
    if files.iter().any(|f| same(f)) {
        return refuse(
            "is one of the scenario files being checked; it would be overwritten".into(),
        );
    }
    match std::fs::symlink_metadata(path) {
        Err(_) => {}
        Ok(m) if m.file_type().is_symlink() => {
            return refuse("is a symbolic link, which is never written through".into());
        }
        Ok(m) if m.is_dir() => return refuse("is a folder; give the XML file's name".into()),
        Ok(m) if !m.is_file() => {
            return refuse("is not a regular file (a FIFO or a device); give a file's name".into());
        }
        Ok(_) => {
            let head = output::read_if_exists(path)?.unwrap_or_default();
            if !head.starts_with(JUNIT_HEAD.as_bytes()) {
                return refuse(
                    "exists and is not a JUnit file solidpend wrote, so it is not replaced: \
                     move it aside or give another name"
                        .into(),
                );
            }
        }
    }
    if let Some(root) = inside_any(path, folders) {
        return refuse(format!(
            "is inside {}, an input of this command, which is never written into",
            root.display()
        ));
    }
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    super::check_writable(parent, "--junit's folder")?;
    Ok(())
}

pub(super) fn diff_command(old: &Path, new: &Path, o: &Options) -> Result<(), CliError> {
    // Every refusal before anything is read or written.
    diff::check_tolerance(o.tolerance)?;
    if let Some(out) = o.out {
        if let Some(root) = inside_any(out, &[old, new]) {
            return Err(InputError::Argument {
                message: format!(
                    "--out {}: is inside {}, an input of this command, which is never \
                     written into",
                    out.display(),
                    root.display()
                ),
            }
            .into());
        }
        super::check_writable(out, "--out")?;
        output::check_folder(&out.join(FOLDER), Kind::Diff, &[old, new])?;
    }
    if let Some(j) = o.junit {
        let folder = o.out.map(|out| out.join(FOLDER));
        let mut inputs = vec![old, new];
        inputs.extend(folder.as_deref());
        check_junit(j, &inputs, &[])?;
    }
    let old_side = diff::load(old, "OLD")?;
    let new_side = diff::load(new, "NEW")?;
    let d = diff::compare(&old_side, &new_side, o.tolerance)?;
    emit(&d, o)
}

/// Prints `d` in the chosen format, writes `--out` and `--junit`, and says the exit code.
fn emit(d: &Diff, o: &Options) -> Result<(), CliError> {
    let figure = |p: &Path| output::read_if_exists(p).ok().flatten();
    if let Some(out) = o.out {
        let files: Vec<(String, Vec<u8>)> = vec![
            ("diff.txt".into(), render::diff::text(d).into_bytes()),
            ("diff.md".into(), render::diff::markdown(d).into_bytes()),
            ("diff.json".into(), json_bytes(d)),
            (
                "diff.html".into(),
                render::diff::html(d, &figure).into_bytes(),
            ),
        ];
        let dir = output::write_scenario(out, FOLDER, Kind::Diff, &files)?;
        eprintln!("diff written to {}", dir.display());
    }
    if let Some(j) = o.junit {
        output::write_file(j, render::diff::junit(d).as_bytes())?;
    }
    match o.format {
        DiffFormat::Text => print!("{}", render::diff::text(d)),
        DiffFormat::Md => print!("{}", render::diff::markdown(d)),
        DiffFormat::Json => print!(
            "{}",
            String::from_utf8(json_bytes(d)).expect("JSON is UTF-8")
        ),
        DiffFormat::Html => print!("{}", render::diff::html(d, &figure)),
    }
    verdict(d, o.strict)
}

/// The exit code's error, if any.
pub(super) fn verdict(d: &Diff, strict: bool) -> Result<(), CliError> {
    let regressed = d.counts().regressed;
    if regressed > 0 {
        return Err(CliError::Regressed(regressed));
    }
    if strict && d.any_change() {
        return Err(CliError::Changed);
    }
    Ok(())
}

fn json_bytes(d: &Diff) -> Vec<u8> {
    let mut bytes = serde_json::to_vec_pretty(&render::diff::json(d)).expect("the diff serializes");
    bytes.push(b'\n');
    bytes
}

/// `check --baseline DIR` must have something to compare: DIR holds scenario reports, and
/// one of them is of a scenario being run (else the diff could not fail).
pub(super) fn check_baseline_matches(
    baseline: &Side,
    dir: &Path,
    scenarios: &[solidpend::scenario::Scenario],
) -> Result<(), CliError> {
    let reports: Vec<&str> = baseline
        .docs
        .iter()
        .filter(|d| d.kind == DocKind::Scenario)
        .map(|d| d.name.as_str())
        .collect();
    let refuse = |why: String| {
        Err(CliError::Input(InputError::Argument {
            message: format!("--baseline {}: {why}", dir.display()),
        }))
    };
    if reports.is_empty() {
        return refuse(
            "holds no scenario's report (only sweeps or claims ledgers), so nothing run here \
             can be compared with it; give a folder of `solidpend run` reports"
                .into(),
        );
    }
    if !scenarios.iter().any(|s| reports.contains(&s.name.as_str())) {
        return refuse(format!(
            "holds no report of {}: its reports are of {}, so the diff could not fail",
            scenarios
                .iter()
                .map(|s| format!("`{}`", s.name))
                .collect::<Vec<_>>()
                .join(", "),
            reports
                .iter()
                .map(|n| format!("`{n}`"))
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    Ok(())
}

/// `check --baseline`: the runs (`summaries`, scenario name and summary.json's value, with
/// where each was read from) against the baseline's reports of the same names. A scenario
/// the baseline lacks is reported new; the baseline's other documents are not compared.
pub(super) fn against_baseline(
    baseline: &Side,
    runs: Vec<(String, serde_json::Value)>,
    o: &Options,
) -> Result<Diff, CliError> {
    let docs = runs
        .into_iter()
        .map(|(source, summary)| {
            Doc::scenario_in_memory(summary, format!("this run of {source}"), this_build())
        })
        .collect::<Result<Vec<_>, _>>()?;
    let names: Vec<&str> = docs.iter().map(|d| d.name.as_str()).collect();
    let old = Side::in_memory(
        baseline.path.clone(),
        baseline
            .docs
            .iter()
            .filter(|d| d.kind == DocKind::Scenario && names.contains(&d.name.as_str()))
            .cloned()
            .collect(),
    );
    let new = Side::in_memory("this run".into(), docs);
    Ok(diff::compare(&old, &new, o.tolerance)?)
}
