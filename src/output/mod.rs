//! Writing bytes into place: the only functions that touch the file system. The formats are
//! rendered elsewhere (`render`), as pure functions. Every file and folder is written into a
//! temporary created exclusively under a random name and renamed into place (`staging`); a
//! scenario's folder replaces the previous one in a single atomic exchange, under a lock that
//! serialises concurrent writers. A reader never sees a half-written set, and a failed write
//! leaves the previous one intact. Every folder a command writes carries a marker naming its
//! kind, and nothing but a folder of the command's own kind is ever replaced or written into
//! (`folder`); staleness of staging entries is decided by locks (`lock`); SIGINT and SIGTERM
//! remove the staging entries (`cleanup`). Files and folders get the modes the umask leaves
//! of 0666 and 0777.

mod cleanup;
mod folder;
mod lock;
mod staging;

use std::fs;
use std::io::Write as _;
use std::os::unix::fs::OpenOptionsExt as _;
use std::path::{Path, PathBuf};

use crate::error::{InputError, OutputError};

pub use cleanup::on_signals;
pub use folder::{Kind, MARKER, NAME_MAX, check_files, check_folder, check_names, check_writable};
pub use lock::{JournalLock, clean_stale};
pub use staging::{
    Staging, create_file_once, ensure_folder, write_file, write_file_with, write_scenario,
};

fn err(path: &Path) -> impl FnOnce(std::io::Error) -> OutputError + '_ {
    move |source| OutputError {
        path: path.display().to_string(),
        source,
    }
}

/// Creates `path`, failing if anything (a file, a symlink) is already there.
fn create_new(path: &Path) -> std::io::Result<fs::File> {
    fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .custom_flags(libc::O_CLOEXEC)
        .open(path)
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
        Journal::start_with(path, |w| w.write_all(contents).map_err(err(path)))
    }

    /// Starts `path` afresh as [`Journal::start`] does, its contents streamed by `fill`.
    pub fn start_with(
        path: &Path,
        fill: impl FnOnce(&mut dyn std::io::Write) -> Result<(), OutputError>,
    ) -> Result<Journal, OutputError> {
        write_file_with(path, fill)?;
        let file = staging::open_append(path).map_err(err(path))?;
        Ok(Journal {
            file: std::sync::Mutex::new(file),
            path: path.to_path_buf(),
        })
    }

    /// Appends `bytes` (whole lines) in one write.
    pub fn append(&self, bytes: &[u8]) -> Result<(), OutputError> {
        let mut file = self.file.lock().unwrap_or_else(|e| e.into_inner());
        file.write_all(bytes)
            .and_then(|()| file.flush())
            .map_err(|source| OutputError {
                path: self.path.display().to_string(),
                source,
            })
    }
}

/// The bytes of the regular file `path`, or `None` when nothing is there; a FIFO, a device
/// or a folder there is refused without blocking ([`folder::read_regular`]).
pub fn read_if_exists(path: &Path) -> Result<Option<Vec<u8>>, InputError> {
    folder::read_regular(path)
}

/// [`read_if_exists`] for a command's input (`diff`'s reports): the same refusal of a FIFO,
/// a device or a folder, without blocking, with no advice about `--out`.
pub fn read_input(path: &Path) -> Result<Option<Vec<u8>>, InputError> {
    folder::read_regular_or(path, "so not a report's file")
}

/// The regular file `path` opened for reading (to stream it), or `None` when nothing is
/// there; refused as [`read_if_exists`] refuses.
pub fn open_if_exists(path: &Path) -> Result<Option<fs::File>, InputError> {
    folder::open_regular(path)
}
