//! Sweep memory (a scripted benchmark, `cargo bench --bench sweep_memory`): the peak resident
//! memory of `solidpend sweep` on a 16-point and a 256-point sweep of the same points' kind
//! (rk4 and the reference on `moderate.toml`, 20 s sampled every 1 ms, so that every
//! trajectory is about 20 000 states), read from the kernel's accounting of each child
//! (wait4's ru_maxrss). Each point keeps only its metrics once it finishes, so the peak must
//! not grow with the number of points: the target is a ratio of at most 1.5. Exits 1 when
//! the target is missed.

use std::process::Command;

fn peak_kib(bin: &str, sweep: &std::path::Path, out: &std::path::Path) -> (i64, f64) {
    let start = std::time::Instant::now();
    // Reaped by wait4 below, which std's wait cannot replace: it alone returns the rusage.
    #[allow(clippy::zombie_processes)]
    let child = Command::new(bin)
        .arg("sweep")
        .arg(sweep)
        .arg("--out")
        .arg(out)
        .args(["--jobs", "2"])
        .stdout(std::process::Stdio::null())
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
        "the sweep failed"
    );
    (usage.ru_maxrss, start.elapsed().as_secs_f64())
}

fn main() {
    // Under `cargo bench` libtest passes --bench; `cargo test --benches` passes nothing: only
    // measure when asked to.
    if !std::env::args().any(|a| a == "--bench") {
        return;
    }
    let bin = env!("CARGO_BIN_EXE_solidpend");
    let base = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/moderate.toml");
    let dir = tempfile::tempdir().unwrap();
    let mut peaks = Vec::new();
    for points in [16, 256] {
        let file = dir.path().join(format!("mem{points}.toml"));
        std::fs::write(
            &file,
            format!(
                "name = \"mem{points}\"\nbase = {base:?}\nsolvers = [\"rk4\"]\n[[axis]]\n\
                 key = \"anchor.a\"\nlin = {{ from = 0.02, to = 0.15, points = {points} }}\n\
                 [set]\n\"time.duration\" = 20.0\n\"time.sample\" = 1e-3\n"
            ),
        )
        .unwrap();
        let (kib, secs) = peak_kib(bin, &file, &dir.path().join("out"));
        println!(
            "sweep of {points:>3} points: peak RSS {:.1} MiB ({secs:.1} s)",
            kib as f64 / 1024.0
        );
        peaks.push(kib as f64);
    }
    let ratio = peaks[1] / peaks[0];
    println!("peak RSS ratio, 256 / 16 points: {ratio:.3} (target <= 1.5)");
    if ratio > 1.5 {
        std::process::exit(1);
    }
}
