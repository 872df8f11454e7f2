//! `solidpend diff OLD NEW`: what changed between two runs (report folders, sweeps, claims
//! ledgers, or folders of them), printed as text, Markdown, JSON or HTML, optionally written
//! to `DIR/diff/` and as JUnit XML. Exit 0 when nothing regressed, 1 when a value regressed
//! (with `--strict`, when anything changed), 2 on bad input. `check --baseline` calls
//! [`against_baseline`] with its runs in memory.

use std::path::Path;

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

/// `--junit FILE` may not be a folder, nor one of the inputs.
pub(super) fn check_junit(path: &Path, inputs: &[&Path]) -> Result<(), CliError> {
    let refuse = |why: &str| {
        Err(CliError::Input(InputError::Argument {
            message: format!("--junit {}: {why}", path.display()),
        }))
    };
    if path.is_dir() {
        return refuse("is a folder; give the XML file's name");
    }
    output::check_names(path)?;
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    super::check_writable(parent, "--junit's folder")?;
    if let Ok(file) = path.canonicalize()
        && inputs
            .iter()
            .filter_map(|i| i.canonicalize().ok())
            .any(|i| file.starts_with(&i))
    {
        return refuse("is one of the inputs, or inside one; it would be overwritten");
    }
    Ok(())
}

pub(super) fn diff_command(old: &Path, new: &Path, o: &Options) -> Result<(), CliError> {
    if let Some(j) = o.junit {
        check_junit(j, &[old, new])?;
    }
    if let Some(out) = o.out {
        super::check_writable(out, "--out")?;
        output::check_folder(&out.join(FOLDER), Kind::Diff, &[old, new])?;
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

/// The baseline `check --baseline DIR` diffs against, read before any work.
pub(super) fn load_baseline(dir: &Path) -> Result<Side, CliError> {
    Ok(diff::load(dir, "--baseline")?)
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
