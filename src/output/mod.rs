//! Writing bytes into place: the only functions that touch the file system. The formats are
//! rendered elsewhere (`render`), as pure functions. A scenario's folder is written whole into
//! a temporary sibling and renamed into place, so a reader never sees a half-written set and a
//! failed write leaves the previous one intact.

use std::fs;
use std::path::{Path, PathBuf};

use crate::error::OutputError;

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
