//! The reports in a real browser: headless Chromium (Debian's package, which these tests
//! install themselves when it is missing: see [`chromium`]) loads each committed paper report
//! and a freshly written one, runs its
//! script for four seconds of virtual time, and the test fails on any console message (an
//! error, a failed load), on an animation clock that did not advance, or on a missing section.
//! A screenshot of each report is kept under `target/browser/` as a CI artifact.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use assert_cmd::Command as Bin;

/// The flags every run takes: no sandbox (root in CI), no GPU, and no background networking
/// (this machine reaches no other host, and Chromium would try).
const FLAGS: &[&str] = &[
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--hide-scrollbars",
    // Without it headless Chromium runs a single animation frame under a virtual time budget.
    "--disable-frame-rate-limit",
];

/// A Chromium run that exits by itself is waited for this long, then killed (its process
/// group, by id). A report loads in 3 to 8 s here, also under a load of 10 on two cores.
const PATIENCE: Duration = Duration::from_secs(90);

/// Where Chromium is. When it is missing, Debian's package is installed first (once per test
/// process, called under [`ONE_BROWSER`] so no two tests race to install it), so that the
/// README's test command passes on a fresh machine by itself: as root (CI and these machines)
/// with `apt-get` on the PATH, unless `SOLIDPEND_NO_INSTALL` is set. Otherwise the test fails
/// and says how to provide one; it never skips, since a skipped browser test would pass a
/// report nobody has looked at.
fn chromium() -> PathBuf {
    static FOUND: std::sync::OnceLock<Result<PathBuf, String>> = std::sync::OnceLock::new();
    FOUND
        .get_or_init(provision)
        .clone()
        .unwrap_or_else(|why| panic!("{why}"))
}

fn provision() -> Result<PathBuf, String> {
    if let Some(path) = std::env::var_os("CHROMIUM").map(PathBuf::from) {
        return if path.is_file() {
            Ok(path)
        } else {
            Err(format!("CHROMIUM={} is not a file", path.display()))
        };
    }
    let path = PathBuf::from("/usr/bin/chromium");
    if path.is_file() {
        return Ok(path);
    }
    let how = "install Debian's package (apt-get install chromium) or set CHROMIUM to a binary";
    if std::env::var_os("SOLIDPEND_NO_INSTALL").is_some() {
        return Err(format!(
            "no Chromium at {} and SOLIDPEND_NO_INSTALL is set: {how}",
            path.display()
        ));
    }
    // SAFETY: geteuid has no preconditions and cannot fail.
    if unsafe { libc::geteuid() } != 0 {
        return Err(format!(
            "no Chromium at {}, and only root may install it here: {how}",
            path.display()
        ));
    }
    eprintln!(
        "browser tests: no Chromium at {}; installing Debian's package",
        path.display()
    );
    // apt waits up to five minutes for another apt or dpkg holding its lock instead of failing.
    let apt = |args: &[&str]| {
        let status = Command::new("apt-get")
            .args(["-o", "DPkg::Lock::Timeout=300", "-qq"])
            .args(args)
            .env("DEBIAN_FRONTEND", "noninteractive")
            .stdout(Stdio::null())
            .status()
            .map_err(|e| format!("cannot run apt-get ({e}): {how}"))?;
        if status.success() {
            Ok(())
        } else {
            Err(format!(
                "apt-get {} failed ({status}): {how}",
                args.join(" ")
            ))
        }
    };
    apt(&["update"])?;
    apt(&["install", "-y", "chromium"])?;
    if path.is_file() {
        Ok(path)
    } else {
        Err(format!(
            "apt-get installed chromium, yet {} is missing",
            path.display()
        ))
    }
}

/// One Chromium at a time: the animation check needs the browser's frames to run within its
/// virtual-time budget, and three browsers beside the rest of the suite on two cores starved
/// one of them in a CI run (plate-shape's clock still at t = 0 after 4 s of virtual time).
static ONE_BROWSER: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// Runs Chromium on `page` with `args`; returns (stdout, stderr).
fn run(page: &Path, args: &[String]) -> (String, String) {
    let _turn = ONE_BROWSER.lock().unwrap_or_else(|e| e.into_inner());
    attempt_run(&chromium(), page, args)
        .unwrap_or_else(|| panic!("Chromium did not finish {} in {PATIENCE:?}", page.display()))
}

/// One Chromium run in a fresh profile; `None` when it outlasted [`PATIENCE`] and was killed.
fn attempt_run(chromium: &Path, page: &Path, args: &[String]) -> Option<(String, String)> {
    use std::os::unix::process::CommandExt as _;
    let profile = tempfile::tempdir().unwrap();
    // To files, not pipes: the dumped DOM is larger than a pipe's buffer, and a child blocked
    // on a full pipe never exits.
    let (out, err) = (profile.path().join("stdout"), profile.path().join("stderr"));
    let mut child = Command::new(chromium)
        .args(FLAGS)
        .arg(format!(
            "--user-data-dir={}",
            profile.path().join("profile").display()
        ))
        .args(args)
        .arg(format!("file://{}", page.display()))
        .stdout(Stdio::from(std::fs::File::create(&out).unwrap()))
        .stderr(Stdio::from(std::fs::File::create(&err).unwrap()))
        // Its own process group, so that its renderer and GPU processes are stopped with it.
        .process_group(0)
        .spawn()
        .unwrap();
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > PATIENCE {
            // Stopped by its process group's id (the browser's pid), never by name.
            let group = i32::try_from(child.id()).expect("a pid fits in i32");
            // SAFETY: kill has no memory preconditions; the group is the child's own.
            unsafe { libc::kill(-group, libc::SIGKILL) };
            child.wait().unwrap();
            return None;
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let read = |p: &Path| String::from_utf8_lossy(&std::fs::read(p).unwrap()).into_owned();
    Some((read(&out), read(&err)))
}

/// The DOM of `page` after loading, which must have logged nothing to the console.
fn quiet_dom(page: &Path, what: &str) -> String {
    let (dom, log) = run(
        page,
        &[
            "--enable-logging=stderr".into(),
            "--v=0".into(),
            "--dump-dom".into(),
        ],
    );
    let console: Vec<&str> = log.lines().filter(|l| l.contains(":CONSOLE")).collect();
    assert!(console.is_empty(), "{what}: {}", console.join("\n"));
    dom
}

fn check_in_browser(page: &Path, name: &str, sections: &[&str]) {
    // A starved renderer can spend a budget without drawing a frame (CI runs: plate-shape once,
    // your-model once beside the MuJoCo suite, each at t = 0 after 4 s while every other page
    // advanced). A broken animation stays at t = 0 however long it is given; a starved one
    // advances when given longer: up to three budgets, 4, 8 and 16 s of virtual time.
    let (mut clock, mut t) = (String::new(), 0.0);
    for budget_ms in [4000, 8000, 16000] {
        let (dom, log) = run(
            page,
            &[
                "--enable-logging=stderr".into(),
                "--v=0".into(),
                format!("--virtual-time-budget={budget_ms}"),
                "--dump-dom".into(),
            ],
        );
        let console: Vec<&str> = log.lines().filter(|l| l.contains(":CONSOLE")).collect();
        assert!(
            console.is_empty(),
            "{name}: console messages:\n{}",
            console.join("\n")
        );
        for id in sections {
            assert!(
                dom.contains(&format!("id=\"{id}\"")),
                "{name}: no section {id}"
            );
        }
        clock = dom
            .split("id=\"clock\">")
            .nth(1)
            .and_then(|r| r.split('<').next())
            .unwrap_or_else(|| panic!("{name}: no animation clock"))
            .to_string();
        t = clock
            .trim_start_matches("t = ")
            .split(' ')
            .next()
            .and_then(|v| v.parse().ok())
            .unwrap_or_else(|| panic!("{name}: clock reads {clock:?}"));
        eprintln!("{name}: clock {clock:?} after {budget_ms} ms of virtual time");
        if t > 0.0 {
            break;
        }
    }
    assert!(
        t > 0.0,
        "{name}: the animation's clock did not advance in 28 s of virtual time ({clock:?})"
    );
    let shots = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/browser");
    std::fs::create_dir_all(&shots).unwrap();
    let shot = shots.join(format!("{name}.png"));
    run(
        page,
        &[
            "--window-size=1300,2600".into(),
            format!("--screenshot={}", shot.display()),
        ],
    );
    // Measured at this window size: a blank page's screenshot is 14.8 KB, the reports' 381 KB
    // (plate-shape) to 573 KB (paper-h50); 100 KB tells a rendered report from an empty page.
    let bytes = std::fs::metadata(&shot).unwrap().len();
    assert!(
        bytes > 100_000,
        "{name}: the screenshot ({bytes} B) looks like an empty page"
    );
}

const SECTIONS: &[&str] = &[
    "verdict",
    "inputs",
    "initial",
    "errors",
    "cost",
    "checks",
    "animation",
    "figures",
    "files",
];

#[test]
fn slow_reports_render_in_a_real_browser() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for name in crate::goldens::SHIPPED_REPORTS {
        let mut sections = SECTIONS.to_vec();
        // Every shipped report has the paper's errata; the ones that ask for a study, its
        // section (your-model runs none).
        sections.push("errata");
        if crate::helpers::shipped(name).convergence_levels.is_some() {
            sections.push("convergence");
        }
        check_in_browser(
            &root.join(format!("reports/{name}/report.html")),
            name,
            &sections,
        );
    }
    // The index across the paper scenarios: no script, but every figure and link must load.
    let index = root.join("reports/index.html");
    let dom = quiet_dom(&index, "index");
    for name in crate::goldens::SHIPPED_REPORTS {
        assert!(
            dom.contains(&format!("href=\"{name}/report.html\"")),
            "index lacks {name}"
        );
        assert!(root.join(format!("reports/{name}/report.html")).is_file());
    }
    assert!(dom.contains("index-overlay.svg") && dom.contains("index-phase.svg"));
    // A fresh report of a body given as a shape, written by the binary.
    let dir = tempfile::tempdir().unwrap();
    Bin::cargo_bin("solidpend")
        .unwrap()
        .arg("run")
        .arg(root.join("scenarios/plate-shape.toml"))
        .arg("--out")
        .arg(dir.path())
        .assert()
        .success();
    check_in_browser(
        &dir.path().join("plate-shape/report.html"),
        "plate-shape",
        SECTIONS,
    );
}

/// The committed sweep reports: no script, so no clock; every section, every map loaded
/// without a console message, and a screenshot that is not an empty page.
#[test]
fn slow_sweep_reports_render_in_a_real_browser() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for name in ["series-validity", "engine-dt"] {
        let page = root.join(format!("reports/sweeps/{name}/report.html"));
        let dom = quiet_dom(&page, name);
        for id in [
            "verdict", "axes", "status", "figures", "slopes", "regions", "not-ok", "files",
        ] {
            assert!(
                dom.contains(&format!("id=\"{id}\"")),
                "{name}: no section {id}"
            );
        }
        let maps: Vec<&str> = dom
            .split("<img src=\"")
            .skip(1)
            .filter_map(|s| s.split('"').next())
            .collect();
        assert!(!maps.is_empty(), "{name}: no figure");
        for m in &maps {
            assert!(
                root.join(format!("reports/sweeps/{name}/{m}")).is_file(),
                "{name}: {m} is missing"
            );
        }
        let shots = root.join("target/browser");
        std::fs::create_dir_all(&shots).unwrap();
        let shot = shots.join(format!("sweep-{name}.png"));
        run(
            &page,
            &[
                "--window-size=1300,2600".into(),
                format!("--screenshot={}", shot.display()),
            ],
        );
        // Measured at this window size: 100 KB tells a rendered report from an empty page
        // (14.8 KB), as for the scenario reports.
        let bytes = std::fs::metadata(&shot).unwrap().len();
        assert!(
            bytes > 100_000,
            "{name}: the screenshot ({bytes} B) looks empty"
        );
    }
}

/// The committed claims ledger: every section, every figure loaded without a console message,
/// and a screenshot that is not an empty page.
#[test]
fn slow_the_claims_ledger_renders_in_a_real_browser() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let page = root.join("reports/claims-paper/claims.html");
    let dom = quiet_dom(&page, "the ledger");
    for id in ["claims", "in-words", "not-checked", "figures"] {
        assert!(dom.contains(&format!("id=\"{id}\"")), "no section {id}");
    }
    let figures: Vec<&str> = dom
        .split("<img src=\"")
        .skip(1)
        .filter_map(|s| s.split('"').next())
        .collect();
    assert!(figures.len() >= 8, "{} figures", figures.len());
    for f in &figures {
        assert!(
            root.join("reports/claims-paper").join(f).is_file(),
            "{f} is missing"
        );
    }
    // The scenario index links the ledger.
    let index = std::fs::read_to_string(root.join("reports/index.html")).unwrap();
    assert!(index.contains("href=\"claims-paper/claims.html\""));
    let shots = root.join("target/browser");
    std::fs::create_dir_all(&shots).unwrap();
    let shot = shots.join("claims-paper.png");
    run(
        &page,
        &[
            "--window-size=1300,2600".into(),
            format!("--screenshot={}", shot.display()),
        ],
    );
    // Measured at this window size: the ledger 703 KB, an empty page 14.8 KB.
    let bytes = std::fs::metadata(&shot).unwrap().len();
    assert!(bytes > 100_000, "the screenshot ({bytes} B) looks empty");
}
