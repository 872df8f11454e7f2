//! Writing outputs safely: nothing planted at a temporary's name is followed, concurrent
//! writers of one folder all complete with the folder never missing, staging folders of dead
//! processes are cleaned, `--junit` refuses a folder or the scenario itself, `convergence`
//! keeps its plots where `run` does not delete them; every command writes only a folder of its
//! own kind (its marker), never through a link, never one holding its input; FIFOs and folders
//! where an output folder's files go are refused without blocking; and every output gets the
//! modes the umask leaves. Interruptions, locks and staleness are in `interrupts.rs`.

use std::os::unix::fs::symlink;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};

use assert_cmd::Command;

use solidpend::output::{self, Kind};

/// The staging name the writer used before: `.<file>.partial-<pid>`, predictable from the pid.
fn predictable(path: &Path) -> std::path::PathBuf {
    let name = path.file_name().unwrap().to_string_lossy();
    path.with_file_name(format!(".{name}.partial-{}", std::process::id()))
}

#[test]
fn a_symlink_planted_at_a_temporary_name_is_not_followed() {
    let dir = tempfile::tempdir().unwrap();
    let victim = dir.path().join("victim.txt");
    std::fs::write(&victim, "precious").unwrap();
    let target = dir.path().join("junit.xml");
    symlink(&victim, predictable(&target)).unwrap();
    output::write_file(&target, b"<testsuites/>").unwrap();
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "precious");
    let meta = std::fs::symlink_metadata(&target).unwrap();
    assert!(
        meta.is_file(),
        "the result must be a regular file, not a link"
    );
    assert_eq!(std::fs::read(&target).unwrap(), b"<testsuites/>");
    // A link at the final name is replaced, not written through.
    let link = dir.path().join("plot.svg");
    symlink(&victim, &link).unwrap();
    output::write_file(&link, b"<svg/>").unwrap();
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "precious");
    assert!(std::fs::symlink_metadata(&link).unwrap().is_file());
    // A folder at the final name is refused, and left alone.
    let folder = dir.path().join("folder");
    std::fs::create_dir(&folder).unwrap();
    let e = output::write_file(&folder, b"x").unwrap_err();
    assert!(e.to_string().contains("is a folder"), "{e}");
    assert!(folder.is_dir());
}

/// Eight writers of one folder, five times each: every write completes, a reader never
/// finds the folder missing, and nothing is left beside it.
#[test]
fn concurrent_writers_of_one_folder_all_complete_and_it_is_never_missing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path();
    output::write_scenario(
        out,
        "s",
        Kind::RunReport,
        &[("a.txt".into(), b"0".to_vec())],
    )
    .unwrap();
    let done = AtomicBool::new(false);
    let missing = AtomicBool::new(false);
    std::thread::scope(|scope| {
        scope.spawn(|| {
            while !done.load(Ordering::Relaxed) {
                if !out.join("s/a.txt").is_file() {
                    missing.store(true, Ordering::Relaxed);
                }
            }
        });
        let writers: Vec<_> = (0..8)
            .map(|w| {
                scope.spawn(move || {
                    (0..5).try_for_each(|k| {
                        let bytes = format!("{w}-{k}").into_bytes();
                        output::write_scenario(
                            out,
                            "s",
                            Kind::RunReport,
                            &[("a.txt".into(), bytes)],
                        )
                        .map(|_| ())
                        .map_err(|e| format!("writer {w}, write {k}: {e}"))
                    })
                })
            })
            .collect();
        let results: Vec<Result<(), String>> =
            writers.into_iter().map(|w| w.join().unwrap()).collect();
        // Stop the reader before any assertion, so that a failure cannot hang the scope.
        done.store(true, Ordering::Relaxed);
        for r in results {
            r.unwrap();
        }
    });
    assert!(!missing.load(Ordering::Relaxed), "a reader found no folder");
    let left: Vec<String> = std::fs::read_dir(out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n != "s")
        .collect();
    assert!(left.is_empty(), "left behind: {left:?}");
    let last = std::fs::read_to_string(out.join("s/a.txt")).unwrap();
    assert!(last.ends_with("-4"), "{last}");
}

#[test]
fn staging_folders_of_dead_processes_are_removed() {
    let dir = tempfile::tempdir().unwrap();
    let mut child = std::process::Command::new("true").spawn().unwrap();
    let dead = child.id();
    child.wait().unwrap();
    for stale in [
        format!(".s.partial-{dead}-abc123"),
        format!(".s.partial-{dead}"),
        format!(".s.old-{dead}"),
    ] {
        std::fs::create_dir(dir.path().join(&stale)).unwrap();
        std::fs::write(dir.path().join(&stale).join("half.csv"), "t,theta\n0,").unwrap();
    }
    // A live process's staging folder (ours, whose lock we hold) is not touched.
    let live = dir
        .path()
        .join(format!(".s.partial-{}-keep", std::process::id()));
    std::fs::create_dir(&live).unwrap();
    let _held = hold_lock(&live);
    output::write_scenario(
        dir.path(),
        "s",
        Kind::RunReport,
        &[("a.txt".into(), b"1".to_vec())],
    )
    .unwrap();
    assert!(
        !dir.path()
            .join(format!(".s.partial-{dead}-abc123"))
            .exists()
    );
    assert!(!dir.path().join(format!(".s.partial-{dead}")).exists());
    assert!(!dir.path().join(format!(".s.old-{dead}")).exists());
    assert!(live.exists());
}

#[test]
fn junit_refuses_a_folder_or_the_scenario_being_read() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = dir.path().join("fast.toml");
    std::fs::copy(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/fast-mode.toml"),
        &scenario,
    )
    .unwrap();
    let before = std::fs::read(&scenario).unwrap();
    for (junit, expected) in [
        (scenario.clone(), "is one of the scenario files"),
        (dir.path().to_path_buf(), "is a folder"),
    ] {
        let assert = Command::cargo_bin("solidpend")
            .unwrap()
            .arg("check")
            .arg(&scenario)
            .arg("--junit")
            .arg(&junit)
            .assert()
            .code(2);
        let err = String::from_utf8_lossy(&assert.get_output().stderr).to_string();
        assert!(err.contains(expected), "{err}");
    }
    assert_eq!(std::fs::read(&scenario).unwrap(), before);
}

#[test]
fn run_keeps_the_plots_of_a_convergence_study() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/fast-mode.toml");
    let bin = || Command::cargo_bin("solidpend").unwrap();
    bin()
        .args([
            "convergence",
            scenario.to_str().unwrap(),
            "--levels",
            "3",
            "--out",
        ])
        .arg(dir.path())
        .assert()
        .success();
    bin()
        .args(["run", scenario.to_str().unwrap(), "--out"])
        .arg(dir.path())
        .assert()
        .success();
    for f in ["rk4-convergence.svg", "rk4-work-precision.svg"] {
        assert!(
            dir.path().join("fast-mode-convergence").join(f).is_file(),
            "{f} was deleted"
        );
    }
    assert!(dir.path().join("fast-mode/summary.json").is_file());
}

#[test]
fn a_write_that_fails_while_the_csvs_stream_keeps_the_old_folder_and_leaves_nothing() {
    // The CSVs are written as the solvers run, so a failing write (a full disk; here a file
    // size limit, RLIMIT_FSIZE = 64 KiB, with SIGXFSZ ignored so that write returns EFBIG)
    // comes mid-run: the run must fail naming the file, the old folder must stay as it was,
    // and no staging folder may be left. reference.csv of the default run is about 270 KB.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    Command::cargo_bin("solidpend")
        .unwrap()
        .args(["run", "--solvers", "rk4", "--convergence", "1", "--out"])
        .arg(&out)
        .assert()
        .success();
    let folder = out.join("paper-h200");
    let before = std::fs::read(folder.join("reference.csv")).unwrap();
    let mut cmd = std::process::Command::new(assert_cmd::cargo::cargo_bin("solidpend"));
    cmd.args(["run", "--solvers", "rk4", "--convergence", "1", "--out"])
        .arg(&out);
    use std::os::unix::process::CommandExt as _;
    // SAFETY: between fork and exec only async-signal-safe calls: signal and setrlimit.
    unsafe {
        cmd.pre_exec(|| {
            libc::signal(libc::SIGXFSZ, libc::SIG_IGN);
            let limit = libc::rlimit {
                rlim_cur: 64 * 1024,
                rlim_max: 64 * 1024,
            };
            if libc::setrlimit(libc::RLIMIT_FSIZE, &limit) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            Ok(())
        });
    }
    let result = cmd.output().unwrap();
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert_eq!(result.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("paper-h200/reference.csv") || stderr.contains("paper-h200/rk4.csv"),
        "{stderr}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(std::fs::read(folder.join("reference.csv")).unwrap(), before);
    let left: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(left, vec!["paper-h200".to_string()], "{left:?}");
}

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
