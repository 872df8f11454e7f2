//! The malformed-input corpus, `tests/data/bad/`: every file breaks one rule of a valid
//! scenario (or, under `sweep/`, of a valid sweep) and says, in its first line
//! (`# expect: ...`), the fragment its refusal must contain. Each is refused with exit code 2,
//! a message naming the file, no panic and nothing written. Beside it, the inputs that are not
//! scenario files at all (a device, a folder, a file past the size limit, a file that is not
//! text) and outputs that cannot be written, all refused before any work; messages that quote
//! at most a clipped, escaped excerpt of what a file holds; a failing solver that no longer
//! takes the others' results with it; and a relative bound on a quantity the reference holds
//! at zero, reported as undefined.

use std::path::{Path, PathBuf};

use assert_cmd::Command;

fn solidpend() -> Command {
    Command::cargo_bin("solidpend").unwrap()
}

fn stderr_of(assert: &assert_cmd::assert::Assert) -> String {
    String::from_utf8_lossy(&assert.get_output().stderr).into_owned()
}

/// The corpus files in `tests/data/bad/<under>`, each with the fragment its first line
/// expects; read as bytes, since some are not text on purpose.
fn corpus(under: &str) -> Vec<(PathBuf, String)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/bad")
        .join(under);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
        .into_iter()
        .map(|file| {
            let text = String::from_utf8_lossy(&std::fs::read(&file).unwrap()).into_owned();
            let expect = text
                .lines()
                .next()
                .and_then(|l| l.strip_prefix("# expect: "))
                .unwrap_or_else(|| panic!("{}: no `# expect:` first line", file.display()))
                .to_string();
            (file, expect)
        })
        .collect()
}

#[test]
fn every_file_of_the_corpus_is_refused_with_its_message() {
    let files = corpus("");
    assert!(files.len() >= 81, "the corpus holds {} files", files.len());
    refused_with_their_messages("run", &files);
}

#[test]
fn every_sweep_file_of_the_corpus_is_refused_with_its_message() {
    let files = corpus("sweep");
    assert!(
        files.len() >= 9,
        "the sweep corpus holds {} files",
        files.len()
    );
    refused_with_their_messages("sweep", &files);
}

fn refused_with_their_messages(command: &str, files: &[(PathBuf, String)]) {
    let out = tempfile::tempdir().unwrap();
    for (file, expect) in files {
        let expect = expect.as_str();
        let target = out.path().join("out");
        let assert = solidpend()
            .arg(command)
            .arg(file)
            .arg("--out")
            .arg(&target)
            .assert()
            .code(2);
        let err = stderr_of(&assert);
        let name = file.file_name().unwrap().to_string_lossy();
        assert!(
            err.contains(expect),
            "{name}: expected {expect:?} in\n{err}"
        );
        assert!(
            err.contains(name.as_ref()),
            "{name}: the message names no file: {err}"
        );
        assert!(!err.contains("panicked"), "{name}: {err}");
        assert!(!target.exists(), "{name}: something was written");
    }
}

#[test]
fn inputs_that_are_not_scenario_files_are_refused_before_reading_them() {
    let dir = tempfile::tempdir().unwrap();
    let big = dir.path().join("big.toml");
    // One byte past the 1 MiB limit, all of it a valid TOML comment.
    std::fs::write(&big, format!("#{}\n", "x".repeat(1 << 20))).unwrap();
    let cases: [(PathBuf, &str); 3] = [
        (PathBuf::from("/dev/zero"), "not a regular file"),
        (dir.path().to_path_buf(), "not a regular file"),
        (big, "an input file may hold at most 1048576"),
    ];
    for (input, expect) in cases {
        for command in ["run", "explain"] {
            let out = dir.path().join("out");
            let assert = solidpend()
                .arg(command)
                .arg(&input)
                .args(if command == "run" {
                    vec!["--out".to_string(), out.display().to_string()]
                } else {
                    vec![]
                })
                .timeout(std::time::Duration::from_secs(20))
                .assert()
                .code(2);
            let err = stderr_of(&assert);
            assert!(err.contains(expect), "{command} {}: {err}", input.display());
            assert!(!out.exists());
        }
    }
    // A sweep file is read the same way.
    let assert = solidpend()
        .args(["sweep", "/dev/zero", "--out"])
        .arg(dir.path().join("out"))
        .assert()
        .code(2);
    assert!(stderr_of(&assert).contains("not a regular file"));
}

/// A path may name anything: a file of secrets, the process environment, a line of escape
/// sequences. A message names what is wrong with at most a clipped excerpt of a line
/// (80 characters, `scenario::EXCERPT_CHARS`) with control characters escaped, and a file
/// that is not text is refused before it is parsed, quoting nothing.
#[test]
fn messages_quote_at_most_a_clipped_escaped_excerpt_of_a_file() {
    let dir = tempfile::tempdir().unwrap();
    let refusal = |args: &[&std::ffi::OsStr]| {
        let assert = solidpend()
            .env("SOLIDPEND_PROBE", "environment-secret")
            .args(args)
            .arg("--out")
            .arg(dir.path().join("out"))
            .assert()
            .code(2);
        assert!(!dir.path().join("out").exists());
        stderr_of(&assert)
    };
    // A line shaped like /etc/shadow's, behind a symlink, as a scenario and as a sweep's base.
    let hash = "x".repeat(86);
    let secret_line = format!("root:$6$salt${hash}:19000:0:99999:7:::");
    let secret = dir.path().join("secret");
    std::fs::write(
        &secret,
        format!("{secret_line}\nbin:*:19000:0:99999:7:::\n"),
    )
    .unwrap();
    let link = dir.path().join("shadow.toml");
    std::os::unix::fs::symlink(&secret, &link).unwrap();
    let sweep = dir.path().join("sweep.toml");
    let sweep_of = |base: &str| {
        std::fs::write(
            &sweep,
            format!(
                "base = {base:?}\nsolvers = [\"rk4\"]\n[[axis]]\nkey = \"g\"\nvalues = [9.81]\n"
            ),
        )
        .unwrap();
    };
    sweep_of("shadow.toml");
    for args in [
        vec!["run".as_ref(), link.as_os_str()],
        vec!["sweep".as_ref(), sweep.as_os_str()],
    ] {
        let err = refusal(&args);
        assert!(err.contains("line 1, column"), "{err}");
        assert!(
            !err.contains(&secret_line),
            "the whole line is quoted: {err}"
        );
        assert!(!err.contains(&hash), "the whole hash is quoted: {err}");
        assert!(!err.contains("bin:*"), "another line is quoted: {err}");
    }
    // The environment, NUL-separated in one line: refused as not text, nothing of it quoted.
    sweep_of("/proc/self/environ");
    let err = refusal(&["sweep".as_ref(), sweep.as_os_str()]);
    assert!(
        err.contains("not a text file (a NUL byte at byte offset"),
        "{err}"
    );
    assert!(
        !err.contains("environment-secret") && !err.contains('\0'),
        "{err}"
    );
    // Escape sequences that would clear the terminal, and a value 1000 characters long.
    let scenario = dir.path().join("odd.toml");
    for (text, absent, present) in [
        (
            "name = \"odd\"\ng = \"\x1b[2J\x1b[H\"\n".to_string(),
            "\x1b",
            "\\u{1b}[2J",
        ),
        (
            format!("name = \"odd\"\ng = \"{}\"\n", "v".repeat(1000)),
            &*"v".repeat(81),
            "v...",
        ),
    ] {
        std::fs::write(&scenario, &text).unwrap();
        let err = refusal(&["run".as_ref(), scenario.as_os_str()]);
        assert!(err.contains("odd.toml: "), "{err}");
        assert!(!err.contains(absent), "{err:?}");
        assert!(err.contains(present), "{err:?}");
    }
}

#[test]
fn outputs_that_cannot_be_written_are_refused_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("a-file");
    std::fs::write(&file, "x").unwrap();
    let scenario = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/fast-mode.toml");
    for (args, expect) in [
        (
            vec![
                "run".to_string(),
                "--out".into(),
                file.display().to_string(),
            ],
            "--out",
        ),
        (
            vec![
                "run".into(),
                "--out".into(),
                file.join("below").display().to_string(),
            ],
            "is a file, so no folder can be made below it",
        ),
        (
            vec!["run".into(), "--out".into(), "/proc/solidpend-out".into()],
            "cannot be written",
        ),
        (
            vec!["check".into(), "--junit".into(), "/proc/junit.xml".into()],
            "cannot be written",
        ),
    ] {
        // Exit code 2 is the proof that the refusal came before any work: a write failing
        // after the run would be an output error, exit code 1.
        let assert = solidpend().args(&args).arg(&scenario).assert().code(2);
        let err = stderr_of(&assert);
        assert!(err.contains(expect), "{args:?}: {err}");
        assert!(
            err.contains("is a file") || err.contains("cannot be written"),
            "{err}"
        );
    }
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "x");
}

/// rk4 at dt = 0.05 s diverges when g = 1e5 (omega dt = 15, past RK4's stability limit of
/// 2.8); the reference and paper-ode-consistent must still be written, with the failure named.
#[test]
fn one_failing_solver_keeps_the_others_results() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = dir.path().join("diverge.toml");
    std::fs::write(
        &scenario,
        r#"name = "diverge"
g = 1e5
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
duration = 2.0
sample = 0.05
[solvers]
rk4 = { dt = 0.05 }
paper-ode-consistent = { dt = 1e-3 }
[check]
rk4 = { theta = 1e-3 }
"#,
    )
    .unwrap();
    let out = dir.path().join("out");
    let assert = solidpend()
        .arg("run")
        .arg(&scenario)
        .arg("--out")
        .arg(&out)
        .assert()
        .code(1);
    let err = stderr_of(&assert);
    assert!(err.contains("1 solver run(s) failed"), "{err}");
    let folder = out.join("diverge");
    for f in [
        "reference.csv",
        "paper-ode-consistent.csv",
        "summary.json",
        "report.html",
    ] {
        assert!(folder.join(f).is_file(), "{f} was not written");
    }
    assert!(!folder.join("rk4.csv").exists());
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(folder.join("summary.json")).unwrap()).unwrap();
    let failed = &summary["failed"][0];
    assert_eq!(failed["solver"], "rk4");
    assert!(failed["t_s"].as_f64().unwrap() > 0.0);
    assert!(
        failed["message"].as_str().unwrap().contains("theta"),
        "{failed}"
    );
    let report = std::fs::read_to_string(folder.join("report.md")).unwrap();
    assert!(
        report.contains("rk4 FAILED: it stopped at t = "),
        "no failure in the report"
    );
    // Its bound fails, naming why, rather than reading "not run".
    let check = summary["checks"][0].clone();
    assert_eq!(check["status"], "fail", "{check}");
    assert!(
        check["failure"]
            .as_str()
            .unwrap()
            .contains("rk4 failed at t =")
    );
    let assert = solidpend().arg("check").arg(&scenario).assert().code(1);
    let text = String::from_utf8_lossy(&assert.get_output().stdout).to_string();
    assert!(text.contains("rk4 failed at t ="), "{text}");
}

/// A relative bound on theta when the reference never leaves theta = 0 (no forcing, at rest):
/// the relative error is 0/0, reported as undefined, not as "measured NaN".
#[test]
fn a_relative_bound_on_a_zero_reference_is_reported_as_undefined() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = dir.path().join("rest.toml");
    std::fs::write(
        &scenario,
        r#"name = "rest"
[string]
length = 1.0
[body]
mass = 1.0
inertia = 0.1
com_distance = 0.5
[anchor]
a = 0.0
b = 0.0
omega = 1.0
[time]
duration = 1.0
sample = 0.1
[solvers]
rk4 = { dt = 1e-2 }
[check]
rk4 = { theta = { max = 0.1, metric = "relative" } }
"#,
    )
    .unwrap();
    let assert = solidpend().arg("check").arg(&scenario).assert().code(1);
    let text = String::from_utf8_lossy(&assert.get_output().stdout).to_string();
    assert!(text.contains("UNDEFINED"), "{text}");
    assert!(
        text.contains("the reference's theta is identically zero"),
        "{text}"
    );
    assert!(!text.contains("NaN") && !text.contains("n/a"), "{text}");
}

/// Defect 14: output-side problems were found late, with exit 1 after the work: `sweep.json`
/// or `points.csv` a folder, `sweep-merge /dev/null`, an `--out` with a 300-byte component
/// (leaving a chain of empty folders above it). Each is refused with exit 2 before any work,
/// nothing written.
#[test]
fn output_places_that_cannot_be_written_are_refused_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = crate::folders::small_sweep(dir.path(), "odd");
    let out = dir.path().join("out");
    let folder = out.join("odd");
    for file in ["sweep.json", "points.csv"] {
        let _ = std::fs::remove_dir_all(&out);
        solidpend()
            .arg("sweep")
            .arg(&sweep)
            .arg("--out")
            .arg(&out)
            .assert()
            .success();
        std::fs::remove_file(folder.join(file)).unwrap();
        std::fs::create_dir(folder.join(file)).unwrap();
        let before = crate::folders::names_in(&folder);
        let assert = solidpend()
            .arg("sweep")
            .arg(&sweep)
            .arg("--out")
            .arg(&out)
            .assert()
            .code(2);
        let err = stderr_of(&assert);
        assert!(err.contains(&format!("odd/{file}")), "{file}: {err}");
        assert!(
            err.contains("not a regular file") || err.contains("is a folder"),
            "{err}"
        );
        assert_eq!(
            crate::folders::names_in(&folder),
            before,
            "{file}: something was written"
        );
    }
    let assert = solidpend()
        .args(["sweep-merge", "/dev/null"])
        .assert()
        .code(2);
    assert!(stderr_of(&assert).contains("/dev/null: is neither a sweep folder nor a sweep file"));
    // A 300-byte component below two new folders: nothing may be created.
    let long = dir
        .path()
        .join("fresh")
        .join("deeper")
        .join("x".repeat(300));
    let scenario = crate::folders::shipped_path("fast-mode");
    let runs: [Vec<std::ffi::OsString>; 3] = [
        vec!["run".into(), scenario.clone().into()],
        vec!["sweep".into(), sweep.into()],
        vec![
            "convergence".into(),
            scenario.into(),
            "--levels".into(),
            "3".into(),
        ],
    ];
    for args in runs {
        let assert = solidpend()
            .args(&args)
            .arg("--out")
            .arg(&long)
            .assert()
            .code(2);
        let err = stderr_of(&assert);
        assert!(err.contains("a component of 300 bytes"), "{args:?}: {err}");
        assert!(
            !dir.path().join("fresh").exists(),
            "{args:?}: folders were created"
        );
    }
}
