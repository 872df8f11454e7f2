//! One side of a diff read from disk: a report folder (`summary.json`, with `run.json` for the
//! build when present), a sweep folder (`sweep.json`, `summary.json`, `points.csv`), a claims
//! ledger (`claims.json`), a `summary.json` given as a file, or a folder holding any number of
//! them (searched three levels down, staging and shard folders skipped). Everything is read
//! before anything is compared; a path that is none of these, a file that is not what its name
//! says (truncated, another tool's), or two documents of one kind and name on one side are
//! refused (exit 2) naming the path.

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};

use serde::Serialize;
use serde_json::Value;

use super::{Build, FigurePair};
use crate::error::InputError;
use crate::output::read_input as read_regular;

/// How deep below a folder documents are searched for: `reports/` holds `mujoco/<name>/` and
/// `sweeps/<name>/`, two levels; one more for a folder of such folders.
const DEPTH: usize = 3;

/// What a document is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum DocKind {
    /// A scenario's report (`solidpend run`, or `check --baseline`'s runs in memory).
    Scenario,
    /// A sweep's folder.
    Sweep,
    /// A claims ledger.
    Claims,
}

impl DocKind {
    pub fn as_str(self) -> &'static str {
        match self {
            DocKind::Scenario => "scenario",
            DocKind::Sweep => "sweep",
            DocKind::Claims => "claims",
        }
    }

    fn described(self) -> &'static str {
        match self {
            DocKind::Scenario => "a scenario's report",
            DocKind::Sweep => "a sweep",
            DocKind::Claims => "a claims ledger",
        }
    }
}

/// One row of a sweep's points.csv, as the diff keys it.
#[derive(Clone, Debug)]
pub struct SweepRow {
    /// The point's coordinates on the sweep's axes, exactly as written: the point's identity.
    pub key: String,
    /// Its other columns (the groups the base scenario gives it), as written.
    pub groups: String,
    /// `point 12 (eps = 5, delta = 0.001)`.
    pub label: String,
    pub solver: String,
    pub status: String,
    /// The metric columns (`theta_max_abs`, ...), empty cells as `None`.
    pub metrics: Vec<(String, Option<f64>)>,
}

/// One document.
#[derive(Clone, Debug)]
pub struct Doc {
    pub kind: DocKind,
    pub name: String,
    /// What messages and the output call it: the folder (or file) it was read from.
    pub path: String,
    /// Its folder, for the figures; `None` for a document held in memory.
    pub dir: Option<PathBuf>,
    /// summary.json (scenario, sweep) or claims.json.
    pub data: Value,
    /// sweep.json, for a sweep.
    pub sweep_json: Option<Value>,
    pub rows: Vec<SweepRow>,
    pub build: Option<Build>,
}

impl Doc {
    /// A scenario's summary held in memory (`check --baseline`'s runs), `path` naming it.
    pub fn scenario_in_memory(
        summary: Value,
        path: String,
        build: Build,
    ) -> Result<Doc, InputError> {
        let name = scenario_name(&summary, &path)?;
        Ok(Doc {
            kind: DocKind::Scenario,
            name,
            path,
            dir: None,
            data: summary,
            sweep_json: None,
            rows: Vec::new(),
            build: Some(build),
        })
    }
}

/// One side of the diff.
#[derive(Clone, Debug)]
pub struct Side {
    /// As given.
    pub path: String,
    /// Given as one document (not a folder of them).
    pub single: bool,
    pub docs: Vec<Doc>,
}

impl Side {
    /// The documents `check --baseline` ran, in memory.
    pub fn in_memory(path: String, docs: Vec<Doc>) -> Side {
        Side {
            path,
            single: false,
            docs,
        }
    }
}

fn refuse(path: &Path, problem: impl Into<String>) -> InputError {
    InputError::Folder {
        path: path.display().to_string(),
        problem: problem.into(),
    }
}

/// Reads one side: `path` as given on the command line (`which` is OLD or NEW, for messages).
pub fn load(path: &Path, which: &str) -> Result<Side, InputError> {
    let meta = fs::metadata(path).map_err(|e| {
        refuse(
            path,
            format!("{which}: cannot read it: {e}; give a report folder, a folder of them or a summary.json"),
        )
    })?;
    let shown = path.display().to_string();
    if meta.is_file() {
        let doc = match path.file_name().and_then(|f| f.to_str()) {
            Some("summary.json") => read_folder(parent(path), Some(path))?
                .ok_or_else(|| refuse(path, format!("{which}: not a solidpend summary.json")))?,
            Some("claims.json") => read_folder(parent(path), None)?
                .ok_or_else(|| refuse(path, format!("{which}: not a claims ledger")))?,
            _ => {
                return Err(refuse(
                    path,
                    format!(
                        "{which}: is neither a report folder, a folder of them nor a \
                         summary.json"
                    ),
                ));
            }
        };
        return Ok(Side {
            path: shown,
            single: true,
            docs: vec![doc],
        });
    }
    if let Some(doc) = read_folder(path, None)? {
        return Ok(Side {
            path: shown,
            single: true,
            docs: vec![doc],
        });
    }
    let mut docs = Vec::new();
    let mut seen = std::collections::HashSet::new();
    if let Ok(real) = path.canonicalize() {
        seen.insert(real);
    }
    scan(path, DEPTH, &mut seen, &mut docs)?;
    if docs.is_empty() {
        return Err(refuse(
            path,
            format!(
                "{which}: no report here: not a report folder (summary.json), a sweep \
                 (sweep.json) or a claims ledger (claims.json), and no folder below it ({DEPTH} \
                 levels down) is one"
            ),
        ));
    }
    refuse_duplicates(&docs, which)?;
    Ok(Side {
        path: shown,
        single: false,
        docs,
    })
}

fn parent(p: &Path) -> &Path {
    match p.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    }
}

/// Two documents of one kind and name on one side cannot be paired: refused, both named.
fn refuse_duplicates(docs: &[Doc], which: &str) -> Result<(), InputError> {
    let mut seen: BTreeMap<(DocKind, &str), &Doc> = BTreeMap::new();
    for d in docs {
        if let Some(first) = seen.insert((d.kind, d.name.as_str()), d) {
            let same = first.data.get("scenario") == d.data.get("scenario");
            return Err(InputError::Argument {
                message: format!(
                    "{which}: {} and {} are both {} named `{}`{}, so neither can be paired by \
                     name; give the one meant",
                    first.path,
                    d.path,
                    d.kind.described(),
                    d.name,
                    if d.kind == DocKind::Scenario && !same {
                        " but hold different scenarios"
                    } else {
                        ""
                    }
                ),
            });
        }
    }
    Ok(())
}

/// The documents below `dir`, in path order. Symbolic links to folders are followed (a
/// report kept elsewhere is still a report), each real folder visited once, so a link loop
/// ends; a folder that cannot be listed is refused, naming it.
fn scan(
    dir: &Path,
    depth: usize,
    seen: &mut std::collections::HashSet<PathBuf>,
    out: &mut Vec<Doc>,
) -> Result<(), InputError> {
    if depth == 0 {
        return Ok(());
    }
    let mut subs: Vec<PathBuf> = fs::read_dir(dir)
        .map_err(|e| refuse(dir, format!("cannot list it: {e}")))?
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| p.is_dir())
        .filter(|p| {
            p.file_name().is_some_and(|f| {
                let f = f.to_string_lossy();
                !f.starts_with('.') && f != "shards"
            })
        })
        .collect();
    subs.sort();
    for sub in subs {
        let Ok(real) = sub.canonicalize() else {
            continue;
        };
        if !seen.insert(real) {
            continue;
        }
        match read_folder(&sub, None)? {
            Some(doc) => out.push(doc),
            None => scan(&sub, depth - 1, seen, out)?,
        }
    }
    Ok(())
}

fn read_json(path: &Path) -> Result<Option<Value>, InputError> {
    let Some(bytes) = read_regular(path)? else {
        return Ok(None);
    };
    serde_json::from_slice(&bytes).map(Some).map_err(|e| {
        refuse(
            path,
            format!(
                "is not valid JSON ({e}){}",
                if e.is_eof() {
                    ": the file ends early, truncated?"
                } else {
                    ""
                }
            ),
        )
    })
}

fn scenario_name(summary: &Value, path: &str) -> Result<String, InputError> {
    let name = summary
        .pointer("/scenario/name")
        .and_then(Value::as_str)
        .filter(|_| summary.get("solvers").is_some_and(Value::is_array));
    name.map(str::to_string).ok_or_else(|| InputError::Folder {
        path: path.to_string(),
        problem: "is not a solidpend summary.json: it has no scenario.name and solvers".into(),
    })
}

/// The document in `dir`, if it is one. `summary` is the summary.json given as a file.
fn read_folder(dir: &Path, summary: Option<&Path>) -> Result<Option<Doc>, InputError> {
    let shown = |f: &str| dir.join(f);
    // A sweep: its summary.json states the sweep; sweep.json (the files' text and the build)
    // is untracked, so a committed sweep folder has none.
    let sweep_json = read_json(&shown("sweep.json"))?;
    if sweep_json.is_some() || summary.is_none() {
        let summary_path = shown("summary.json");
        match read_json(&summary_path)? {
            Some(data) if data.get("sweep").is_some_and(Value::is_object) => {
                return read_sweep(dir, data, sweep_json).map(Some);
            }
            None if sweep_json.is_some() => {
                return Err(refuse(
                    dir,
                    "holds sweep.json but no summary.json: an unfinished sweep? finish it \
                     with `solidpend sweep` or `sweep-merge` first",
                ));
            }
            _ => {}
        }
    }
    if let Some(claims) = read_json(&shown("claims.json"))? {
        let name = claims
            .get("name")
            .and_then(Value::as_str)
            .filter(|_| claims.get("claims").is_some_and(Value::is_array))
            .ok_or_else(|| {
                refuse(
                    &shown("claims.json"),
                    "is not a solidpend claims ledger: it has no name and claims",
                )
            })?
            .to_string();
        return Ok(Some(Doc {
            kind: DocKind::Claims,
            name,
            path: dir.display().to_string(),
            dir: Some(dir.to_path_buf()),
            data: claims,
            sweep_json: None,
            rows: Vec::new(),
            build: None,
        }));
    }
    let summary_path = summary.map_or_else(|| shown("summary.json"), Path::to_path_buf);
    let Some(data) = read_json(&summary_path)? else {
        return Ok(None);
    };
    let name = scenario_name(&data, &summary_path.display().to_string())?;
    let run = read_json(&shown("run.json"))?;
    let version = |v: &Value| {
        v.get("solidpend_version")
            .and_then(Value::as_str)
            .map(str::to_string)
    };
    let build = run
        .as_ref()
        .and_then(|r| {
            version(r).map(|v| Build {
                version: v,
                commit: r
                    .get("git_commit")
                    .and_then(Value::as_str)
                    .map(str::to_string),
            })
        })
        .or_else(|| {
            version(&data).map(|v| Build {
                version: v,
                commit: None,
            })
        });
    Ok(Some(Doc {
        kind: DocKind::Scenario,
        name,
        path: if summary.is_some() {
            summary_path.display().to_string()
        } else {
            dir.display().to_string()
        },
        dir: Some(dir.to_path_buf()),
        data,
        sweep_json: None,
        rows: Vec::new(),
        build,
    }))
}

fn read_sweep(dir: &Path, data: Value, sweep_json: Option<Value>) -> Result<Doc, InputError> {
    let summary_path = dir.join("summary.json");
    let name = data
        .pointer("/sweep/name")
        .and_then(Value::as_str)
        .ok_or_else(|| {
            refuse(
                &summary_path,
                "is not a sweep's summary.json: no sweep.name",
            )
        })?
        .to_string();
    let points = dir.join("points.csv");
    let bytes =
        read_regular(&points)?.ok_or_else(|| refuse(dir, "holds sweep.json but no points.csv"))?;
    let axes: Vec<String> = data
        .pointer("/sweep/axes")
        .and_then(Value::as_array)
        .map(|a| {
            a.iter()
                .filter_map(|x| x.get("name").and_then(Value::as_str).map(str::to_string))
                .collect()
        })
        .unwrap_or_default();
    let rows = sweep_rows(&points, &bytes, &axes)?;
    // A row stated twice (two runs' rows merged by hand) cannot be paired.
    let mut seen = std::collections::HashSet::with_capacity(rows.len());
    if let Some(r) = rows
        .iter()
        .find(|r| !seen.insert((r.key.as_str(), r.solver.as_str())))
    {
        return Err(refuse(
            &points,
            format!(
                "states the row of {} {} twice, so the diff cannot tell which to compare",
                r.label, r.solver
            ),
        ));
    }
    // Every row is counted in summary.json: a points.csv cut at a line's end is caught here.
    let counted: Option<u64> = data
        .pointer("/summary/counts")
        .and_then(Value::as_object)
        .map(|c| c.values().filter_map(Value::as_u64).sum());
    if let Some(n) = counted
        && n != rows.len() as u64
    {
        return Err(refuse(
            &points,
            format!(
                "holds {} rows where its summary.json counts {n}: {}",
                rows.len(),
                if (rows.len() as u64) < n {
                    "truncated?"
                } else {
                    "rows added by hand, or not this sweep's points.csv?"
                }
            ),
        ));
    }
    let build = sweep_json
        .as_ref()
        .and_then(|j| j.get("solidpend"))
        .and_then(Value::as_str)
        .and_then(parse_build);
    Ok(Doc {
        kind: DocKind::Sweep,
        name,
        path: dir.display().to_string(),
        dir: Some(dir.to_path_buf()),
        data,
        sweep_json,
        rows,
        build,
    })
}

/// `solidpend 0.1.0 (commit 712de...)` from sweep.json.
fn parse_build(s: &str) -> Option<Build> {
    let rest = s.strip_prefix("solidpend ")?;
    let (version, commit) = match rest.split_once(" (commit ") {
        Some((v, c)) => (v, Some(c.trim_end_matches(')').to_string())),
        None => (rest, None),
    };
    Some(Build {
        version: version.to_string(),
        commit,
    })
}

/// The columns of points.csv that are neither the point's identity nor its outcome.
fn is_metric(column: &str) -> bool {
    column.ends_with("_max_abs") || column.ends_with("_rel") || column.ends_with("_rms")
}

fn sweep_rows(path: &Path, bytes: &[u8], axes: &[String]) -> Result<Vec<SweepRow>, InputError> {
    let bad = |why: String| refuse(path, format!("is not a sweep's points.csv: {why}"));
    let mut reader = csv::ReaderBuilder::new().from_reader(bytes);
    let header: Vec<String> = reader
        .headers()
        .map_err(|e| bad(e.to_string()))?
        .iter()
        .map(str::to_string)
        .collect();
    let col = |name: &str| header.iter().position(|h| h == name);
    let (Some(point), Some(solver), Some(status)) = (col("point"), col("solver"), col("status"))
    else {
        return Err(bad("no point, solver and status columns".into()));
    };
    let outcome = ["point", "solver", "status", "steps", "message"];
    let keys: Vec<usize> = (0..header.len())
        .filter(|&i| !outcome.contains(&header[i].as_str()) && !is_metric(&header[i]))
        .collect();
    let metrics: Vec<usize> = (0..header.len())
        .filter(|&i| is_metric(&header[i]))
        .collect();
    let shown: Vec<usize> = axes.iter().filter_map(|a| col(a)).collect();
    let mut rows = Vec::new();
    for (line, record) in reader.records().enumerate() {
        let record = record.map_err(|e| bad(format!("line {}: {e}", line + 2)))?;
        if record.len() != header.len() {
            return Err(bad(format!(
                "line {}: {} fields where the header has {}: truncated?",
                line + 2,
                record.len(),
                header.len()
            )));
        }
        let cells = |cols: &mut dyn Iterator<Item = &usize>| {
            cols.map(|&i| format!("{}={}", header[i], &record[i]))
                .collect::<Vec<_>>()
                .join(", ")
        };
        // A point is its axes' coordinates; the groups a base scenario derives from them are
        // compared as an input (a base edited in place shifts every group, not the point).
        let (key, groups) = if shown.is_empty() {
            (cells(&mut keys.iter()), String::new())
        } else {
            (
                cells(&mut shown.iter()),
                cells(&mut keys.iter().filter(|i| !shown.contains(i))),
            )
        };
        let label_cols = if shown.is_empty() { &keys } else { &shown };
        let label = format!(
            "point {} ({})",
            &record[point],
            label_cols
                .iter()
                .map(|&i| format!("{} = {}", header[i], short(&record[i])))
                .collect::<Vec<_>>()
                .join(", ")
        );
        let metrics = metrics
            .iter()
            .map(|&i| {
                let cell = &record[i];
                let v = if cell.is_empty() {
                    None
                } else {
                    Some(cell.parse::<f64>().map_err(|_| {
                        bad(format!(
                            "line {}: {} = {cell:?} is not a number",
                            line + 2,
                            header[i]
                        ))
                    })?)
                };
                Ok((header[i].clone(), v))
            })
            .collect::<Result<Vec<_>, InputError>>()?;
        rows.push(SweepRow {
            key,
            groups,
            label,
            solver: record[solver].to_string(),
            status: record[status].to_string(),
            metrics,
        });
    }
    Ok(rows)
}

/// A coordinate as a label shows it: four significant figures.
fn short(cell: &str) -> String {
    match cell.parse::<f64>() {
        Ok(v) if v != 0.0 && (v.abs() < 1e-3 || v.abs() >= 1e5) => format!("{v:.3e}"),
        Ok(v) => {
            let s = format!("{v:.4}");
            let s = s.trim_end_matches('0').trim_end_matches('.');
            s.to_string()
        }
        Err(_) => cell.to_string(),
    }
}

/// A document on either side, or both.
pub(super) type Pair<'a> = (Option<&'a Doc>, Option<&'a Doc>);

/// The documents of two sides, paired: by kind and name for folders of them, directly for
/// two single documents of one kind. A single document against a folder of them, or two
/// single documents of different kinds, is refused.
pub(super) fn pair<'a>(old: &'a Side, new: &'a Side) -> Result<Vec<Pair<'a>>, InputError> {
    let kinds = |s: &Side| {
        if s.single {
            s.docs[0].kind.described().to_string()
        } else {
            format!("a folder of {} document(s)", s.docs.len())
        }
    };
    let mismatch = || InputError::Argument {
        message: format!(
            "mismatched kinds: OLD {} is {}, NEW {} is {}; give two of one kind (two report \
             folders, two sweeps, two ledgers, or two folders of them)",
            old.path,
            kinds(old),
            new.path,
            kinds(new)
        ),
    };
    match (old.single, new.single) {
        (true, true) => {
            if old.docs[0].kind != new.docs[0].kind {
                return Err(mismatch());
            }
            return Ok(vec![(Some(&old.docs[0]), Some(&new.docs[0]))]);
        }
        (false, false) => {}
        _ => return Err(mismatch()),
    }
    let key = |d: &'a Doc| (d.kind, d.name.as_str());
    let olds: BTreeMap<_, &Doc> = old.docs.iter().map(|d| (key(d), d)).collect();
    let news: BTreeMap<_, &Doc> = new.docs.iter().map(|d| (key(d), d)).collect();
    let mut out: Vec<Pair> = new
        .docs
        .iter()
        .map(|d| (olds.get(&key(d)).copied(), Some(d)))
        .collect();
    out.extend(
        old.docs
            .iter()
            .filter(|d| !news.contains_key(&key(d)))
            .map(|d| (Some(d), None)),
    );
    Ok(out)
}

/// The SVG figures in both documents' folders whose bytes differ, by name.
pub(super) fn changed_figures(old: &Doc, new: &Doc) -> Vec<FigurePair> {
    let (Some(od), Some(nd)) = (&old.dir, &new.dir) else {
        return Vec::new();
    };
    let svgs = |d: &Path| -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(d)
            .into_iter()
            .flatten()
            .filter_map(|e| e.ok())
            .filter_map(|e| e.file_name().to_str().map(str::to_string))
            .filter(|f| f.ends_with(".svg"))
            .collect();
        v.sort();
        v
    };
    // Every figure either side has: one on one side only differs too (its missing side
    // reads as absent), and so does one that cannot be read as a regular file.
    let mut names = svgs(od);
    names.extend(svgs(nd));
    names.sort();
    names.dedup();
    names
        .into_iter()
        .filter_map(|f| {
            let (o, n) = (od.join(&f), nd.join(&f));
            let a = read_regular(&o).ok().flatten();
            let b = read_regular(&n).ok().flatten();
            (a.is_none() || a != b).then_some(FigurePair {
                name: f,
                old: o,
                new: n,
            })
        })
        .collect()
}
