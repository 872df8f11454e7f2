//! Sweep memory (a scripted benchmark, `cargo bench --bench sweep_memory`): the peak resident
//! memory of `solidpend sweep` on a 16-point and a 256-point sweep of the same points' kind
//! (rk4 and the reference on `moderate.toml`, 20 s sampled every 1 ms, so that every
//! trajectory is about 20 000 states), read from the kernel's accounting of each child
//! (wait4's ru_maxrss). Each point keeps only its metrics once it finishes, so the peak must
//! not grow with the number of points: the target is a ratio of at most 1.5.
//!
//! Then finishing alone (a rerun of a finished sweep, which reads the journal back, checks
//! every row and writes points.csv, summary.json and the report): a 10^4- and a 10^5-point
//! sweep of rk4 and paper-ode over 0.05 s of `moderate` (cheap points, honest rows: they are
//! run, not made up), three rows a point. Finishing holds a key, a timing and an entry per row
//! (40 + 24 + 24 bytes, up to twice that while a vector grows), so the target is at most 200
//! bytes of peak RSS per added row; holding the rows, as finishing did before, took about
//! 1,400 (440 MB at 10^5 points, 2.7 GB at 10^6). Exits 1 when a target is missed.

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
    let per_row = finish_per_row(bin, base, dir.path());
    if ratio > 1.5 || per_row > 200.0 {
        std::process::exit(1);
    }
}

/// The peak RSS of finishing alone, per row, between a 10^4- and a 10^5-point sweep.
fn finish_per_row(bin: &str, base: &str, dir: &std::path::Path) -> f64 {
    let mut finish = Vec::new();
    for (n_a, n_b) in [(100, 100), (1000, 100)] {
        let points = n_a * n_b;
        let file = dir.join(format!("finish{points}.toml"));
        std::fs::write(
            &file,
            format!(
                "name = \"finish{points}\"\nbase = {base:?}\nsolvers = [\"rk4\", \"paper-ode\"]\n\
                 [[axis]]\nkey = \"anchor.a\"\nlin = {{ from = 0.02, to = 0.15, points = {n_a} }}\n\
                 [[axis]]\nkey = \"anchor.b\"\nlin = {{ from = 0.0, to = 0.05, points = {n_b} }}\n\
                 [set]\n\"time.duration\" = 0.05\n"
            ),
        )
        .unwrap();
        let out = dir.join("out");
        let args = [
            "sweep".as_ref(),
            file.as_os_str(),
            "--out".as_ref(),
            out.as_os_str(),
            "--jobs".as_ref(),
            "2".as_ref(),
        ];
        let (_, run) = rss::peak_kib(bin, &args);
        let (kib, secs) = rss::peak_kib(bin, &args);
        println!(
            "sweep of {points:>6} points, 2 solvers: run and finish {run:.1} s; finish alone: \
             peak RSS {:.1} MiB, {secs:.1} s",
            kib as f64 / 1024.0
        );
        finish.push((3 * points, kib as f64 * 1024.0));
    }
    let per_row = (finish[1].1 - finish[0].1) / (finish[1].0 - finish[0].0) as f64;
    println!("finishing: {per_row:.0} bytes of peak RSS per row (target <= 200)");
    per_row
}
