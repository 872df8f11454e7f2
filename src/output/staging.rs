//! Staging: every folder and file is written into a temporary created exclusively under a
//! random name beside its place (an entry planted at a predictable name is never followed),
//! locked by its writer while it lives ([`super::lock`]), registered for removal on SIGINT
//! and SIGTERM ([`super::cleanup`]), and renamed into place. A scenario's folder replaces the
//! previous one in a single atomic exchange, and only a folder of its own kind.

use std::fs;
use std::io::Write as _;
use std::os::unix::fs::{OpenOptionsExt as _, PermissionsExt as _};
use std::path::{Path, PathBuf};

use crate::error::OutputError;

use super::cleanup::{Creating, Registered};
use super::folder::{self, Found, Kind, MARKER};
use super::lock::{self, FolderLock};
use super::{create_new, err};

/// The mode asked for: what `open(…, 0666)` and `mkdir(…, 0777)` ask, so the process's umask
/// decides (tempfile's own default is 0600, unreadable to a cluster's other users).
fn file_mode() -> fs::Permissions {
    fs::Permissions::from_mode(0o666)
}

fn dir_mode() -> fs::Permissions {
    fs::Permissions::from_mode(0o777)
}

/// A staging folder in `parent`, created, locked and registered under `parent`'s shared
/// lock (so a cleaner never sees it unlocked).
fn staging_dir(
    parent: &Path,
    name: &str,
) -> Result<(tempfile::TempDir, fs::File, Registered), OutputError> {
    let _shared = FolderLock::shared(parent);
    let creating = Creating::begin();
    let dir = tempfile::Builder::new()
        .prefix(&folder::staging_prefix(name))
        .permissions(dir_mode())
        .tempdir_in(parent)
        .map_err(err(parent))?;
    let handle = fs::OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_DIRECTORY | libc::O_NOFOLLOW | libc::O_CLOEXEC)
        .open(dir.path())
        .map_err(err(dir.path()))?;
    lock::hold(&handle, dir.path())?;
    let registered = creating.register(dir.path());
    Ok((dir, handle, registered))
}

fn refused(target: &Path, found: &Found, kind: Kind) -> OutputError {
    let what = match found {
        Found::Folder(k) => format!("is a {} folder, not a {} one", k.as_str(), kind.as_str()),
        Found::Unmarked => format!("is a folder without a {MARKER} marker"),
        Found::Symlink => "is a symbolic link".into(),
        _ => "exists and is not a folder".into(),
    };
    err(target)(std::io::Error::new(
        std::io::ErrorKind::AlreadyExists,
        format!("{what} (it appeared while the work ran); move it aside or use another --out"),
    ))
}

/// Renames `from` to `to` unless something is at `to` (`renameat2` with `RENAME_NOREPLACE`;
/// where a file system lacks it, a plain rename, which a directory cannot make over a
/// non-empty folder either).
fn rename_noreplace(from: &Path, to: &Path) -> std::io::Result<()> {
    match renameat2(from, to, libc::RENAME_NOREPLACE) {
        Ok(true) => Ok(()),
        Ok(false) => fs::rename(from, to),
        Err(e) => Err(e),
    }
}

/// `renameat2(from, to, flags)`; `Ok(false)` when the platform or file system has no such
/// call.
fn renameat2(from: &Path, to: &Path, flags: libc::c_uint) -> std::io::Result<bool> {
    use std::ffi::CString;
    use std::os::unix::ffi::OsStrExt as _;
    let a = CString::new(from.as_os_str().as_bytes())?;
    let b = CString::new(to.as_os_str().as_bytes())?;
    // SAFETY: both paths are NUL-terminated C strings that outlive the call.
    let r = unsafe {
        libc::renameat2(
            libc::AT_FDCWD,
            a.as_ptr(),
            libc::AT_FDCWD,
            b.as_ptr(),
            flags,
        )
    };
    if r == 0 {
        return Ok(true);
    }
    let e = std::io::Error::last_os_error();
    match e.raw_os_error() {
        Some(libc::ENOSYS) | Some(libc::EINVAL) => Ok(false),
        _ => Err(e),
    }
}

/// Writes `files` as the folder `out_dir/name` of `kind`, replacing a previous one of the
/// same kind atomically: a [`Staging`] folder committed at once.
pub fn write_scenario(
    out_dir: &Path,
    name: &str,
    kind: Kind,
    files: &[(String, Vec<u8>)],
) -> Result<PathBuf, OutputError> {
    Staging::begin(out_dir, name, kind)?.commit(files)
}

/// A folder while it is written: a staging folder beside `out_dir/name`, into which files are
/// streamed as they are computed ([`Staging::create`]) and which [`Staging::commit`] swaps in
/// for the old folder in one `RENAME_EXCHANGE`. Dropped uncommitted (an error, a failed run),
/// it is removed and the old folder stays as it was; a killed process's staging folder is
/// removed by the next writer (its lock is free), an interrupted one's at once.
pub struct Staging {
    dir: tempfile::TempDir,
    _handle: fs::File,
    registered: Registered,
    out_dir: PathBuf,
    name: String,
    kind: Kind,
}

impl Staging {
    /// Creates the staging folder for `out_dir/name` (and `out_dir`, if need be).
    pub fn begin(out_dir: &Path, name: &str, kind: Kind) -> Result<Staging, OutputError> {
        fs::create_dir_all(out_dir).map_err(err(out_dir))?;
        let (dir, handle, registered) = staging_dir(out_dir, name)?;
        Ok(Staging {
            dir,
            _handle: handle,
            registered,
            out_dir: out_dir.to_path_buf(),
            name: name.to_string(),
            kind,
        })
    }

    /// Creates `file` in the staging folder, failing if anything is already there.
    pub fn create(&self, file: &str) -> Result<fs::File, OutputError> {
        let path = self.dir.path().join(file);
        create_new(&path).map_err(err(&path))
    }

    /// Removes `file` from the staging folder, if it is there (an output left incomplete).
    pub fn remove(&self, file: &str) {
        let _ = fs::remove_file(self.dir.path().join(file));
    }

    /// An anonymous scratch file on the staging folder's file system, gone when closed.
    pub fn scratch(&self) -> Result<fs::File, OutputError> {
        tempfile::tempfile_in(self.dir.path()).map_err(err(self.dir.path()))
    }

    /// Writes `files` and the kind's marker beside the streamed ones and swaps the folder in
    /// for the old one, which is removed. The folder at the place must still be of this kind
    /// (it was checked before the work; this catches one that appeared since). Concurrent
    /// writers of one folder are serialised by `out_dir`'s lock, under which stale staging
    /// entries are removed too.
    pub fn commit(self, files: &[(String, Vec<u8>)]) -> Result<PathBuf, OutputError> {
        let Staging {
            dir: staging,
            _handle,
            registered,
            out_dir,
            name,
            kind,
        } = self;
        let marker = (MARKER.to_string(), kind.marker());
        for (file, bytes) in files.iter().chain([&marker]) {
            let path = staging.path().join(file);
            create_new(&path)
                .and_then(|mut f| f.write_all(bytes))
                .map_err(err(&path))?;
        }
        let out_dir = out_dir.as_path();
        let target = out_dir.join(&name);
        let _lock = FolderLock::exclusive(out_dir)?;
        lock::clean_stale_locked(out_dir);
        let found = folder::inspect(&target).map_err(err(&target))?;
        match found {
            Found::Folder(k) if k == kind => {
                let exchanged =
                    registered.settle(|| renameat2(staging.path(), &target, libc::RENAME_EXCHANGE));
                if exchanged.map_err(err(&target))? {
                    // The old folder is at the staging path now; dropping `staging` removes it.
                    drop(staging);
                } else {
                    // No atomic exchange here: move the old folder aside, then the new one in.
                    let aside = out_dir.join(format!(
                        "{}old",
                        staging
                            .path()
                            .file_name()
                            .unwrap_or_default()
                            .to_string_lossy()
                    ));
                    fs::rename(&target, &aside).map_err(err(&target))?;
                    if let Err(e) = fs::rename(staging.path(), &target) {
                        let _ = fs::rename(&aside, &target);
                        return Err(err(&target)(e));
                    }
                    let _ = staging.keep();
                    let _ = fs::remove_dir_all(&aside);
                }
            }
            Found::Nothing => {
                registered
                    .settle(|| rename_noreplace(staging.path(), &target))
                    .map_err(err(&target))?;
                let _ = staging.keep();
            }
            other => return Err(refused(&target, &other, kind)),
        }
        Ok(target)
    }
}

/// Makes sure the folder `folder` of `kind` exists: a folder carrying the kind's marker is
/// kept; where nothing is, one is made in a staging folder with its marker and `first` (for
/// example a sweep's record) and renamed into place without replacing anything, so a
/// concurrent starter sees either nothing or the whole marked folder. `Ok(true)` when this
/// call made it; a folder of another kind, or anything else at the place, is an error.
pub fn ensure_folder(
    folder: &Path,
    kind: Kind,
    first: &[(String, Vec<u8>)],
) -> Result<bool, OutputError> {
    let parent = folder::parent_of(folder);
    let name = folder
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    match folder::inspect(folder).map_err(err(folder))? {
        Found::Folder(k) if k == kind => return Ok(false),
        Found::Nothing => {}
        other => return Err(refused(folder, &other, kind)),
    }
    fs::create_dir_all(&parent).map_err(err(&parent))?;
    let (staging, _handle, registered) = staging_dir(&parent, &name)?;
    let marker = (MARKER.to_string(), kind.marker());
    for (file, bytes) in [&marker].into_iter().chain(first) {
        let path = staging.path().join(file);
        create_new(&path)
            .and_then(|mut f| f.write_all(bytes))
            .map_err(err(&path))?;
    }
    match registered.settle(|| rename_noreplace(staging.path(), folder)) {
        Ok(()) => {
            let _ = staging.keep();
            Ok(true)
        }
        // Another starter made it first: it is fine if it is of this kind.
        Err(_) => match folder::inspect(folder).map_err(err(folder))? {
            Found::Folder(k) if k == kind => Ok(false),
            other => Err(refused(folder, &other, kind)),
        },
    }
}

/// Writes one file atomically: into a temporary beside it created exclusively under a random
/// name (nothing planted there is followed) and locked while it is written, then renamed over
/// `path`. An existing folder at `path` is refused. The file gets the mode the umask leaves of
/// 0666.
pub fn write_file(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    write_file_with(path, |w| w.write_all(bytes).map_err(err(path)))
}

/// Writes one file atomically as [`write_file`] does, its contents streamed by `fill` into a
/// buffered writer rather than held: a large sweep's sorted journal is copied line by line.
pub fn write_file_with<T>(
    path: &Path,
    fill: impl FnOnce(&mut dyn std::io::Write) -> Result<T, OutputError>,
) -> Result<T, OutputError> {
    let dir = folder::parent_of(path);
    fs::create_dir_all(&dir).map_err(err(&dir))?;
    if fs::symlink_metadata(path).is_ok_and(|m| m.is_dir()) {
        return Err(err(path)(std::io::Error::new(
            std::io::ErrorKind::IsADirectory,
            "is a folder; give a file name",
        )));
    }
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let (staging, registered) = {
        let _shared = FolderLock::shared(&dir);
        let creating = Creating::begin();
        let staging = tempfile::Builder::new()
            .prefix(&folder::staging_prefix(&name))
            .permissions(file_mode())
            .tempfile_in(&dir)
            .map_err(err(&dir))?;
        lock::hold(staging.as_file(), staging.path())?;
        let registered = creating.register(staging.path());
        (staging, registered)
    };
    let mut w = std::io::BufWriter::with_capacity(1 << 16, staging);
    let out = fill(&mut w)?;
    let staging = w.into_inner().map_err(|e| err(path)(e.into_error()))?;
    registered
        .settle(|| staging.persist(path))
        .map_err(|e| err(path)(e.error))?;
    Ok(out)
}

/// Creates `path` exclusively with `bytes` (written to a locked temporary, then hard-linked
/// to `path`, which fails if anything is there: create-exclusive on NFS too). `Ok(false)`
/// when something was already there, which is left as it was.
pub fn create_file_once(path: &Path, bytes: &[u8]) -> Result<bool, OutputError> {
    let dir = folder::parent_of(path);
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let (mut staging, registered) = {
        let _shared = FolderLock::shared(&dir);
        let creating = Creating::begin();
        let staging = tempfile::Builder::new()
            .prefix(&folder::staging_prefix(&name))
            .permissions(file_mode())
            .tempfile_in(&dir)
            .map_err(err(&dir))?;
        lock::hold(staging.as_file(), staging.path())?;
        let registered = creating.register(staging.path());
        (staging, registered)
    };
    staging.write_all(bytes).map_err(err(staging.path()))?;
    let linked = registered.settle(|| fs::hard_link(staging.path(), path));
    match linked {
        Ok(()) => Ok(true),
        Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => Ok(false),
        Err(e) => Err(err(path)(e)),
    }
}

/// Opens `path` for appending without following a link there.
pub(super) fn open_append(path: &Path) -> std::io::Result<fs::File> {
    fs::OpenOptions::new()
        .append(true)
        .custom_flags(libc::O_NOFOLLOW | libc::O_CLOEXEC)
        .open(path)
}
