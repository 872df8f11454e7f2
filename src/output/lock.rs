//! Locks, and the staleness they decide. Every lock is an `flock` held by its owner while it
//! is alive and released by the kernel when it dies (SIGKILL included); `flock` is honoured
//! across the clients of an NFS mount on Linux, where a process id means nothing on another
//! node or in another PID namespace. So a staging folder or a partial file is stale exactly
//! when nobody holds its lock, and only then is it removed.
//!
//! Three locks: a folder's own lock ([`FolderLock`], on its descriptor), taken shared while a
//! staging entry is created and locked and exclusive while stale ones are cleaned (so an entry
//! is never seen between its creation and its lock); each staging entry's lock, held by its
//! writer; and a journal's lock ([`JournalLock`], on a lock file beside it), which keeps two
//! sweeps from journaling into one file while the shards of one sweep, each with its own
//! journal, run side by side.

use std::fs;
use std::os::fd::AsRawFd as _;
use std::os::unix::fs::OpenOptionsExt as _;
use std::path::{Path, PathBuf};

use crate::error::{InputError, OutputError};

use super::err;

/// `flock(fd, op)`; `Ok(false)` when a non-blocking request finds the lock taken.
fn flock(file: &fs::File, op: libc::c_int) -> std::io::Result<bool> {
    // SAFETY: flock on a descriptor the caller owns for the duration of the call.
    if unsafe { libc::flock(file.as_raw_fd(), op) } == 0 {
        return Ok(true);
    }
    let e = std::io::Error::last_os_error();
    if e.raw_os_error() == Some(libc::EWOULDBLOCK) {
        Ok(false)
    } else {
        Err(e)
    }
}

/// Opens a folder for locking, without following a link at its place.
fn open_dir(dir: &Path) -> std::io::Result<fs::File> {
    fs::OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_DIRECTORY | libc::O_NOFOLLOW | libc::O_CLOEXEC)
        .open(dir)
}

/// A lock on a folder (flock on its descriptor), held until dropped.
pub(super) struct FolderLock {
    _dir: fs::File,
}

impl FolderLock {
    /// Blocks until `dir`'s exclusive lock is granted.
    pub(super) fn exclusive(dir: &Path) -> Result<FolderLock, OutputError> {
        let file = open_dir(dir).map_err(err(dir))?;
        flock(&file, libc::LOCK_EX).map_err(err(dir))?;
        Ok(FolderLock { _dir: file })
    }

    /// Blocks until `dir`'s shared lock is granted; `None` where the file system cannot lock
    /// a folder (then staging entries are still locked, and the clean-up, which needs the
    /// exclusive lock, does not run).
    pub(super) fn shared(dir: &Path) -> Option<FolderLock> {
        let file = open_dir(dir).ok()?;
        flock(&file, libc::LOCK_SH)
            .ok()
            .map(|_| FolderLock { _dir: file })
    }
}

/// Takes the lock of a staging entry just created (a folder or a file), which its writer
/// holds until it is done. Blocks only if a cleaner holds it, for the time of one test.
pub(super) fn hold(entry: &fs::File, path: &Path) -> Result<(), OutputError> {
    flock(entry, libc::LOCK_EX).map_err(err(path))?;
    Ok(())
}

/// Whether `name` is a staging entry: `.<name>.partial-*` (a run's staging folder, a
/// file's temporary) or `.<name>.old-*` (a folder moved aside by an earlier version).
fn is_staging(name: &str) -> bool {
    name.starts_with('.') && (name.contains(".partial-") || name.contains(".old-"))
}

/// Removes the staging entries in `dir` that nobody holds the lock of: those of writers that
/// were killed (SIGKILL, a crash, a lost node). Live writers, on this node or any other, hold
/// theirs and are left alone. Runs under `dir`'s exclusive lock, so no entry is seen between
/// its creation and its lock; where the folder cannot be locked, nothing is removed.
pub fn clean_stale(dir: &Path) {
    let Ok(_lock) = FolderLock::exclusive(dir) else {
        return;
    };
    clean_stale_locked(dir);
}

/// [`clean_stale`] when the caller already holds `dir`'s exclusive lock.
pub(super) fn clean_stale_locked(dir: &Path) {
    let Ok(entries) = fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        if !is_staging(&name) {
            continue;
        }
        let path = entry.path();
        let Ok(kind) = entry.file_type() else {
            continue;
        };
        let opened = if kind.is_dir() {
            open_dir(&path)
        } else if kind.is_file() {
            // Opened for writing: an exclusive lock over NFS needs a writable descriptor.
            fs::OpenOptions::new()
                .write(true)
                .custom_flags(libc::O_NOFOLLOW | libc::O_NONBLOCK | libc::O_CLOEXEC)
                .open(&path)
        } else {
            continue;
        };
        let Ok(file) = opened else { continue };
        if matches!(flock(&file, libc::LOCK_EX | libc::LOCK_NB), Ok(true)) {
            if kind.is_dir() {
                let _ = fs::remove_dir_all(&path);
            } else {
                let _ = fs::remove_file(&path);
            }
        }
    }
}

/// The exclusive right to journal into one file, held until dropped: a lock on the file
/// `.<journal>.lock` beside it (the journal itself is replaced by renames, so its own inode
/// cannot carry the lock). The lock file is empty and stays.
pub struct JournalLock {
    _file: fs::File,
    pub path: PathBuf,
}

impl JournalLock {
    /// Takes the lock of `journal` at once, or refuses (exit code 2): another sweep is
    /// journaling there, and waiting would only let it finish the same points. The folder
    /// `journal` is in must exist.
    pub fn try_take(journal: &Path) -> Result<JournalLock, InputError> {
        let dir = super::folder::parent_of(journal);
        let name = journal
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let path = dir.join(format!(".{name}.lock"));
        let read_error = |source| InputError::Read {
            file: path.display().to_string(),
            source,
        };
        let file = fs::OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .mode(0o666)
            .custom_flags(libc::O_NOFOLLOW | libc::O_NONBLOCK | libc::O_CLOEXEC)
            .open(&path)
            .map_err(read_error)?;
        if !file.metadata().map_err(read_error)?.is_file() {
            return Err(InputError::Folder {
                path: path.display().to_string(),
                problem: "is not a regular file; move it aside".into(),
            });
        }
        if !flock(&file, libc::LOCK_EX | libc::LOCK_NB).map_err(read_error)? {
            return Err(InputError::Folder {
                path: journal.display().to_string(),
                problem: format!(
                    "another sweep is running there now (it holds {}); wait for it to finish \
                     (then rerun to resume), or use another --out",
                    path.display()
                ),
            });
        }
        Ok(JournalLock { _file: file, path })
    }
}
