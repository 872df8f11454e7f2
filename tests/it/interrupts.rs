//! Interrupted and concurrent writers: SIGINT and SIGTERM remove the staging entries and exit
//! 130 and 143 with the old outputs intact; a staging entry is stale only when nobody holds its
//! lock (a live owner in another PID namespace or on another node keeps it); stale partial
//! files in sweep folders are removed by the next writer; and a second sweep into a folder
//! where one is journaling is refused at once, the first finishing with all its points.

use std::path::{Path, PathBuf};
use std::process::{Child, Stdio};
use std::time::{Duration, Instant};

use crate::folders::{hold_lock, names_in, scenario_named, shipped_path, solidpend, stderr_of};

/// The binary started with SIGINT and SIGTERM at their default disposition, as from a
/// terminal. The test process may have been started ignoring SIGINT (a non-interactive shell
/// ignores it in a background job, `cmd &`), and the binary rightly keeps an inherited
/// SIG_IGN: on a fresh clone run from such a script this test saw exit 0 instead of 130.
fn spawn(args: &[&std::ffi::OsStr]) -> Child {
    use std::os::unix::process::CommandExt as _;
    let mut command = std::process::Command::new(assert_cmd::cargo::cargo_bin("solidpend"));
    command
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    // SAFETY: signal(2) is async-signal-safe, as pre_exec requires; nothing is allocated.
    unsafe {
        command.pre_exec(|| {
            libc::signal(libc::SIGINT, libc::SIG_DFL);
            libc::signal(libc::SIGTERM, libc::SIG_DFL);
            Ok(())
        });
    }
    command.spawn().unwrap()
}

/// Waits until `ready` holds, polling. The bound only turns a hang into a failure: the
/// condition holds within milliseconds of a start.
fn wait_for(what: &str, mut ready: impl FnMut() -> bool) {
    let start = Instant::now();
    while !ready() {
        assert!(start.elapsed() < Duration::from_secs(60), "never: {what}");
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// The child's exit, killing it if it has not exited in a minute (so a broken handler fails
/// the test instead of hanging it).
fn exit_of(mut child: Child) -> (Option<i32>, String) {
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let mut err = String::new();
            use std::io::Read as _;
            child
                .stderr
                .take()
                .unwrap()
                .read_to_string(&mut err)
                .unwrap();
            return (status.code(), err);
        }
        if start.elapsed() > Duration::from_secs(60) {
            let _ = child.kill();
        }
        std::thread::sleep(Duration::from_millis(10));
    }
}

fn staging_in(dir: &Path) -> Vec<String> {
    names_in(dir)
        .into_iter()
        .filter(|n| n.contains(".partial-"))
        .collect()
}

/// fast-mode named `name` with rk4 at dt = 1e-6 s over its 20 s: 2e7 steps, seconds of work,
/// so that a signal arrives while the staging folder is being written.
fn slow_scenario(dir: &Path, name: &str) -> PathBuf {
    let path = dir.join(format!("{name}.toml"));
    scenario_named("fast-mode", name, &path);
    let text = std::fs::read_to_string(&path)
        .unwrap()
        .replace("rk4 = { dt = 1e-3 }", "rk4 = { dt = 1e-6 }");
    std::fs::write(&path, text).unwrap();
    path
}

/// A sweep of four points of rk4 at dt = 1e-5 s over 20 s (2e6 steps each, seconds in all at
/// one worker), named `name`.
fn slow_sweep(dir: &Path, name: &str) -> PathBuf {
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(
        &path,
        format!(
            "name = \"{name}\"\nbase = {:?}\nsolvers = [\"rk4\"]\n[[axis]]\nkey = \"anchor.a\"\n\
             values = [0.12, 0.13, 0.14, 0.15]\n[set]\n\"solvers.rk4.dt\" = 1e-5\n",
            shipped_path("fast-mode").display().to_string()
        ),
    )
    .unwrap();
    path
}

/// Defect 11: after SIGINT or SIGTERM during `run` a `.<name>.partial-*` folder stayed; the
/// run must remove it, exit 130 or 143, and leave the old folder as it was.
#[test]
fn sigint_and_sigterm_stop_a_run_leaving_the_old_folder_and_no_staging() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let scenario = slow_scenario(dir.path(), "slow");
    // The old folder: the same name, written by a quick run (rk4 only at its own dt).
    let quick = dir.path().join("quick.toml");
    scenario_named("fast-mode", "slow", &quick);
    solidpend()
        .args(["run", "--solvers", "rk4", "--convergence", "1"])
        .arg(&quick)
        .arg("--out")
        .arg(&out)
        .assert()
        .success();
    let before = std::fs::read(out.join("slow/summary.json")).unwrap();
    for (signal, code) in [(libc::SIGINT, 130), (libc::SIGTERM, 143)] {
        let child = spawn(&[
            "run".as_ref(),
            "--solvers".as_ref(),
            "rk4".as_ref(),
            "--convergence".as_ref(),
            "1".as_ref(),
            scenario.as_os_str(),
            "--out".as_ref(),
            out.as_os_str(),
        ]);
        wait_for("a staging folder", || !staging_in(&out).is_empty());
        // SAFETY: a signal to the child this test spawned.
        assert_eq!(unsafe { libc::kill(child.id() as i32, signal) }, 0);
        let (status, err) = exit_of(child);
        assert_eq!(status, Some(code), "signal {signal}: {err}");
        assert!(staging_in(&out).is_empty(), "left: {:?}", names_in(&out));
        assert_eq!(
            std::fs::read(out.join("slow/summary.json")).unwrap(),
            before
        );
    }
}

/// Defect 11, for sweeps: SIGTERM stops a sweep with exit 143 and no partial file, keeping
/// the rows journaled so far for a resume; and a partial file a killed writer left in a sweep
/// folder (its lock free) is removed by the next sweep there.
#[test]
fn a_stopped_sweep_leaves_no_partial_files_and_stale_ones_are_removed() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let sweep = slow_sweep(dir.path(), "stopped");
    let folder = out.join("stopped");
    let child = spawn(&[
        "sweep".as_ref(),
        sweep.as_os_str(),
        "--jobs".as_ref(),
        "1".as_ref(),
        "--out".as_ref(),
        out.as_os_str(),
    ]);
    wait_for("the journal", || folder.join("points.csv").is_file());
    // SAFETY: a signal to the child this test spawned.
    assert_eq!(unsafe { libc::kill(child.id() as i32, libc::SIGTERM) }, 0);
    let (status, err) = exit_of(child);
    assert_eq!(status, Some(143), "{err}");
    assert!(
        staging_in(&folder).is_empty(),
        "left: {:?}",
        names_in(&folder)
    );
    assert!(folder.join("points.csv").is_file(), "the journal is gone");
    // What a SIGKILL during the journal's rewrite leaves: a partial nobody holds.
    let stale = folder.join(".points.csv.partial-4194305-x1y2z3");
    std::fs::write(&stale, "point,solver\n1,rk4\n").unwrap();
    // The same sweep resumes, and removes it.
    solidpend()
        .arg("sweep")
        .arg(&sweep)
        .arg("--out")
        .arg(&out)
        .assert()
        .success();
    assert!(!stale.exists(), "the stale partial survived the rerun");
}

/// Defect 9: the stale-staging clean-up judged a staging folder by its pid, so a live run in
/// another PID namespace (or on another node of a shared file system) lost its folder. A
/// staging folder is stale only when nobody holds its lock.
#[test]
fn a_staging_folder_is_stale_only_when_nobody_holds_its_lock() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path();
    // No process has this pid here (above Linux's largest pid_max, 2^22), as a writer in
    // another namespace looks; one holds its lock (this test), the other's is free.
    let held = out.join(".fast-mode.partial-4194305-held");
    let free = out.join(".fast-mode.partial-4194305-free");
    for d in [&held, &free] {
        std::fs::create_dir(d).unwrap();
        std::fs::write(d.join("reference.csv"), "t,theta\n0,").unwrap();
    }
    let _lock = hold_lock(&held);
    solidpend()
        .args(["run", "--solvers", "rk4", "--convergence", "1"])
        .arg(shipped_path("fast-mode"))
        .arg("--out")
        .arg(out)
        .assert()
        .success();
    assert!(
        held.join("reference.csv").is_file(),
        "a live writer's staging folder was removed"
    );
    assert!(!free.exists(), "a stale staging folder was kept");
}

/// Defect 8: a second sweep into a folder where one is running replaced its journal, and the
/// first lost its work and exited 2. The second is refused at once (waiting would only let it
/// redo the first's points), and the first finishes with every point.
#[test]
fn a_second_sweep_into_a_running_sweeps_folder_is_refused_at_once() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let sweep = slow_sweep(dir.path(), "busy");
    let folder = out.join("busy");
    let first = spawn(&[
        "sweep".as_ref(),
        sweep.as_os_str(),
        "--jobs".as_ref(),
        "1".as_ref(),
        "--out".as_ref(),
        out.as_os_str(),
    ]);
    wait_for("the first sweep's journal", || {
        folder.join("points.csv").is_file()
    });
    let assert = solidpend()
        .args(["sweep", "--jobs", "1"])
        .arg(&sweep)
        .arg("--out")
        .arg(&out)
        .assert()
        .code(2);
    let err = stderr_of(&assert);
    assert!(err.contains("another sweep is running there"), "{err}");
    assert!(err.contains("busy/points.csv"), "{err}");
    let (status, err) = exit_of(first);
    assert_eq!(status, Some(0), "the first sweep: {err}");
    let points = std::fs::read_to_string(folder.join("points.csv")).unwrap();
    // Each of the four points has its rk4 row.
    assert_eq!(
        points.lines().filter(|l| l.contains(",rk4,ok,")).count(),
        4,
        "{points}"
    );
}
