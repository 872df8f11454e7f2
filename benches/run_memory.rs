//! Run memory (a scripted benchmark, `cargo bench --bench run_memory`): the peak resident
//! memory of `solidpend run` on paper-h200 with every solver and its convergence study, sampled
//! every 1 ms (the engine's and RK4's own dt) for 100 s and for 1000 s: 10^5 and 10^6 samples.
//! Read from the kernel's accounting of each child (wait4's ru_maxrss). The analysis folds
//! every solver's samples as they arrive and streams its CSV to disk, keeping only the
//! reference's states and, per study in progress, one level (32 bytes a sample each), so the
//! growth is about 3 x 32 bytes a sample on two workers. Target (issue 12): the 10^6-sample run
//! under 150 MB. Prints the growth per sample; exits 1 when the target is missed.

#[path = "common/rss.rs"]
mod rss;

fn main() {
    // Under `cargo bench` libtest passes --bench; `cargo test --benches` passes nothing: only
    // measure when asked to.
    if !std::env::args().any(|a| a == "--bench") {
        return;
    }
    let bin = env!("CARGO_BIN_EXE_solidpend");
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/paper-h200.toml"
    ))
    .unwrap();
    let dir = tempfile::tempdir().unwrap();
    let mut peaks = Vec::new();
    for duration in [100.0, 1000.0] {
        let scenario = dir.path().join(format!("long{duration}.toml"));
        let body: String = text
            .lines()
            .map(|l| {
                if l.starts_with("duration = ") {
                    format!("duration = {duration:.1}")
                } else if l.starts_with("sample = ") {
                    "sample = 1e-3".to_string()
                } else if l.starts_with("name = ") {
                    format!("name = \"long{duration}\"")
                } else {
                    l.to_string()
                }
            })
            .collect::<Vec<_>>()
            .join("\n");
        std::fs::write(&scenario, body).unwrap();
        let out = dir.path().join("out");
        let (kib, secs) = rss::peak_kib(
            bin,
            &[
                "run".as_ref(),
                scenario.as_os_str(),
                "--out".as_ref(),
                out.as_os_str(),
                "--jobs".as_ref(),
                "2".as_ref(),
            ],
        );
        let samples = (duration * 1000.0) as u64 + 1;
        let mb = kib as f64 * 1024.0 / 1e6;
        println!("paper-h200, {samples:>7} samples: peak RSS {mb:6.1} MB ({secs:.1} s)");
        peaks.push((samples as f64, mb));
        // The CSVs of a 10^6-sample run take 1.7 GB: not kept.
        std::fs::remove_dir_all(&out).unwrap();
    }
    let growth = (peaks[1].1 - peaks[0].1) * 1e6 / (peaks[1].0 - peaks[0].0);
    println!("growth: {growth:.0} bytes per sample (reference + two studies' coarse levels: 96)");
    let target = 150.0;
    let met = peaks[1].1 < target;
    println!(
        "10^6 samples: {:.1} MB (target < {target} MB: {})",
        peaks[1].1,
        if met { "met" } else { "MISSED" }
    );
    if !met {
        std::process::exit(1);
    }
}
