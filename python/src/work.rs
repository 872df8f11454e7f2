//! Long work off the interpreter: [`detached`] runs a closure on a thread of its own with the
//! GIL released, while the calling thread wakes every [`POLL`] to run Python's signal
//! handlers. A handler that raises (Ctrl-C's `KeyboardInterrupt`) asks the library to stop
//! ([`solidpend::interrupt`]: checked at every sample and before every sweep point), waits for
//! the work to unwind, and raises. A panic in the work (a bug) comes back as a
//! `RuntimeError` naming it, never as an abort of the interpreter.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::{Condvar, Mutex};
use std::time::Duration;

use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;

/// How often the waiting thread runs Python's signal handlers: Ctrl-C is answered within this
/// and one sample's work (a sample is microseconds for the integrators, at most a few
/// milliseconds for an engine step with substeps).
pub(crate) const POLL: Duration = Duration::from_millis(20);

/// The stack of the work's thread: the size of a process's main thread on Linux, where the
/// CLI runs the same code (a spawned thread's default is 2 MiB).
const STACK: usize = 8 << 20;

/// Runs `f` with the GIL released, honouring Ctrl-C: see the module's documentation.
pub(crate) fn detached<T, F>(py: Python<'_>, f: F) -> PyResult<T>
where
    T: Send,
    F: FnOnce() -> T + Send,
{
    // Set by the worker when it ends (returns or unwinds), waited on with a timeout.
    let done = (Mutex::new(false), Condvar::new());
    let finished = || {
        let (lock, cvar) = &done;
        *lock.lock().unwrap_or_else(|e| e.into_inner()) = true;
        cvar.notify_all();
    };
    std::thread::scope(|scope| {
        let worker = std::thread::Builder::new()
            .name("solidpend".into())
            .stack_size(STACK)
            .spawn_scoped(scope, move || {
                let out = catch_unwind(AssertUnwindSafe(f));
                finished();
                out
            })
            .map_err(|e| PyRuntimeError::new_err(format!("cannot start a worker thread: {e}")))?;
        let mut pending: Option<PyErr> = None;
        loop {
            let ended = py.detach(|| {
                let (lock, cvar) = &done;
                let guard = lock.lock().unwrap_or_else(|e| e.into_inner());
                let (guard, _) = cvar
                    .wait_timeout_while(guard, POLL, |ended| !*ended)
                    .unwrap_or_else(|e| e.into_inner());
                *guard
            });
            if ended {
                break;
            }
            if pending.is_none()
                && let Err(e) = py.check_signals()
            {
                solidpend::interrupt::request();
                pending = Some(e);
            }
        }
        let joined = py.detach(|| worker.join());
        if pending.is_some() {
            solidpend::interrupt::clear();
        }
        let out = match joined {
            Ok(out) => out,
            Err(payload) => Err(payload),
        };
        match (out, pending) {
            // Interrupted: the handler's exception (KeyboardInterrupt), whatever the work did.
            (_, Some(e)) => Err(e),
            (Ok(v), None) => Ok(v),
            (Err(payload), None) if solidpend::interrupt::is_interrupted(payload.as_ref()) => {
                // Another thread's Ctrl-C stopped this work too (the flag is process-wide).
                Err(pyo3::exceptions::PyKeyboardInterrupt::new_err(
                    "interrupted (Ctrl-C on another thread's solidpend call)",
                ))
            }
            (Err(payload), None) => Err(PyRuntimeError::new_err(format!(
                "solidpend panicked (a bug: please report it with the scenario): {}",
                panic_message(payload.as_ref())
            ))),
        }
    })
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "(no message)".to_string()
    }
}
