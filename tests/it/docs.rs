//! The documents the code cites are in the repository: every `docs/<name>.md` named in the
//! source, tests, benches, examples and scenarios exists, and nothing cites the notes outside
//! the project (a clone must be complete).

use std::path::Path;

fn files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        // Caches (`.pytest_cache`, `__pycache__`) are not the project's text.
        let name = path.file_name().unwrap_or_default().to_string_lossy();
        if name.starts_with('.') || name == "__pycache__" {
            continue;
        }
        if path.is_dir() {
            files(&path, out);
        } else if path
            .extension()
            .is_some_and(|e| ["rs", "toml", "md", "py", "pyi"].iter().any(|x| e == *x))
        {
            out.push(path);
        }
    }
}

#[test]
fn every_cited_document_is_in_the_repository() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut all = Vec::new();
    for dir in [
        "src",
        "tests",
        "benches",
        "examples",
        "scenarios",
        "sweeps",
        "deploy",
        "python",
    ] {
        files(&root.join(dir), &mut all);
    }
    let mut cited = 0;
    for file in &all {
        // Lossy: the bad-input corpus holds a file that is not UTF-8 on purpose.
        let text = String::from_utf8_lossy(&std::fs::read(file).unwrap()).into_owned();
        assert!(
            !text.contains(concat!("notes", "/")),
            "{} cites the shared notes, which are outside the repository",
            file.display()
        );
        for (i, _) in text.match_indices("docs/") {
            let name: String = text[i..]
                .chars()
                .take_while(|c| c.is_alphanumeric() || matches!(c, '/' | '.' | '_' | '-'))
                .collect();
            let name = name.trim_end_matches('.');
            if name.ends_with(".md") {
                cited += 1;
                assert!(
                    root.join(name).is_file(),
                    "{} cites {name}, which does not exist",
                    file.display()
                );
            }
        }
    }
    // The model, series and engine notes are cited dozens of times; finding none would mean
    // this test stopped reading the files.
    assert!(cited > 30, "only {cited} citations found");
}
