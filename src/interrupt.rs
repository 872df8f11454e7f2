//! Cooperative interruption, for a caller that owns its process's signals (the Python
//! binding, where Ctrl-C must become a `KeyboardInterrupt`, not an exit): [`request`] sets one
//! process-wide flag; `solvers::stream` checks it at every sample of
//! every solver run (convergence levels and the yardstick included) and a sweep before each
//! point. A check that finds it set unwinds with the payload [`Interrupted`] through
//! `std::panic::resume_unwind` (no panic hook, nothing printed); rayon carries the unwind to
//! the thread that started the work, whose caller catches it (`std::panic::catch_unwind`) and
//! drops whatever was in progress: staging folders remove themselves when dropped.
//!
//! The flag is process-wide, like the signal it stands for: while it is set every solidpend
//! computation in the process stops at its next check. The caller that set it [`clear`]s it
//! once its own work has unwound. The command-line binary never sets it: SIGINT there removes
//! the partial outputs and exits 130 (`output::cleanup`).

use std::sync::atomic::{AtomicBool, Ordering};

static REQUESTED: AtomicBool = AtomicBool::new(false);

/// The unwind payload of an interrupted computation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Interrupted;

/// Asks every computation in progress to stop at its next check.
pub fn request() {
    REQUESTED.store(true, Ordering::SeqCst);
}

/// Lets computations run again.
pub fn clear() {
    REQUESTED.store(false, Ordering::SeqCst);
}

/// Whether an interruption is pending.
pub fn requested() -> bool {
    REQUESTED.load(Ordering::Relaxed)
}

/// Unwinds with [`Interrupted`] if an interruption is pending: one relaxed atomic load
/// otherwise, at every sample. Measured: `solidpend run scenarios/paper-h200.toml`, the
/// binaries with and without the check interleaved, minimum of 5: 6.53 s with it, 6.58 s
/// without (the difference is noise).
#[inline]
pub fn check() {
    if requested() {
        std::panic::resume_unwind(Box::new(Interrupted));
    }
}

/// Whether a caught unwind's payload is an interruption (not a bug's panic).
pub fn is_interrupted(payload: &(dyn std::any::Any + Send)) -> bool {
    payload.is::<Interrupted>()
}
