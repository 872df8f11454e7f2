//! Every command writes only a folder of its own kind (the `.solidpend` marker), never through
//! a link, never one holding its input; FIFOs and folders where an output folder's files go
//! are refused without blocking; and every output gets the modes the umask leaves. The shared
//! fixtures of these and of `interrupts.rs` are here too.

use std::os::unix::fs::symlink;
use std::path::Path;

use assert_cmd::Command;

use solidpend::output::{self, Kind};

/// The shipped scenario file `name` (file stem under `scenarios/`).
pub(crate) fn shipped_path(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join(format!("{name}.toml"))
}

/// Holds the flock of `path` (a folder or a file) until the returned descriptor is dropped,
/// as a live writer holds its staging entry's.
pub(crate) fn hold_lock(path: &Path) -> std::fs::File {
    use std::os::fd::AsRawFd as _;
    let file = std::fs::File::open(path).unwrap();
    // SAFETY: flock on a descriptor owned here.
    assert_eq!(unsafe { libc::flock(file.as_raw_fd(), libc::LOCK_EX) }, 0);
    file
}

pub(crate) fn solidpend() -> Command {
    Command::cargo_bin("solidpend").unwrap()
}

pub(crate) fn stderr_of(assert: &assert_cmd::assert::Assert) -> String {
    String::from_utf8_lossy(&assert.get_output().stderr).into_owned()
}

/// Every name in `dir`, sorted.
pub(crate) fn names_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// A copy of the shipped scenario `from`, named `name`, at `path`.
pub(crate) fn scenario_named(from: &str, name: &str, path: &Path) {
    let text = std::fs::read_to_string(shipped_path(from)).unwrap();
    let text = text.replacen(
        &format!("name = \"{from}\""),
        &format!("name = \"{name}\""),
        1,
    );
    std::fs::write(path, text).unwrap();
}

/// The ten-point sweep of the three series (a quarter of a second), named `name`, in `dir`.
pub(crate) fn small_sweep(dir: &Path, name: &str) -> std::path::PathBuf {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/slurm-sweep.toml"),
    )
    .unwrap()
    .replace("name = \"slurm-check\"", &format!("name = \"{name}\""))
    .replace(
        "\"../../scenarios/paper-h200.toml\"",
        &format!("{:?}", shipped_path("paper-h200").display().to_string()),
    );
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    path
}

/// Defect 1: `run` replaced whatever folder stood at DIR/<name> (a user's files, a sweep, the
/// folder holding its own scenario) with exit 0.
#[test]
fn run_replaces_only_a_run_report_that_does_not_hold_its_input() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path();
    // A user's folder of the scenario's name.
    let mine = out.join("fast-mode");
    std::fs::create_dir(&mine).unwrap();
    std::fs::write(mine.join("notes.txt"), "mine").unwrap();
    let assert = solidpend()
        .arg("run")
        .arg(shipped_path("fast-mode"))
        .arg("--out")
        .arg(out)
        .assert()
        .code(2);
    let err = stderr_of(&assert);
    assert!(
        err.contains("fast-mode: is a folder solidpend did not write"),
        "{err}"
    );
    assert!(err.contains("move it aside or use another --out"), "{err}");
    assert_eq!(
        std::fs::read_to_string(mine.join("notes.txt")).unwrap(),
        "mine"
    );
    assert_eq!(names_in(out), vec!["fast-mode"]);
    // `run inner/sc.toml --out .` with the scenario named `inner`, the folder a run report.
    let inner = out.join("inner");
    std::fs::create_dir(&inner).unwrap();
    std::fs::write(inner.join(output::MARKER), Kind::RunReport.marker()).unwrap();
    let scenario = inner.join("sc.toml");
    scenario_named("fast-mode", "inner", &scenario);
    let assert = solidpend()
        .arg("run")
        .arg(&scenario)
        .arg("--out")
        .arg(out)
        .assert()
        .code(2);
    let err = stderr_of(&assert);
    assert!(err.contains("an input of this command"), "{err}");
    assert!(scenario.is_file(), "the scenario was deleted");
    // Its own kind of folder is replaced.
    std::fs::remove_dir_all(&mine).unwrap();
    for _ in 0..2 {
        solidpend()
            .args(["run", "--solvers", "rk4"])
            .arg(shipped_path("fast-mode"))
            .arg("--out")
            .arg(out)
            .assert()
            .success();
    }
    assert_eq!(
        std::fs::read(mine.join(output::MARKER)).unwrap(),
        Kind::RunReport.marker()
    );
}

/// Defect 2: `sweep` and `convergence` wrote through a symlink at DIR/<name>, overwriting
/// same-named files in the folder it points to.
#[test]
fn sweep_and_convergence_refuse_a_symlink_at_their_folder() {
    let dir = tempfile::tempdir().unwrap();
    let victim = dir.path().join("victim");
    std::fs::create_dir(&victim).unwrap();
    for f in ["points.csv", "rk4-convergence.svg"] {
        std::fs::write(victim.join(f), "precious").unwrap();
    }
    let out = dir.path().join("out");
    std::fs::create_dir(&out).unwrap();
    let sweep = small_sweep(dir.path(), "linked");
    symlink(&victim, out.join("linked")).unwrap();
    symlink(&victim, out.join("fast-mode-convergence")).unwrap();
    let runs: [Vec<std::ffi::OsString>; 2] = [
        vec!["sweep".into(), sweep.into()],
        vec![
            "convergence".into(),
            shipped_path("fast-mode").into(),
            "--levels".into(),
            "3".into(),
        ],
    ];
    for args in runs {
        let assert = solidpend()
            .args(&args)
            .arg("--out")
            .arg(&out)
            .assert()
            .code(2);
        let err = stderr_of(&assert);
        assert!(err.contains("is a symbolic link"), "{args:?}: {err}");
    }
    assert_eq!(names_in(&victim), vec!["points.csv", "rk4-convergence.svg"]);
    for f in ["points.csv", "rk4-convergence.svg"] {
        assert_eq!(std::fs::read_to_string(victim.join(f)).unwrap(), "precious");
    }
}

/// Defect 3: `sweep` wrote into a run report of the same name, leaving a mixed folder; each
/// command must refuse a folder of another kind.
#[test]
fn each_command_refuses_a_folder_of_another_kind() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    // A run report named like the sweep, and a sweep folder named like the scenario.
    let sweep = small_sweep(dir.path(), "fast-mode");
    solidpend()
        .args(["run", "--solvers", "rk4", "--convergence", "1"])
        .arg(shipped_path("fast-mode"))
        .arg("--out")
        .arg(&out)
        .assert()
        .success();
    let report = names_in(&out.join("fast-mode"));
    let assert = solidpend()
        .arg("sweep")
        .arg(&sweep)
        .arg("--out")
        .arg(&out)
        .assert()
        .code(2);
    let err = stderr_of(&assert);
    assert!(err.contains("is a run report"), "{err}");
    assert_eq!(
        names_in(&out.join("fast-mode")),
        report,
        "the report was mixed"
    );
    // A sweep folder is refused by run, and a convergence folder by run of that name.
    let sweeps = dir.path().join("sweeps");
    solidpend()
        .arg("sweep")
        .arg(&sweep)
        .arg("--out")
        .arg(&sweeps)
        .assert()
        .success();
    let swept = names_in(&sweeps.join("fast-mode"));
    let assert = solidpend()
        .args(["run", "--solvers", "rk4"])
        .arg(shipped_path("fast-mode"))
        .arg("--out")
        .arg(&sweeps)
        .assert()
        .code(2);
    assert!(stderr_of(&assert).contains("is a sweep folder"));
    assert_eq!(names_in(&sweeps.join("fast-mode")), swept);
    let conv = out.join("c-convergence");
    std::fs::create_dir(&conv).unwrap();
    std::fs::write(conv.join(output::MARKER), Kind::RunReport.marker()).unwrap();
    let c = dir.path().join("c.toml");
    scenario_named("fast-mode", "c", &c);
    let assert = solidpend()
        .args(["convergence", "--levels", "3"])
        .arg(&c)
        .arg("--out")
        .arg(&out)
        .assert()
        .code(2);
    assert!(stderr_of(&assert).contains("is a run report"));
    assert_eq!(names_in(&conv), vec![output::MARKER]);
}

/// Defect 12: a FIFO at sweep.json, points.csv or timing.csv in a sweep folder (or at a shard)
/// blocked the sweep forever; it must be refused at once, naming it.
#[test]
fn a_fifo_in_a_sweep_folder_is_refused_without_blocking() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let sweep = small_sweep(dir.path(), "piped");
    let folder = out.join("piped");
    for file in [
        "sweep.json",
        "points.csv",
        "timing.csv",
        "shards/1-of-2.csv",
    ] {
        let _ = std::fs::remove_dir_all(&out);
        let sharded = file.starts_with("shards");
        let shard: &[&str] = if sharded { &["--shard", "1/2"] } else { &[] };
        let shards: &[&[&str]] = if sharded {
            &[&["--shard", "1/2"], &["--shard", "2/2"]]
        } else {
            &[&[]]
        };
        for s in shards {
            solidpend()
                .arg("sweep")
                .arg(&sweep)
                .arg("--out")
                .arg(&out)
                .args(*s)
                .assert()
                .success();
        }
        let path = folder.join(file);
        std::fs::remove_file(&path).unwrap();
        let c = std::ffi::CString::new(path.to_str().unwrap()).unwrap();
        // SAFETY: mkfifo on a NUL-terminated path.
        assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
        let mut runs = vec![{
            let mut c = solidpend();
            c.arg("sweep")
                .arg(&sweep)
                .arg("--out")
                .arg(&out)
                .args(shard);
            c
        }];
        if sharded {
            let mut c = solidpend();
            c.arg("sweep-merge").arg(&folder);
            runs.push(c);
        }
        for mut run in runs {
            // A bound on a hang, not a speed test: the refusal takes milliseconds.
            let assert = run
                .timeout(std::time::Duration::from_secs(30))
                .assert()
                .code(2);
            let err = stderr_of(&assert);
            assert!(
                err.contains(file) && err.contains("not a regular file"),
                "{file}: {err}"
            );
        }
    }
}

/// Defect 16: sweep and convergence outputs were created 0600 (tempfile's default) whatever
/// the umask; every file and folder must get what `open(…, 0666)` and `mkdir(…, 0777)` get.
#[test]
fn every_output_gets_the_modes_the_umask_leaves() {
    use std::os::unix::fs::PermissionsExt as _;
    use std::os::unix::process::CommandExt as _;
    for umask in [0o022u32, 0o077] {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("out");
        let sweep = small_sweep(dir.path(), "modes");
        let runs: [Vec<std::ffi::OsString>; 4] = [
            vec![
                "run".into(),
                "--solvers".into(),
                "rk4".into(),
                shipped_path("fast-mode").into(),
            ],
            vec!["sweep".into(), sweep.clone().into()],
            vec!["sweep".into(), sweep.into(), "--shard".into(), "1/2".into()],
            vec![
                "convergence".into(),
                shipped_path("fast-mode").into(),
                "--levels".into(),
                "3".into(),
            ],
        ];
        for args in runs {
            let mut cmd = std::process::Command::new(assert_cmd::cargo::cargo_bin("solidpend"));
            cmd.args(&args).arg("--out").arg(&out);
            // SAFETY: between fork and exec only umask, which is async-signal-safe.
            unsafe {
                cmd.pre_exec(move || {
                    libc::umask(umask as libc::mode_t);
                    Ok(())
                });
            }
            let result = cmd.output().unwrap();
            assert!(
                result.status.success(),
                "{args:?}: {}",
                String::from_utf8_lossy(&result.stderr)
            );
        }
        let mut todo = vec![out.clone()];
        let mut seen = 0;
        while let Some(d) = todo.pop() {
            for e in std::fs::read_dir(&d).unwrap() {
                let e = e.unwrap();
                let meta = e.metadata().unwrap();
                let mode = meta.permissions().mode() & 0o777;
                let (want, what) = if meta.is_dir() {
                    todo.push(e.path());
                    (0o777 & !umask, "folder")
                } else {
                    (0o666 & !umask, "file")
                };
                assert_eq!(
                    mode,
                    want,
                    "umask {umask:03o}: the {what} {} is {mode:03o}",
                    e.path().display()
                );
                seen += 1;
            }
        }
        assert!(seen > 20, "only {seen} entries");
    }
}
