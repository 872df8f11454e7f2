//! The library's layering, enforced: every top-level module may import only the modules the
//! table below allows (ARCHITECTURE.md states the same rules), and the import graph between
//! top-level modules has no cycle. The graph is read from the source: every `crate::<module>`
//! path in a file under `src/<module>` or `src/<module>.rs` is an edge.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Each library module and what it may import (besides itself). Ordered from the ground up.
const LAYERS: &[(&str, &[&str])] = &[
    ("error", &[]),
    ("model", &[]),
    ("formula", &["model"]),
    ("spec", &["model"]),
    ("series", &["model", "spec"]),
    ("interrupt", &[]),
    ("import", &["interrupt"]),
    (
        "solvers",
        &["error", "model", "spec", "series", "formula", "interrupt"],
    ),
    (
        "scenario",
        &["error", "model", "spec", "series", "formula", "import"],
    ),
    ("periodic", &["model", "spec", "solvers"]),
    (
        "analysis",
        &[
            "error", "model", "spec", "series", "solvers", "scenario", "periodic",
        ],
    ),
    (
        "convergence",
        &["error", "model", "spec", "solvers", "analysis"],
    ),
    (
        "sweep",
        &[
            "error",
            "model",
            "spec",
            "scenario",
            "analysis",
            "interrupt",
        ],
    ),
    (
        "claims",
        &[
            "error", "model", "spec", "solvers", "scenario", "periodic", "analysis",
        ],
    ),
    (
        "render",
        &[
            "model",
            "spec",
            "solvers",
            "scenario",
            "periodic",
            "analysis",
            "convergence",
            "sweep",
            "claims",
            "diff",
        ],
    ),
    ("diff", &["error", "output", "analysis"]),
    ("output", &["error"]),
];

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The top-level module a library file belongs to (`None` for lib.rs, main.rs and the CLI).
fn module_of(src: &Path, file: &Path) -> Option<String> {
    let rel = file.strip_prefix(src).unwrap();
    let first = rel.components().next()?.as_os_str().to_str()?.to_string();
    let name = first.strip_suffix(".rs").unwrap_or(&first).to_string();
    (!matches!(name.as_str(), "lib" | "main" | "cli")).then_some(name)
}

/// Every `crate::<name>` in `text` (comments and doc links included: a doc link that names a
/// higher layer is a conceptual dependency too).
fn crate_paths(text: &str) -> BTreeSet<String> {
    text.match_indices("crate::")
        .filter(|(i, _)| {
            // Not `solidpend::crate::` or an identifier ending in `crate`.
            text[..*i]
                .chars()
                .last()
                .is_none_or(|c| !(c.is_alphanumeric() || c == '_'))
        })
        .map(|(i, m)| {
            text[i + m.len()..]
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect::<String>()
        })
        .filter(|s| !s.is_empty())
        .collect()
}

fn import_graph() -> BTreeMap<String, BTreeMap<String, Vec<PathBuf>>> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let mut graph: BTreeMap<String, BTreeMap<String, Vec<PathBuf>>> = BTreeMap::new();
    for file in files {
        let Some(module) = module_of(&src, &file) else {
            continue;
        };
        let text = std::fs::read_to_string(&file).unwrap();
        let edges = graph.entry(module.clone()).or_default();
        for target in crate_paths(&text) {
            if target != module {
                edges
                    .entry(target)
                    .or_default()
                    .push(file.strip_prefix(&src).unwrap().to_path_buf());
            }
        }
    }
    graph
}

#[test]
fn every_module_imports_only_the_layers_below_it() {
    let graph = import_graph();
    let allowed: BTreeMap<&str, &[&str]> = LAYERS.iter().copied().collect();
    let mut violations = Vec::new();
    for (module, edges) in &graph {
        let Some(ok) = allowed.get(module.as_str()) else {
            violations.push(format!(
                "src/{module} is not in the layering table: add it to LAYERS and ARCHITECTURE.md"
            ));
            continue;
        };
        for (target, files) in edges {
            if !ok.contains(&target.as_str()) {
                violations.push(format!("{module} imports {target} (in {files:?})"));
            }
        }
    }
    assert!(
        violations.is_empty(),
        "layering broken:\n{}",
        violations.join("\n")
    );
}

#[test]
fn the_module_graph_has_no_cycle() {
    // Independent of the table above: a depth-first search over the edges actually found.
    let graph = import_graph();
    fn visit(
        node: &str,
        graph: &BTreeMap<String, BTreeMap<String, Vec<PathBuf>>>,
        path: &mut Vec<String>,
        done: &mut BTreeSet<String>,
    ) -> Option<Vec<String>> {
        if let Some(i) = path.iter().position(|n| n == node) {
            let mut cycle = path[i..].to_vec();
            cycle.push(node.to_string());
            return Some(cycle);
        }
        if done.contains(node) {
            return None;
        }
        path.push(node.to_string());
        for next in graph.get(node).into_iter().flat_map(|e| e.keys()) {
            if let Some(c) = visit(next, graph, path, done) {
                return Some(c);
            }
        }
        path.pop();
        done.insert(node.to_string());
        None
    }
    let mut done = BTreeSet::new();
    for node in graph.keys() {
        if let Some(cycle) = visit(node, &graph, &mut Vec::new(), &mut done) {
            panic!("import cycle: {}", cycle.join(" -> "));
        }
    }
}

#[test]
fn the_layering_test_sees_imports() {
    // The parser must find the edges it polices: solvers import the vocabulary, the analysis
    // imports the scenario, and a top-level module found is one the table knows.
    let graph = import_graph();
    assert!(graph["solvers"].contains_key("spec"));
    assert!(graph["analysis"].contains_key("scenario"));
    assert!(graph["render"].contains_key("analysis"));
    let found = crate_paths("use crate::spec::X; // [`crate::model`]; notcrate::render");
    assert_eq!(found, BTreeSet::from(["model".into(), "spec".into()]));
}
