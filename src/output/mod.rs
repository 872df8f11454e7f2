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

/// An append-only file that rows are added to as they are computed: each [`Journal::append`]
/// is one write of whole lines, flushed to the operating system before it returns, so a
/// killed process leaves every finished batch in place (at worst a last line cut short,
/// which the reader drops).
pub struct Journal {
    file: std::sync::Mutex<fs::File>,
    path: PathBuf,
}

impl Journal {
    /// Starts `path` afresh holding `contents` (a header and any rows kept from before),
    /// written atomically, then opened for appending.
    pub fn start(path: &Path, contents: &[u8]) -> Result<Journal, OutputError> {
        write_file(path, contents)?;
        let file = fs::OpenOptions::new()
            .append(true)
            .open(path)
            .map_err(|source| OutputError {
                path: path.display().to_string(),
                source,
            })?;
        Ok(Journal {
            file: std::sync::Mutex::new(file),
            path: path.to_path_buf(),
        })
    }

    /// Appends `bytes` (whole lines) in one write.
    pub fn append(&self, bytes: &[u8]) -> Result<(), OutputError> {
        use std::io::Write;
        let mut file = self.file.lock().unwrap_or_else(|e| e.into_inner());
        file.write_all(bytes)
            .and_then(|()| file.flush())
            .map_err(|source| OutputError {
                path: self.path.display().to_string(),
                source,
            })
    }
}

/// The bytes of `path`, or `None` when it does not exist.
pub fn read_if_exists(path: &Path) -> Result<Option<Vec<u8>>, OutputError> {
    match fs::read(path) {
        Ok(b) => Ok(Some(b)),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(source) => Err(OutputError {
            path: path.display().to_string(),
            source,
        }),
    }
}
