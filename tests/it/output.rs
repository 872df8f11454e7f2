//! Writing outputs safely: nothing planted at a temporary's name is followed, concurrent
//! writers of one folder all complete with the folder never missing, staging folders of dead
//! processes are cleaned, `--junit` refuses a folder or the scenario itself, and
//! `convergence` keeps its plots where `run` does not delete them. The folders' kinds are in
//! `folders.rs`; interruptions, locks and staleness in `interrupts.rs`.

use std::os::unix::fs::symlink;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};

use assert_cmd::Command;

use solidpend::output::{self, Kind};

use crate::folders::hold_lock;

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
