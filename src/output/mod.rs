//! Outputs of a run. Each format is a pure function from an [`Outcome`] to bytes
//! ([`csv`], [`summary`], and the report in [`crate::report`]); [`write_scenario`] is the one function that touches the file system.
//! A scenario's folder is written whole into a temporary sibling and renamed into place, so a
//! reader never sees a half-written set and a failed write leaves the previous one intact.

pub mod csv;
pub mod summary;

use std::fs;
use std::path::{Path, PathBuf};

use crate::error::OutputError;
use crate::run::Outcome;

/// The files of one scenario's output folder, name and contents.
pub fn render(outcome: &Outcome) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = outcome
        .runs
        .iter()
        .map(|r| (format!("{}.csv", r.spec.id()), csv::render(&r.trajectory)))
        .collect();
    files.push(("summary.json".into(), summary::render(outcome)));
    files.extend(crate::report::render(outcome));
    files
}

/// Writes `files` as the folder `out_dir/name`, replacing any previous one atomically.
pub fn write_scenario(
    out_dir: &Path,
    name: &str,
    files: &[(String, Vec<u8>)],
) -> Result<PathBuf, OutputError> {
    let err = |path: &Path| {
        let path = path.display().to_string();
        move |source| OutputError { path, source }
    };
    fs::create_dir_all(out_dir).map_err(err(out_dir))?;
    let target = out_dir.join(name);
    let pid = std::process::id();
    let staging = out_dir.join(format!(".{name}.partial-{pid}"));
    let retired = out_dir.join(format!(".{name}.old-{pid}"));
    if staging.exists() {
        fs::remove_dir_all(&staging).map_err(err(&staging))?;
    }
    let result = (|| {
        fs::create_dir(&staging).map_err(err(&staging))?;
        for (file, bytes) in files {
            let path = staging.join(file);
            fs::write(&path, bytes).map_err(err(&path))?;
        }
        if target.exists() {
            fs::rename(&target, &retired).map_err(err(&target))?;
        }
        fs::rename(&staging, &target).map_err(err(&target))
    })();
    if let Err(e) = result {
        let _ = fs::remove_dir_all(&staging);
        if retired.exists() && !target.exists() {
            let _ = fs::rename(&retired, &target);
        }
        return Err(e);
    }
    if retired.exists() {
        fs::remove_dir_all(&retired).map_err(err(&retired))?;
    }
    Ok(target)
}

/// Writes one file atomically: to a temporary sibling, then renamed over `path`.
pub fn write_file(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let err = |p: &Path| {
        let p = p.display().to_string();
        move |source| OutputError { path: p, source }
    };
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        fs::create_dir_all(dir).map_err(err(dir))?;
    }
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let staging = path.with_file_name(format!(".{name}.partial-{}", std::process::id()));
    fs::write(&staging, bytes).map_err(err(&staging))?;
    fs::rename(&staging, path).map_err(|e| {
        let _ = fs::remove_file(&staging);
        err(path)(e)
    })
}
