//! The peak resident memory of a child process, from the kernel's accounting (wait4's
//! ru_maxrss): shared by the memory benchmarks.

use std::process::Command;

/// Runs `bin args...` (stdout and stderr discarded), waits for it, and returns its peak RSS
/// (KiB) and wall time (s); panics unless it exits 0.
pub fn peak_kib(bin: &str, args: &[&std::ffi::OsStr]) -> (i64, f64) {
    let start = std::time::Instant::now();
    // Reaped by wait4 below, which std's wait cannot replace: it alone returns the rusage.
    #[allow(clippy::zombie_processes)]
    let child = Command::new(bin)
        .args(args)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .expect("the solidpend binary runs");
    let mut status = 0;
    // SAFETY: rusage is plain data, zero is a valid value, and wait4 fills it for our child.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    let pid = child.id() as libc::pid_t;
    // SAFETY: pid is our own unwaited child; status and usage are valid for writes.
    let waited = unsafe { libc::wait4(pid, &mut status, 0, &mut usage) };
    assert_eq!(waited, pid, "wait4 failed");
    assert!(
        libc::WIFEXITED(status) && libc::WEXITSTATUS(status) == 0,
        "{bin} {args:?} failed"
    );
    (usage.ru_maxrss, start.elapsed().as_secs_f64())
}
