//! Clean-up on SIGINT and SIGTERM: every staging folder and partial file is registered here
//! while it exists, and [`on_signals`] (installed by the binary) removes them all and exits
//! with 128 + the signal (130, 143). A commit (the rename that puts a staging entry in place)
//! runs under the registry's lock through [`Registered::settle`], so the handler either sees
//! the entry before it is renamed (and removes it: the old output stays) or not at all (the
//! new output is in place); it never removes a half-committed one. Finished outputs and a
//! sweep's journal, which are not staging entries, are kept. After SIGKILL nothing runs here:
//! the leftovers' locks are free, and the next writer removes them ([`super::clean_stale`]).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};

static LIVE: Mutex<BTreeMap<u64, PathBuf>> = Mutex::new(BTreeMap::new());
static NEXT: AtomicU64 = AtomicU64::new(0);

fn live() -> std::sync::MutexGuard<'static, BTreeMap<u64, PathBuf>> {
    LIVE.lock().unwrap_or_else(|e| e.into_inner())
}

/// A staging entry (folder or file) that a signal removes, until it is settled or dropped.
#[derive(Debug)]
pub(super) struct Registered(u64);

/// The registry, held while a staging entry is created: a signal's clean-up waits until the
/// entry is registered, so a signal that falls between its creation and its registration
/// cannot leave it behind (a test that signalled a run the moment its staging folder appeared
/// found the folder left in one of three runs before this).
pub(super) struct Creating(std::sync::MutexGuard<'static, BTreeMap<u64, PathBuf>>);

impl Creating {
    /// Takes the registry; taken after any folder lock, as [`Registered::settle`] is.
    pub(super) fn begin() -> Creating {
        Creating(live())
    }

    /// Registers the entry just created at `path`, and lets signals be handled again.
    pub(super) fn register(mut self, path: &Path) -> Registered {
        let id = NEXT.fetch_add(1, Ordering::Relaxed);
        self.0.insert(id, path.to_path_buf());
        Registered(id)
    }
}

impl Registered {
    /// Runs `commit` (which moves the entry into place or away) with no signal clean-up in
    /// between, and forgets the entry.
    pub(super) fn settle<T>(self, commit: impl FnOnce() -> T) -> T {
        let mut live = live();
        let out = commit();
        live.remove(&self.0);
        drop(live);
        std::mem::forget(self);
        out
    }
}

impl Drop for Registered {
    fn drop(&mut self) {
        live().remove(&self.0);
    }
}

/// Installs the SIGINT and SIGTERM handling: a thread that waits for either, removes every
/// registered staging entry and exits with 128 + the signal. Call once, early in `main`.
pub fn on_signals() -> std::io::Result<()> {
    use signal_hook::consts::{SIGINT, SIGTERM};
    // A signal the process was started ignoring (a shell's `cmd &` ignores SIGINT, `nohup`
    // SIGHUP) stays ignored, as for any Unix tool.
    let handled: Vec<i32> = [SIGINT, SIGTERM]
        .into_iter()
        .filter(|&s| !is_ignored(s))
        .collect();
    let mut signals = signal_hook::iterator::Signals::new(&handled)?;
    std::thread::Builder::new()
        .name("signals".into())
        .spawn(move || {
            if let Some(signal) = signals.forever().next() {
                // Held until exit: nothing is registered or committed after this point.
                let live = live();
                for path in live.values() {
                    let removed = match std::fs::symlink_metadata(path) {
                        Ok(m) if m.is_dir() => std::fs::remove_dir_all(path),
                        Ok(_) => std::fs::remove_file(path),
                        Err(_) => Ok(()),
                    };
                    if let Err(e) = removed {
                        eprintln!("warning: cannot remove {}: {e}", path.display());
                    }
                }
                let name = if signal == SIGINT {
                    "SIGINT"
                } else {
                    "SIGTERM"
                };
                eprintln!("error: stopped by {name}; partial outputs removed, finished ones kept");
                std::process::exit(128 + signal);
            }
        })?;
    Ok(())
}

/// Whether `signal`'s disposition is SIG_IGN.
fn is_ignored(signal: i32) -> bool {
    // SAFETY: sigaction with a null new action only reads the current one into `old`.
    unsafe {
        let mut old: libc::sigaction = std::mem::zeroed();
        libc::sigaction(signal, std::ptr::null(), &mut old) == 0
            && old.sa_sigaction == libc::SIG_IGN
    }
}
