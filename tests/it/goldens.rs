//! The committed reports are goldens: regenerating them changes no byte, so a diff under
//! `reports/` always means the physics (or the rendering) changed. Each shipped paper
//! scenario is analysed afresh and every file it renders is compared with the committed one;
//! the committed folder must hold exactly the rendered files (less the CSVs and run.json,
//! which `.gitignore` keeps out).
//!
//! Bytes must match. Only where they do not is the text compared token by token, numbers to
//! 1e-9 relative, so that a platform whose libm differs in a last digit still passes while any
//! other change fails with the first differing token.

use std::path::{Path, PathBuf};

use solidpend::output::{Kind, MARKER};
use solidpend::render::{self, Invocation, RUN_FILE};

use crate::helpers::shipped_analysis;

/// The scenarios whose reports are committed (reports/README.md gives the command).
pub const SHIPPED_REPORTS: [&str; 5] = [
    "paper-h50",
    "paper-h200",
    "paper-h400",
    "paper-flywheel",
    "your-model",
];

/// Relative tolerance for numbers when the bytes differ: a last-digit difference of a libm.
const NUMBER_RTOL: f64 = 1e-9;

fn committed(name: &str) -> bool {
    !name.ends_with(".csv") && name != RUN_FILE && name != MARKER
}

/// The committed folder carries the marker of its kind, which the output layer writes.
fn assert_marker(folder: &Path, kind: Kind) {
    let marker = std::fs::read(folder.join(MARKER)).unwrap();
    assert_eq!(
        marker,
        kind.marker(),
        "{}: its {MARKER} marker",
        folder.display()
    );
}

/// Splits text into numbers and the text between them.
fn tokens(s: &str) -> Vec<Result<f64, &str>> {
    let mut out = Vec::new();
    let bytes = s.as_bytes();
    let (mut i, mut text_start) = (0, 0);
    while i < bytes.len() {
        let starts_number = bytes[i].is_ascii_digit()
            || (matches!(bytes[i], b'-' | b'.')
                && bytes.get(i + 1).is_some_and(u8::is_ascii_digit));
        if starts_number {
            let mut j = i + 1;
            while j < bytes.len()
                && (bytes[j].is_ascii_digit()
                    || matches!(bytes[j], b'.' | b'e' | b'E')
                    || (matches!(bytes[j], b'-' | b'+') && matches!(bytes[j - 1], b'e' | b'E')))
            {
                j += 1;
            }
            if let Ok(v) = s[i..j].parse::<f64>() {
                out.push(Err(&s[text_start..i]));
                out.push(Ok(v));
                text_start = j;
                i = j;
                continue;
            }
        }
        i += 1;
    }
    out.push(Err(&s[text_start..]));
    out
}

/// `None` when `fresh` matches `golden` (bytes, or numbers to NUMBER_RTOL); else where not.
fn difference(golden: &str, fresh: &str) -> Option<String> {
    if golden == fresh {
        return None;
    }
    let (a, b) = (tokens(golden), tokens(fresh));
    for (k, (x, y)) in a.iter().zip(&b).enumerate() {
        let same = match (x, y) {
            (Ok(x), Ok(y)) => (x - y).abs() <= NUMBER_RTOL * x.abs().max(y.abs()),
            (Err(x), Err(y)) => x == y,
            _ => false,
        };
        if !same {
            return Some(format!("token {k}: committed {x:?}, fresh {y:?}"));
        }
    }
    (a.len() != b.len()).then(|| format!("{} tokens committed, {} fresh", a.len(), b.len()))
}

/// Renders `a` and compares every file with the committed folder `root/name`, which must hold
/// exactly the rendered files.
fn assert_regenerates(root: &Path, name: &str, a: &solidpend::analysis::Analysis) {
    let files: Vec<(String, Vec<u8>)> = render::scenario_files(a, &Invocation::default())
        .into_iter()
        .filter(|(f, _)| committed(f))
        .collect();
    assert_marker(&root.join(name), Kind::RunReport);
    let mut on_disk: Vec<String> = std::fs::read_dir(root.join(name))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|f| committed(f))
        .collect();
    on_disk.sort();
    let mut rendered: Vec<String> = files.iter().map(|(f, _)| f.clone()).collect();
    rendered.sort();
    assert_eq!(
        on_disk,
        rendered,
        "{}/{name}: the committed files are stale",
        root.display()
    );
    for (file, bytes) in &files {
        let golden = std::fs::read_to_string(root.join(name).join(file)).unwrap();
        let fresh = std::str::from_utf8(bytes).unwrap();
        if let Some(d) = difference(&golden, fresh) {
            panic!(
                "{}/{name}/{file} does not regenerate ({d}); if the change is meant, \
                 regenerate with the command in reports/README.md",
                root.display()
            );
        }
    }
}

/// The index across `analyses`, which the run command writes beside their folders in `root`.
fn assert_index_regenerates(root: &Path, analyses: &[&solidpend::analysis::Analysis]) {
    for (file, bytes) in render::index::render(analyses) {
        let golden = std::fs::read_to_string(root.join(&file)).unwrap();
        if let Some(d) = difference(&golden, std::str::from_utf8(&bytes).unwrap()) {
            panic!("{}/{file} does not regenerate ({d})", root.display());
        }
    }
}

#[test]
fn slow_committed_reports_regenerate_byte_for_byte() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("reports");
    let mut analyses = Vec::new();
    for name in SHIPPED_REPORTS {
        let a = shipped_analysis(name);
        assert_regenerates(&root, name, a);
        analyses.push(a);
    }
    assert_index_regenerates(&root, &analyses);
}

/// The MuJoCo scenarios' committed reports, a golden of their own under reports/mujoco/ so that
/// the default build's stay as they are (`cargo run --release --features mujoco -- run
/// scenarios/mujoco/*.toml --out reports/mujoco`).
#[cfg(feature = "mujoco")]
#[test]
fn slow_committed_mujoco_reports_regenerate_byte_for_byte() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("reports/mujoco");
    let analyses = crate::helpers::mujoco_analyses();
    for (name, a) in analyses {
        assert_regenerates(&root, name, a);
    }
    assert_index_regenerates(&root, &analyses.iter().map(|(_, a)| a).collect::<Vec<_>>());
}

#[test]
fn the_mujoco_scenarios_are_their_base_scenarios_physics() {
    // scenarios/mujoco/X.toml is X.toml with MuJoCo added: the same g, string, body, anchor,
    // initial state and time grid, so its report compares the engines on the same problem.
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let table =
        |p: &Path| -> toml::Table { toml::from_str(&std::fs::read_to_string(p).unwrap()).unwrap() };
    let mut seen = 0;
    for entry in std::fs::read_dir(root.join("mujoco")).unwrap() {
        let path = entry.unwrap().path();
        let ours = table(&path);
        let base = table(&root.join(path.file_name().unwrap()));
        for key in ["g", "string", "body", "anchor", "initial", "time"] {
            assert_eq!(ours.get(key), base.get(key), "{}: [{key}]", path.display());
        }
        let solvers = ours["solvers"].as_table().unwrap();
        assert!(solvers.contains_key("mujoco"), "{}", path.display());
        seen += 1;
    }
    assert_eq!(seen, 4);
}

#[test]
fn the_golden_comparison_tells_numbers_from_text() {
    assert_eq!(difference("a 1.5e-3 b", "a 1.5e-3 b"), None);
    // A last-digit difference passes; a real one fails, and so does changed text.
    assert_eq!(difference("x 0.1234567890123", "x 0.1234567890124"), None);
    assert!(difference("x 0.1234", "x 0.1235").is_some());
    assert!(difference("theta 1", "phi 1").is_some());
    assert!(difference("1 2", "1 2 3").is_some());
    assert_eq!(
        tokens("p=-3.5e-7,x"),
        vec![Err("p="), Ok(-3.5e-7), Err(",x")]
    );
}

#[test]
fn the_committed_claims_ledgers_regenerate() {
    for name in ["paper", "your-model"] {
        assert_ledger_regenerates(name);
    }
}

/// `solidpend claims claims/<name>.toml --out reports` (run from the repository root, which
/// is also where cargo runs the tests, so the file is named alike) rewrites
/// `reports/claims-<name>` with the same bytes.
fn assert_ledger_regenerates(name: &str) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let file = PathBuf::from(format!("claims/{name}.toml"));
    let file = file.as_path();
    assert!(root.join(file).is_file());
    let spec = solidpend::claims::read(&root.join(file)).unwrap();
    let spec = solidpend::claims::ClaimsFile {
        file: file.display().to_string(),
        ..spec
    };
    let ledger = solidpend::claims::evaluate(spec, &|_| {}).unwrap();
    let folder = root.join(format!("reports/claims-{name}"));
    assert_marker(&folder, Kind::Claims);
    let mut on_disk: Vec<String> = std::fs::read_dir(&folder)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|f| f != MARKER)
        .collect();
    on_disk.sort();
    let files = render::claims::files(&ledger);
    let mut rendered: Vec<String> = files.iter().map(|(f, _)| f.clone()).collect();
    rendered.sort();
    assert_eq!(on_disk, rendered, "reports/claims-{name} holds other files");
    for (name, bytes) in files {
        let golden = std::fs::read_to_string(folder.join(&name)).unwrap();
        if let Some(d) = difference(&golden, std::str::from_utf8(&bytes).unwrap()) {
            panic!(
                "reports/claims-{}/{name} does not regenerate ({d})",
                ledger.name
            );
        }
    }
}
