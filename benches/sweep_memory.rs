//! Sweep memory (a scripted benchmark, `cargo bench --bench sweep_memory`): the peak resident
//! memory of `solidpend sweep` on a 16-point and a 256-point sweep of the same points' kind
//! (rk4 and the reference on `moderate.toml`, 20 s sampled every 1 ms, so that every
//! trajectory is about 20 000 states), read from the kernel's accounting of each child
//! (wait4's ru_maxrss). Each point keeps only its metrics once it finishes, so the peak must
//! not grow with the number of points: the target is a ratio of at most 1.5. Exits 1 when
//! the target is missed.

#[path = "common/rss.rs"]
mod rss;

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
        let out = dir.path().join("out");
        let (kib, secs) = rss::peak_kib(
            bin,
            &[
                "sweep".as_ref(),
                file.as_os_str(),
                "--out".as_ref(),
                out.as_os_str(),
                "--jobs".as_ref(),
                "2".as_ref(),
            ],
        );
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
