//! Requests past the tool's limits, refused with exit code 2 before any work: `--jobs` above
//! four workers per core, or a worker pool that a thread or memory limit keeps from starting,
//! for every command that takes `--jobs`; a `convergence --levels` whose finest level takes
//! more steps than `run --convergence` allows; an input larger than the size its file system
//! lists. The binary runs as a child under an address-space limit (RLIMIT_AS, which binds
//! root too, unlike RLIMIT_NPROC), so that a build that spawned threads without bound fails
//! quickly instead of stalling the machine.

use std::os::unix::process::CommandExt as _;
use std::path::{Path, PathBuf};
use std::time::Duration;

use assert_cmd::Command;

/// The address space a child may map, bytes: a refusal needs a few tens of MiB (measured: a
/// `check --jobs 8` runs whole under 40 MiB), and 1 GiB stops an unbounded thread spawn at
/// about 500 threads of 2 MiB stacks.
const CHILD_AS_BYTES: u64 = 1 << 30;

/// The stack each new thread asks for (RUST_MIN_STACK, read by std and so by rayon), bytes:
/// twice [`CHILD_AS_BYTES`], so that no worker thread can start, whatever the binary's size.
const UNSTARTABLE_STACK: u64 = 2 << 30;

/// The binary, run with its address space limited to `limit` bytes.
fn limited(limit: u64) -> Command {
    let mut cmd = std::process::Command::new(env!("CARGO_BIN_EXE_solidpend"));
    // SAFETY: setrlimit is async-signal-safe, and the closure allocates nothing.
    unsafe {
        cmd.pre_exec(move || {
            let l = libc::rlimit {
                rlim_cur: limit,
                rlim_max: limit,
            };
            if libc::setrlimit(libc::RLIMIT_AS, &l) == 0 {
                Ok(())
            } else {
                Err(std::io::Error::last_os_error())
            }
        });
    }
    let mut cmd = Command::from_std(cmd);
    cmd.timeout(Duration::from_secs(60));
    cmd
}

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

/// Every command that takes `--jobs`, with a valid input each and `--out` (where it has one)
/// at `out`.
fn commands_with_jobs(out: &Path) -> Vec<Vec<String>> {
    let out = out.display().to_string();
    let arg = |p: &str| repo(p).display().to_string();
    vec![
        vec![
            "run".into(),
            arg("scenarios/fast-mode.toml"),
            "--out".into(),
            out.clone(),
        ],
        vec!["check".into(), arg("scenarios/fast-mode.toml")],
        vec![
            "sweep".into(),
            arg("sweeps/engine-dt.toml"),
            "--out".into(),
            out.clone(),
        ],
        vec![
            "claims".into(),
            arg("claims/paper.toml"),
            "--out".into(),
            out,
        ],
    ]
}

fn stderr_of(assert: &assert_cmd::assert::Assert) -> String {
    String::from_utf8_lossy(&assert.get_output().stderr).into_owned()
}

#[test]
fn jobs_above_four_per_core_are_refused_by_every_command() {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let cap = 4 * cores;
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    for args in commands_with_jobs(&out) {
        // The probe's value first: the old build spawned threads until the limit stopped it.
        for jobs in [u64::MAX.to_string(), (cap + 1).to_string()] {
            let assert = limited(CHILD_AS_BYTES)
                .args(&args)
                .args(["--jobs", &jobs])
                .assert()
                .code(2);
            let err = stderr_of(&assert);
            assert!(
                err.contains(&format!(
                    "--jobs {jobs}: at most {cap} workers (4 x this machine's {cores} cores)"
                )),
                "{} --jobs {jobs}: {err}",
                args[0]
            );
            assert!(!err.contains("panicked"), "{err}");
            assert!(!out.exists(), "{}: wrote {}", args[0], out.display());
        }
    }
}

#[test]
fn a_worker_pool_that_cannot_start_is_refused_naming_jobs() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    for args in commands_with_jobs(&out) {
        for jobs in [Some("2"), None] {
            let assert = limited(CHILD_AS_BYTES)
                .env("RUST_MIN_STACK", UNSTARTABLE_STACK.to_string())
                .args(&args)
                .args(jobs.map(|j| ["--jobs", j]).into_iter().flatten())
                .assert()
                .code(2);
            let err = stderr_of(&assert);
            let expect = match jobs {
                Some(j) => format!("--jobs {j}: cannot start {j} worker thread(s)"),
                None => "(the default, this machine's cores): cannot start".to_string(),
            };
            assert!(err.contains(&expect), "{} {jobs:?}: {err}", args[0]);
            assert!(err.contains("give a smaller --jobs"), "{err}");
            assert!(!err.contains("panicked"), "{err}");
            assert!(!out.exists(), "{}: wrote {}", args[0], out.display());
        }
    }
}

/// 1000 s at rk4's dt = 2e-5 s is 5e7 steps; a sixth level (dt/32) is 1.6e9, past the 1e9
/// every run may take, at `run --convergence 6` as at `convergence --levels 6`. paper-ode's
/// own dt is coarse, but rk4 is refined beside it for the work-precision plot.
const LONG: &str = r#"name = "long"
[string]
length = 1.0
[body]
mass = 2.0
inertia = 0.5
com_distance = 2.0
[anchor]
a = 0.1
b = 0.08
omega = 2.0
[initial]
theta = 0.05
[time]
duration = 1000.0
sample = 1.0
[solvers]
rk4 = { dt = 2e-5 }
paper-ode = { dt = 1e-2 }
"#;

#[test]
fn convergence_levels_obey_the_step_limit_of_run_convergence() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("long.toml");
    std::fs::write(&file, LONG).unwrap();
    let out = dir.path().join("out");
    let refusal = |args: &[&str]| {
        let assert = limited(CHILD_AS_BYTES)
            .args(args)
            .arg(&file)
            .arg("--out")
            .arg(&out)
            .assert()
            .code(2);
        assert!(!out.exists(), "{args:?} wrote {}", out.display());
        stderr_of(&assert)
    };
    // The study first: the old build ran it without bound (the timeout ends it).
    let study = refusal(&["convergence", "--levels", "6"]);
    assert!(
        study.contains(
            "--levels = 6: gives rk4 1.6e9 steps at its finest dt = 6.25e-7 s; at most 1e9 are allowed"
        ),
        "{study}"
    );
    let run = refusal(&["run", "--convergence", "6"]);
    assert_eq!(study, run.replace("--convergence = 6", "--levels = 6"));
    let beside = refusal(&["convergence", "--solver", "paper-ode", "--levels", "6"]);
    assert_eq!(beside, study);
}

/// `/proc` files list a size of 0 whatever they hold: the limit is on the bytes read.
#[test]
fn an_input_past_the_size_limit_is_refused_whatever_size_it_lists() {
    let path = Path::new("/proc/kallsyms");
    let listed = std::fs::metadata(path).unwrap().len();
    let held = std::fs::read(path).unwrap().len();
    assert!(
        listed == 0 && held > 1 << 20,
        "the test needs a /proc file over 1 MiB: {listed} listed, {held} held"
    );
    let assert = limited(CHILD_AS_BYTES)
        .arg("explain")
        .arg(path)
        .assert()
        .code(2);
    let err = stderr_of(&assert);
    assert!(
        err.contains("/proc/kallsyms: holds more than 1048576 bytes (its listed size was 0)"),
        "{err}"
    );
}
