//! The kinds of folder the commands write, and the checks made before any work on the place a
//! command will write. Every folder a command writes carries a small marker file,
//! [`MARKER`], naming its [`Kind`]; a command replaces or writes into an existing folder only
//! when it carries the marker of the command's own kind, so a user's folder, a folder of
//! another kind or one that holds the command's own input is refused (exit code 2) before
//! anything runs, never emptied. A symbolic link at a folder's place is refused, never
//! followed. The marker's bytes depend on the kind alone, so the committed reports keep
//! regenerating byte for byte.

use std::fs;
use std::io::Read as _;
use std::os::unix::ffi::OsStrExt as _;
use std::os::unix::fs::{FileTypeExt as _, OpenOptionsExt as _};
use std::path::{Path, PathBuf};

use crate::error::InputError;

/// The marker file's name in every folder a command writes.
pub const MARKER: &str = ".solidpend";

/// The longest file name component, bytes: Linux's NAME_MAX on every file system it mounts
/// (ext4, xfs, btrfs, tmpfs, NFS).
pub const NAME_MAX: usize = 255;

/// What a folder written by a command holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// `run`'s `DIR/<name>/`.
    RunReport,
    /// `sweep`'s `DIR/<name>/`.
    Sweep,
    /// `convergence`'s `DIR/<name>-convergence/`.
    Convergence,
    /// `claims`'s `DIR/claims-<name>/`.
    Claims,
    /// `diff`'s `DIR/diff/`.
    Diff,
}

impl Kind {
    const ALL: [Kind; 5] = [
        Kind::RunReport,
        Kind::Sweep,
        Kind::Convergence,
        Kind::Claims,
        Kind::Diff,
    ];

    /// The word in the marker file.
    pub fn as_str(self) -> &'static str {
        match self {
            Kind::RunReport => "run-report",
            Kind::Sweep => "sweep",
            Kind::Convergence => "convergence",
            Kind::Claims => "claims",
            Kind::Diff => "diff",
        }
    }

    /// The marker file's bytes: the word and a newline.
    pub fn marker(self) -> Vec<u8> {
        format!("{}\n", self.as_str()).into_bytes()
    }

    /// What a message calls such a folder.
    fn described(self) -> &'static str {
        match self {
            Kind::RunReport => "a run report (`solidpend run`)",
            Kind::Sweep => "a sweep folder (`solidpend sweep`)",
            Kind::Convergence => "a convergence study's plots (`solidpend convergence`)",
            Kind::Claims => "a claims ledger (`solidpend claims`)",
            Kind::Diff => "a diff (`solidpend diff`)",
        }
    }

    /// The command that writes this kind, for messages.
    fn command(self) -> &'static str {
        match self {
            Kind::RunReport => "run",
            Kind::Sweep => "sweep",
            Kind::Convergence => "convergence",
            Kind::Claims => "claims",
            Kind::Diff => "diff",
        }
    }
}

/// What stands at a folder's place.
#[derive(Debug, PartialEq, Eq)]
pub enum Found {
    Nothing,
    /// A folder carrying this kind's marker.
    Folder(Kind),
    /// A folder without a (readable, known) marker.
    Unmarked,
    Symlink,
    /// A file, a FIFO, a device or a socket.
    Other,
}

/// What stands at `folder`, without following a link there and without blocking on a FIFO
/// at its marker.
pub fn inspect(folder: &Path) -> std::io::Result<Found> {
    let meta = match fs::symlink_metadata(folder) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Found::Nothing),
        Err(e) => return Err(e),
    };
    if meta.file_type().is_symlink() {
        return Ok(Found::Symlink);
    }
    if !meta.is_dir() {
        return Ok(Found::Other);
    }
    Ok(marker_of(folder).map_or(Found::Unmarked, Found::Folder))
}

/// The kind the marker in `folder` names, if it holds a regular marker file naming one.
fn marker_of(folder: &Path) -> Option<Kind> {
    let file = fs::OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_NONBLOCK | libc::O_NOFOLLOW | libc::O_CLOEXEC)
        .open(folder.join(MARKER))
        .ok()?;
    if !file.metadata().ok()?.is_file() {
        return None;
    }
    let mut bytes = Vec::new();
    // A marker is a word and a newline; anything longer is not one.
    file.take(64).read_to_end(&mut bytes).ok()?;
    Kind::ALL.into_iter().find(|k| k.marker() == bytes)
}

fn refuse(folder: &Path, problem: String) -> InputError {
    InputError::Folder {
        path: folder.display().to_string(),
        problem,
    }
}

/// Checks, before any work, that a command of `kind` may write `folder`: nothing is there, or
/// a folder carrying `kind`'s marker that holds none of `inputs` (the command's input files,
/// compared by canonical path at any depth). `Ok(true)` when such a folder exists.
pub fn check_folder(folder: &Path, kind: Kind, inputs: &[&Path]) -> Result<bool, InputError> {
    check_names(folder)?;
    let aside = "move it aside or use another --out";
    let found = inspect(folder).map_err(|source| InputError::Read {
        file: folder.display().to_string(),
        source,
    })?;
    match found {
        Found::Nothing => return Ok(false),
        Found::Folder(k) if k == kind => {}
        Found::Folder(k) => {
            return Err(refuse(
                folder,
                format!(
                    "is {}, not {}; `{}` writes only its own kind of folder: {aside}",
                    k.described(),
                    kind.described(),
                    kind.command()
                ),
            ));
        }
        Found::Unmarked => {
            return Err(refuse(
                folder,
                format!(
                    "is a folder solidpend did not write (it has no {MARKER} marker naming \
                     {}), and `{}` would replace or mix with its contents: {aside}",
                    kind.as_str(),
                    kind.command()
                ),
            ));
        }
        Found::Symlink => {
            return Err(refuse(
                folder,
                format!("is a symbolic link, which is never written through: {aside}"),
            ));
        }
        Found::Other => {
            return Err(refuse(
                folder,
                format!("exists and is not a folder: {aside}"),
            ));
        }
    }
    if let Ok(root) = folder.canonicalize() {
        for input in inputs {
            if input.canonicalize().is_ok_and(|p| p.starts_with(&root)) {
                return Err(refuse(
                    folder,
                    format!(
                        "holds {}, an input of this command, which writing the folder would \
                         delete: move the input out of it, or use another --out",
                        input.display()
                    ),
                ));
            }
        }
    }
    Ok(true)
}

/// Refuses a path with a component longer than [`NAME_MAX`] bytes, before anything is
/// created (so no chain of empty folders is left above it).
pub fn check_names(path: &Path) -> Result<(), InputError> {
    for c in path.components() {
        let bytes = c.as_os_str().as_bytes().len();
        if bytes > NAME_MAX {
            return Err(refuse(
                path,
                format!(
                    "has a component of {bytes} bytes; a file system allows at most {NAME_MAX} \
                     in one name"
                ),
            ));
        }
    }
    Ok(())
}

/// Refuses, before any work, anything but a regular file (or nothing) at the files a command
/// will read or replace in `folder`: a folder, a FIFO, a device or a socket there would block
/// a reader or stop the write only after the work.
pub fn check_files(folder: &Path, files: &[&str]) -> Result<(), InputError> {
    for file in files {
        let path = folder.join(file);
        let Ok(meta) = fs::symlink_metadata(&path) else {
            continue;
        };
        let t = meta.file_type();
        let what = if t.is_dir() {
            "a folder"
        } else if t.is_fifo() {
            "a FIFO"
        } else if t.is_block_device() || t.is_char_device() {
            "a device"
        } else if t.is_socket() {
            "a socket"
        } else {
            continue;
        };
        return Err(refuse(
            &path,
            format!("is {what}, not a regular file; move it aside or use another --out"),
        ));
    }
    Ok(())
}

/// A regular file's bytes, or `None` when nothing is there. Anything else (a FIFO, a device,
/// a folder) is refused without blocking ([`open_regular`]).
pub fn read_regular(path: &Path) -> Result<Option<Vec<u8>>, InputError> {
    read_regular_or(path, OUTPUT_HINT)
}

/// What a refusal of a file in an output folder tells the user to do.
const OUTPUT_HINT: &str = "move it aside or use another --out";

/// [`read_regular`], the refusal ending in `hint` (what the user is to do about it).
pub fn read_regular_or(path: &Path, hint: &str) -> Result<Option<Vec<u8>>, InputError> {
    let Some(mut file) = open_regular_or(path, hint)? else {
        return Ok(None);
    };
    let mut bytes = Vec::new();
    file.read_to_end(&mut bytes)
        .map_err(|source| InputError::Read {
            file: path.display().to_string(),
            source,
        })?;
    Ok(Some(bytes))
}

/// A regular file opened for reading, or `None` when nothing is there. Anything else (a FIFO,
/// a device, a folder) is refused without blocking: the file is opened with `O_NONBLOCK` and
/// checked with `fstat` before a byte is read.
pub fn open_regular(path: &Path) -> Result<Option<fs::File>, InputError> {
    open_regular_or(path, OUTPUT_HINT)
}

/// [`open_regular`], the refusal ending in `hint`.
fn open_regular_or(path: &Path, hint: &str) -> Result<Option<fs::File>, InputError> {
    let read_error = |source| InputError::Read {
        file: path.display().to_string(),
        source,
    };
    let file = match fs::OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_NONBLOCK | libc::O_CLOEXEC)
        .open(path)
    {
        Ok(f) => f,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(read_error(e)),
    };
    let meta = file.metadata().map_err(read_error)?;
    if !meta.is_file() {
        return Err(refuse(
            path,
            format!("is not a regular file (a folder, FIFO or device); {hint}"),
        ));
    }
    Ok(Some(file))
}

/// The folder `out/name` and the staging prefix used beside it.
pub(super) fn staging_prefix(name: &str) -> String {
    format!(".{name}.partial-{}-", std::process::id())
}

/// The parent of `path` ("." for a bare name).
pub(super) fn parent_of(path: &Path) -> PathBuf {
    match path.parent().filter(|d| !d.as_os_str().is_empty()) {
        Some(d) => d.to_path_buf(),
        None => PathBuf::from("."),
    }
}

/// Checks, before any work, that `dir` (an output folder given as `flag`) can be written:
/// it is a folder we may write into, or the nearest existing folder above it is. Nothing is
/// left behind.
pub fn check_writable(dir: &std::path::Path, flag: &str) -> Result<(), InputError> {
    let refuse = |why: String| InputError::Argument {
        message: format!("{flag} {}: {why}", dir.display()),
    };
    let mut probe = dir.to_path_buf();
    if probe.as_os_str().is_empty() {
        probe = PathBuf::from(".");
    }
    loop {
        match std::fs::metadata(&probe) {
            Ok(m) if m.is_dir() => break,
            Ok(_) if probe == dir => {
                return Err(refuse("is a file, not a folder".into()));
            }
            Ok(_) => {
                return Err(refuse(format!(
                    "{} is a file, so no folder can be made below it",
                    probe.display()
                )));
            }
            Err(_) => match probe.parent() {
                Some(p) if !p.as_os_str().is_empty() => probe = p.to_path_buf(),
                _ => {
                    probe = PathBuf::from(".");
                    break;
                }
            },
        }
    }
    // A real probe, as root too (for root, access(2) says yes to a read-only filesystem): an
    // anonymous temporary (O_TMPFILE where the filesystem has it), gone when closed.
    if let Err(e) = tempfile::tempfile_in(&probe) {
        return Err(refuse(format!(
            "{} cannot be written: {e}",
            probe.display()
        )));
    }
    Ok(())
}
