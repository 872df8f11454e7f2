//! Import memory (a scripted benchmark, `cargo bench --bench import_memory`): the peak memory
//! that `solidpend::import::load` adds when it imports a 10^6-row CSV (t, theta, phi and, in
//! the first case, both rates; rows every 0.999 ms, so that no grid time is a file time and the
//! interpolation and its error estimate run in full) onto a 10^6-sample grid (every 1 ms for
//! 998 s). Measured in a child process of this benchmark, twice: from the kernel's accounting
//! (wait4's ru_maxrss) of a child that loads against one that only starts, and from a counting
//! allocator inside the loading child (the heap's peak during `load` over its level before).
//! The columns are 8 bytes a row each (40 MB with rates), the states 32 bytes a sample (32 MB),
//! and one quantity's slopes, solver scratch and half-size coarse copies at a time (24 MB).
//! Target (the import issue): at most 100 MB added. Prints both; exits 1 when it is missed.

#[path = "common/rss.rs"]
mod rss;

use std::alloc::{GlobalAlloc, Layout, System};
use std::io::Write as _;
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};

use solidpend::import::{Angles, Columns, Request, TimeVar, load};

/// The system allocator, counting the bytes held and their peak.
struct Counting;

static HELD: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

fn grew(bytes: usize) {
    let now = HELD.fetch_add(bytes, Relaxed) + bytes;
    PEAK.fetch_max(now, Relaxed);
}

// SAFETY: every call is passed on to the system allocator unchanged; only counters are added.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        grew(layout.size());
        // SAFETY: the caller's layout, as GlobalAlloc::alloc requires.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        HELD.fetch_sub(layout.size(), Relaxed);
        // SAFETY: ptr came from System.alloc with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        // Counted as both held at once, as a moving realloc holds them.
        grew(new_size);
        // SAFETY: as GlobalAlloc::realloc requires, passed on.
        let out = unsafe { System.realloc(ptr, layout, new_size) };
        HELD.fetch_sub(layout.size(), Relaxed);
        out
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

const ROWS: usize = 1_000_000;
const FILE_STEP: f64 = 0.999e-3;
const SAMPLE: f64 = 1e-3;
const SAMPLES: usize = 998_001;

/// The child: `--child load <csv> <report>` loads and writes the heap's added peak (bytes) to
/// `report`; `--child start` only starts.
fn child(args: &[String]) {
    if args[0] != "load" {
        return;
    }
    let path = Path::new(&args[1]);
    let req = Request {
        path,
        shown: "bench.csv",
        key: "solvers.imported.bench",
        time: TimeVar::T,
        columns: Columns::defaults(TimeVar::T),
        angles: Angles::Rad,
        omega: 1.0,
    };
    let before = HELD.load(Relaxed);
    PEAK.store(before, Relaxed);
    let imported = load(&req, |k| k as f64 * SAMPLE, SAMPLES).expect("the file loads");
    let peak = PEAK.load(Relaxed) - before;
    assert_eq!(imported.states.len(), SAMPLES);
    std::fs::write(
        &args[2],
        format!("{peak} {} {:?}", imported.method, imported.estimate),
    )
    .unwrap();
}

fn write_csv(path: &Path, rates: bool) {
    let mut out = std::io::BufWriter::new(std::fs::File::create(path).unwrap());
    writeln!(
        out,
        "t,theta,phi{}",
        if rates { ",theta_dot,phi_dot" } else { "" }
    )
    .unwrap();
    for k in 0..ROWS {
        let t = k as f64 * FILE_STEP;
        let (th, ph) = (
            (3.0 * t).sin() + 0.2 * (7.0 * t).cos(),
            0.8 * (2.0 * t).sin(),
        );
        write!(out, "{t},{th},{ph}").unwrap();
        if rates {
            let (dth, dph) = (
                3.0 * (3.0 * t).cos() - 1.4 * (7.0 * t).sin(),
                1.6 * (2.0 * t).cos(),
            );
            write!(out, ",{dth},{dph}").unwrap();
        }
        writeln!(out).unwrap();
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if let Some(i) = args.iter().position(|a| a == "--child") {
        child(&args[i + 1..]);
        return;
    }
    // Under `cargo bench` libtest passes --bench; `cargo test --benches` passes nothing: only
    // measure when asked to.
    if !args.iter().any(|a| a == "--bench") {
        return;
    }
    let me = std::env::current_exe().unwrap();
    let me = me.to_str().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let mut worst: f64 = 0.0;
    for rates in [true, false] {
        let csv = dir.path().join("import.csv");
        write_csv(&csv, rates);
        let bytes = std::fs::metadata(&csv).unwrap().len();
        let report = dir.path().join("report");
        let (start_kib, _) = rss::peak_kib(me, &["--child".as_ref(), "start".as_ref()]);
        let (load_kib, secs) = rss::peak_kib(
            me,
            &[
                "--child".as_ref(),
                "load".as_ref(),
                csv.as_os_str(),
                report.as_os_str(),
            ],
        );
        let text = std::fs::read_to_string(&report).unwrap();
        let (heap, rest) = text.split_once(' ').unwrap();
        let heap_mb = heap.parse::<f64>().unwrap() / 1e6;
        let rss_mb = (load_kib - start_kib) as f64 * 1024.0 / 1e6;
        println!(
            "{ROWS} rows{} ({:.0} MB) onto {SAMPLES} samples: peak RSS added {rss_mb:.1} MB, \
             heap peak added {heap_mb:.1} MB ({secs:.1} s; {rest})",
            if rates { " with rates" } else { ", no rates" },
            bytes as f64 / 1e6
        );
        worst = worst.max(rss_mb).max(heap_mb);
    }
    let target = 100.0;
    let met = worst <= target;
    println!(
        "largest added: {worst:.1} MB (target <= {target} MB: {})",
        if met { "met" } else { "MISSED" }
    );
    if !met {
        std::process::exit(1);
    }
}
