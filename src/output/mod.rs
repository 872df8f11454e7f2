//! Writing bytes into place: the only functions that touch the file system. The formats are
//! rendered elsewhere (`render`), as pure functions. Every file and folder is written into a
//! temporary created exclusively under a random name (an entry planted at a predictable name
//! is never followed) and then renamed into place; a scenario's folder replaces the previous
//! one in a single atomic exchange, under a lock that serialises concurrent writers. A reader
//! never sees a half-written set, and a failed write leaves the previous one intact.

use std::fs;
use std::io::Write as _;
use std::os::unix::fs::OpenOptionsExt as _;
use std::path::{Path, PathBuf};

use crate::error::OutputError;

fn err(path: &Path) -> impl FnOnce(std::io::Error) -> OutputError + '_ {
    move |source| OutputError {
        path: path.display().to_string(),
        source,
    }
}

/// An exclusive lock on writing into `out_dir`, held until dropped: concurrent writers of a
/// folder there take turns, so each completes. The lock is on the directory itself (flock on
/// its descriptor), so no lock file is left behind; writers of different folders of one
/// `out_dir` wait for each other too, which costs only the time of a rename.
struct FolderLock {
    _dir: fs::File,
}

impl FolderLock {
    fn acquire(out_dir: &Path) -> Result<FolderLock, OutputError> {
        let dir = fs::OpenOptions::new()
            .read(true)
            .custom_flags(libc::O_DIRECTORY | libc::O_CLOEXEC)
            .open(out_dir)
            .map_err(err(out_dir))?;
        use std::os::fd::AsRawFd as _;
        // SAFETY: flock on a descriptor this function owns; it blocks until granted.
        if unsafe { libc::flock(dir.as_raw_fd(), libc::LOCK_EX) } != 0 {
            return Err(err(out_dir)(std::io::Error::last_os_error()));
        }
        Ok(FolderLock { _dir: dir })
    }
}

/// Whether process `pid` no longer exists.
fn is_dead(pid: i32) -> bool {
    // SAFETY: signal 0 sends nothing; it only asks whether the process exists.
    let r = unsafe { libc::kill(pid, 0) };
    r != 0 && std::io::Error::last_os_error().raw_os_error() == Some(libc::ESRCH)
}

/// Removes the staging folders `.name.partial-<pid>-*` that dead processes left behind (a run
/// killed while writing), and the `.name.old-<pid>` folders of earlier versions' two-step swap.
/// Called with the folder's lock held, so no live writer is staging.
fn clean_stale(out_dir: &Path, name: &str) {
    let prefixes = [format!(".{name}.partial-"), format!(".{name}.old-")];
    let Ok(entries) = fs::read_dir(out_dir) else {
        return;
    };
    for entry in entries.flatten() {
        let file_name = entry.file_name().to_string_lossy().into_owned();
        let Some(rest) = prefixes
            .iter()
            .find_map(|p| file_name.strip_prefix(p.as_str()))
        else {
            continue;
        };
        let pid = rest.split('-').next().and_then(|p| p.parse::<i32>().ok());
        if let Some(pid) = pid
            && pid != std::process::id() as i32
            && is_dead(pid)
            && entry.file_type().is_ok_and(|t| t.is_dir())
        {
            let _ = fs::remove_dir_all(entry.path());
        }
    }
}

/// Swaps `staging` and `target` in one step (`renameat2` with `RENAME_EXCHANGE`): a reader
/// sees the old folder or the new one, never none. `Ok(false)` when the platform has no such
/// call.
fn exchange(staging: &Path, target: &Path) -> std::io::Result<bool> {
    use std::ffi::CString;
    use std::os::unix::ffi::OsStrExt as _;
    let a = CString::new(staging.as_os_str().as_bytes())?;
    let b = CString::new(target.as_os_str().as_bytes())?;
    // SAFETY: both paths are NUL-terminated C strings that outlive the call.
    let r = unsafe {
        libc::renameat2(
            libc::AT_FDCWD,
            a.as_ptr(),
            libc::AT_FDCWD,
            b.as_ptr(),
            libc::RENAME_EXCHANGE,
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

/// Writes `files` as the folder `out_dir/name`, replacing any previous one atomically: a
/// [`Staging`] folder committed at once.
pub fn write_scenario(
    out_dir: &Path,
    name: &str,
    files: &[(String, Vec<u8>)],
) -> Result<PathBuf, OutputError> {
    Staging::begin(out_dir, name)?.commit(files)
}

/// A scenario's folder while it is written: a staging folder created exclusively under a
/// random name beside `out_dir/name` (no entry planted there is followed), into which files
/// are streamed as they are computed ([`Staging::create`]) and which [`Staging::commit`]
/// swaps in for the old folder in one `RENAME_EXCHANGE`. Dropped uncommitted (an error, a
/// failed run), it is removed and the old folder stays as it was; a killed process's staging
/// folder is removed by the next writer.
pub struct Staging {
    dir: tempfile::TempDir,
    out_dir: PathBuf,
    name: String,
}

impl Staging {
    /// Creates the staging folder for `out_dir/name` (and `out_dir`, if need be).
    pub fn begin(out_dir: &Path, name: &str) -> Result<Staging, OutputError> {
        fs::create_dir_all(out_dir).map_err(err(out_dir))?;
        let dir = tempfile::Builder::new()
            .prefix(&format!(".{name}.partial-{}-", std::process::id()))
            .tempdir_in(out_dir)
            .map_err(err(out_dir))?;
        Ok(Staging {
            dir,
            out_dir: out_dir.to_path_buf(),
            name: name.to_string(),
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

    /// Writes `files` beside the streamed ones and swaps the folder in for the old one; the
    /// old folder is removed. Concurrent writers of one folder are serialised by a lock on
    /// `out_dir`, and staging folders left by killed runs are removed.
    pub fn commit(self, files: &[(String, Vec<u8>)]) -> Result<PathBuf, OutputError> {
        let Staging {
            dir: staging,
            out_dir,
            name,
        } = self;
        for (file, bytes) in files {
            let path = staging.path().join(file);
            create_new(&path)
                .and_then(|mut f| f.write_all(bytes))
                .map_err(err(&path))?;
        }
        let out_dir = out_dir.as_path();
        let target = out_dir.join(&name);
        let _lock = FolderLock::acquire(out_dir)?;
        clean_stale(out_dir, &name);
        match fs::symlink_metadata(&target) {
            Ok(meta) if meta.is_dir() => {
                if exchange(staging.path(), &target).map_err(err(&target))? {
                    // The old folder is at the staging path now; dropping `staging` removes it.
                    drop(staging);
                } else {
                    // No atomic exchange here: move the old folder aside, then the new one in.
                    let retired = tempfile::Builder::new()
                        .prefix(&format!(".{name}.partial-{}-", std::process::id()))
                        .tempdir_in(out_dir)
                        .map_err(err(out_dir))?;
                    let aside = retired.path().join("old");
                    fs::rename(&target, &aside).map_err(err(&target))?;
                    if let Err(e) = fs::rename(staging.path(), &target) {
                        let _ = fs::rename(&aside, &target);
                        return Err(err(&target)(e));
                    }
                    let _ = staging.keep();
                }
            }
            Ok(_) => {
                return Err(err(&target)(std::io::Error::new(
                    std::io::ErrorKind::AlreadyExists,
                    "exists and is not a folder; move it aside or use another --out",
                )));
            }
            Err(_) => {
                fs::rename(staging.path(), &target).map_err(err(&target))?;
                let _ = staging.keep();
            }
        }
        Ok(target)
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

/// Writes one file atomically: into a temporary beside it created exclusively under a random
/// name (nothing planted there is followed), then renamed over `path`. An existing folder at
/// `path` is refused.
pub fn write_file(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let dir = match path.parent().filter(|d| !d.as_os_str().is_empty()) {
        Some(d) => d,
        None => Path::new("."),
    };
    fs::create_dir_all(dir).map_err(err(dir))?;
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
    let mut staging = tempfile::Builder::new()
        .prefix(&format!(".{name}.partial-{}-", std::process::id()))
        .tempfile_in(dir)
        .map_err(err(dir))?;
    staging.write_all(bytes).map_err(err(staging.path()))?;
    staging.persist(path).map_err(|e| err(path)(e.error))?;
    Ok(())
}

/// Writes one file atomically as [`write_file`] does, its contents streamed by `fill` (into a
/// buffered writer) rather than held: a large sweep's sorted journal is copied line by line.
pub fn write_file_with<T>(
    path: &Path,
    fill: impl FnOnce(&mut dyn std::io::Write) -> Result<T, OutputError>,
) -> Result<T, OutputError> {
    let dir = match path.parent().filter(|d| !d.as_os_str().is_empty()) {
        Some(d) => d,
        None => Path::new("."),
    };
    fs::create_dir_all(dir).map_err(err(dir))?;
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
    let staging = tempfile::Builder::new()
        .prefix(&format!(".{name}.partial-{}-", std::process::id()))
        .tempfile_in(dir)
        .map_err(err(dir))?;
    let mut w = std::io::BufWriter::with_capacity(1 << 16, staging);
    let out = fill(&mut w)?;
    let staging = w.into_inner().map_err(|e| err(path)(e.into_error()))?;
    staging.persist(path).map_err(|e| err(path)(e.error))?;
    Ok(out)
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
            .custom_flags(libc::O_NOFOLLOW | libc::O_CLOEXEC)
            .open(path)
            .map_err(err(path))?;
        Ok(Journal {
            file: std::sync::Mutex::new(file),
            path: path.to_path_buf(),
        })
    }

    /// Starts `path` afresh as [`Journal::start`] does, its contents streamed by `fill`.
    pub fn start_with(
        path: &Path,
        fill: impl FnOnce(&mut dyn std::io::Write) -> Result<(), OutputError>,
    ) -> Result<Journal, OutputError> {
        write_file_with(path, fill)?;
        let file = fs::OpenOptions::new()
            .append(true)
            .custom_flags(libc::O_NOFOLLOW | libc::O_CLOEXEC)
            .open(path)
            .map_err(err(path))?;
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

/// `path` opened for reading, or `None` when it does not exist; anything but a regular file
/// (a FIFO would block a reader forever) is refused.
pub fn open_if_exists(path: &Path) -> Result<Option<fs::File>, OutputError> {
    let file = match fs::OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_NONBLOCK | libc::O_CLOEXEC)
        .open(path)
    {
        Ok(f) => f,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(source) => return Err(err(path)(source)),
    };
    if !file.metadata().map_err(err(path))?.is_file() {
        return Err(err(path)(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "not a regular file",
        )));
    }
    Ok(Some(file))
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
