//! `solidpend sweep` and `solidpend sweep-merge`: every point is built and checked before
//! anything is written; rows are journaled as points finish (a killed sweep keeps them, a
//! rerun skips them); a shard journals into `shards/K-of-N.csv`; a whole sweep, or the merge
//! of all its shards, ends in the same sorted points.csv, summary.json and report.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};

use solidpend::error::{InputError, OutputError};
use solidpend::output::{self, Journal, JournalLock, Kind};
use solidpend::render;
use solidpend::sweep::{self, Plan, Record, Row, Shard, Timing, rows};

use super::progress::Progress;
use super::{CliError, Format};

/// The file in a sweep's folder that records what started it.
const RECORD: &str = "sweep.json";

fn argument(message: String) -> CliError {
    CliError::Input(InputError::Argument { message })
}

/// `--shard K/N` or `--shard slurm` (K and N from the Slurm job array's variables).
fn shard(arg: Option<&str>) -> Result<Shard, CliError> {
    let Some(arg) = arg else {
        return Ok(Shard::All);
    };
    let (k, n) = if arg == "slurm" {
        let var = |name: &str| -> Result<usize, CliError> {
            let v = std::env::var(name).map_err(|_| {
                argument(format!(
                    "--shard slurm: ${name} is not set; run inside a Slurm job array \
                     (sbatch --array=1-N), or give --shard K/N"
                ))
            })?;
            v.parse().map_err(|_| {
                argument(format!(
                    "--shard slurm: ${name} = {v:?} is not a whole number"
                ))
            })
        };
        let (id, min, count) = (
            var("SLURM_ARRAY_TASK_ID")?,
            var("SLURM_ARRAY_TASK_MIN")?,
            var("SLURM_ARRAY_TASK_COUNT")?,
        );
        let step = match std::env::var("SLURM_ARRAY_TASK_STEP") {
            Ok(v) => v.parse().unwrap_or(1).max(1),
            Err(_) => 1,
        };
        if id < min || (id - min) % step != 0 {
            return Err(argument(format!(
                "--shard slurm: task id {id} is not on the array min {min}, step {step}"
            )));
        }
        ((id - min) / step + 1, count)
    } else {
        let parsed = arg.split_once('/').and_then(|(k, n)| {
            Some((
                k.trim().parse::<usize>().ok()?,
                n.trim().parse::<usize>().ok()?,
            ))
        });
        parsed.ok_or_else(|| {
            argument(format!(
                "--shard {arg:?}: expected K/N with whole numbers (for example 2/8), or `slurm`"
            ))
        })?
    };
    if n == 0 || k == 0 || k > n {
        return Err(argument(format!(
            "--shard {arg}: shard {k} of {n} does not exist; K runs from 1 to N"
        )));
    }
    Ok(Shard::Of { k, n })
}

/// Checks `folder` against a sweep that may have started it; `Ok(true)` when it did.
fn check_record(folder: &Path, plan: &Plan) -> Result<bool, CliError> {
    let path = folder.join(RECORD);
    let Some(bytes) = output::read_if_exists(&path)? else {
        return Ok(false);
    };
    let record: Record = serde_json::from_slice(&bytes).map_err(|e| {
        argument(format!(
            "{}: not a sweep record ({e}); move the folder aside or use another --out",
            path.display()
        ))
    })?;
    let started = sweep::plan(record).map_err(|e| {
        argument(format!(
            "{} records a sweep this version cannot rebuild ({e}); use another --out",
            path.display()
        ))
    })?;
    match sweep::difference(&started, plan) {
        None => Ok(true),
        Some(d) => Err(argument(format!(
            "{} holds a sweep that differs from {}: {d}. Rerun the sweep as it was, or use \
             another --out (or remove the folder) to start afresh",
            folder.display(),
            plan.record.sweep_file
        ))),
    }
}

fn journal_paths(folder: &Path, shard: Shard) -> (PathBuf, PathBuf) {
    match shard {
        Shard::All => (folder.join("points.csv"), folder.join("timing.csv")),
        Shard::Of { k, n } => {
            let dir = folder.join("shards");
            (
                dir.join(format!("{k}-of-{n}.csv")),
                dir.join(format!("{k}-of-{n}.timing.csv")),
            )
        }
    }
}

/// The complete rows already in a journal, restricted to `shard`'s points.
fn kept_rows(plan: &Plan, path: &Path, shard: Shard) -> Result<Vec<Row>, CliError> {
    let Some(bytes) = output::read_if_exists(path)? else {
        return Ok(Vec::new());
    };
    let rows = rows::decode(&plan.sweep, &bytes, &path.display().to_string())
        .map_err(|e| argument(format!("{e}; move the file aside to start afresh")))?;
    Ok(sweep::complete(&plan.sweep, rows)
        .into_iter()
        .filter(|r| shard.contains(r.point))
        .collect())
}

fn kept_timings(path: &Path, done: &BTreeSet<usize>) -> Result<Vec<Timing>, CliError> {
    Ok(output::read_if_exists(path)?
        .map(|b| rows::decode_timing(&b))
        .unwrap_or_default()
        .into_iter()
        .filter(|t| done.contains(&t.point))
        .collect())
}

/// The files of a sweep's folder that a command reads or replaces, besides the journals.
const FOLDER_FILES: [&str; 6] = [
    RECORD,
    "points.csv",
    "timing.csv",
    "summary.json",
    "report.md",
    "report.html",
];

/// Refuses, before any work, a FIFO, device or folder where a sweep's file goes, and anything
/// but a folder at `shards/`.
fn check_folder_files(folder: &Path, journals: &[&Path]) -> Result<(), CliError> {
    output::check_files(folder, &FOLDER_FILES)?;
    let shards = folder.join("shards");
    if let Ok(m) = std::fs::symlink_metadata(&shards)
        && !m.is_dir()
    {
        return Err(InputError::folder(
            &shards,
            "is not a folder; move it aside or use another --out",
        )
        .into());
    }
    for j in journals {
        let dir = j.parent().unwrap_or(folder);
        let name = j.file_name().map(|n| n.to_string_lossy().into_owned());
        output::check_files(dir, &[name.as_deref().unwrap_or_default()])?;
    }
    Ok(())
}

/// Checks and opens the sweep's folder, before any work: it must be nothing yet or a sweep
/// folder (its marker) holding none of `inputs`, started by this same sweep if it has a
/// record. A new folder appears whole with its marker and record (one rename), so shards
/// starting side by side find one record. Then the journal's lock is taken (another sweep
/// journaling there is refused at once), stale partial files of killed writers are removed,
/// and a folder without a record (a committed report) gets this sweep's, created once.
/// `Ok((true, _))` when rows journaled by this same sweep may be kept.
fn open_folder(
    folder: &Path,
    plan: &Plan,
    inputs: &[&Path],
    journal: &Path,
    timing: &Path,
) -> Result<(bool, JournalLock), CliError> {
    if output::check_folder(folder, Kind::Sweep, inputs)? {
        check_folder_files(folder, &[journal, timing])?;
        check_record(folder, plan)?;
    }
    let record = serde_json::to_vec_pretty(&plan.record).expect("serializable");
    output::ensure_folder(folder, Kind::Sweep, &[(RECORD.to_string(), record.clone())])?;
    let dir = journal.parent().unwrap_or(folder);
    std::fs::create_dir_all(dir).map_err(|source| OutputError {
        path: dir.display().to_string(),
        source,
    })?;
    let lock = JournalLock::try_take(journal)?;
    output::clean_stale(folder);
    if dir != folder {
        output::clean_stale(dir);
    }
    let resumed = check_record(folder, plan)?;
    if !resumed && !output::create_file_once(&folder.join(RECORD), &record)? {
        // Another shard recorded it first: it must be this same sweep.
        check_record(folder, plan)?;
    }
    Ok((resumed, lock))
}

pub(super) fn sweep_command(
    path: &Path,
    out: &Path,
    jobs: Option<usize>,
    shard_arg: Option<&str>,
    format: Format,
) -> Result<(), CliError> {
    let shard = shard(shard_arg)?;
    let pool = super::pool(jobs)?;
    super::check_writable(out, "--out")?;
    output::check_names(out)?;
    let plan = sweep::plan(sweep::read(path)?)?;
    let folder = out.join(&plan.sweep.name);
    let (points_path, timing_path) = journal_paths(&folder, shard);
    let inputs = [path, Path::new(plan.record.base_file.as_str())];
    let (resumed, _lock) = open_folder(&folder, &plan, &inputs, &points_path, &timing_path)?;
    // Rows are kept only from a folder this same sweep started: without its record, a journal
    // there may come from anything (an older build's committed report, say) and is replaced.
    let kept = if resumed {
        kept_rows(&plan, &points_path, shard)?
    } else {
        Vec::new()
    };
    let done: BTreeSet<usize> = kept.iter().map(|r| r.point).collect();
    let timings = kept_timings(&timing_path, &done)?;
    let mut head = rows::header_line(&plan.sweep);
    head.extend(rows::encode(&plan.sweep, &kept));
    let journal = Journal::start(&points_path, &head)?;
    let mut timing_head = rows::TIMING_HEADER.as_bytes().to_vec();
    timing_head.extend(rows::encode_timing(&timings));
    let timing_journal = Journal::start(&timing_path, &timing_head)?;

    let todo: Vec<usize> = (1..=plan.sweep.len())
        .filter(|&i| shard.contains(i) && !done.contains(&i))
        .collect();
    let shard_points = (1..=plan.sweep.len())
        .filter(|&i| shard.contains(i))
        .count();
    let progress = Progress::points(todo.len() as u64);
    let stop = AtomicBool::new(false);
    let failure: Mutex<Option<OutputError>> = Mutex::new(None);
    pool.install(|| {
        sweep::run(&plan, &todo, &stop, &|outcome| {
            let written = journal
                .append(&rows::encode(&plan.sweep, &outcome.rows))
                .and_then(|()| timing_journal.append(&rows::encode_timing(&outcome.timings)));
            if let Err(e) = written {
                stop.store(true, Ordering::Relaxed);
                failure
                    .lock()
                    .unwrap_or_else(|e| e.into_inner())
                    .get_or_insert(e);
            }
            progress.inc();
        })
    });
    progress.finish();
    if let Some(e) = failure.into_inner().unwrap_or_else(|e| e.into_inner()) {
        return Err(e.into());
    }
    match shard {
        Shard::All => finish(&plan, &folder, format),
        Shard::Of { k, n } => {
            if format == Format::Text {
                println!(
                    "shard {k} of {n}: {shard_points} points ({} run now, {} kept from before) in {}",
                    todo.len(),
                    done.len(),
                    points_path.display()
                );
            }
            Ok(())
        }
    }
}

/// Reads the finished journal(s), sorts them and writes points.csv, timing.csv, summary.json
/// and the report.
fn finish(plan: &Plan, folder: &Path, format: Format) -> Result<(), CliError> {
    let (points_path, timing_path) = journal_paths(folder, Shard::All);
    let rows = kept_rows(plan, &points_path, Shard::All)?;
    let done: BTreeSet<usize> = rows.iter().map(|r| r.point).collect();
    let mut timings = kept_timings(&timing_path, &done)?;
    write_results(plan, folder, &rows, &mut timings, format)
}

fn write_results(
    plan: &Plan,
    folder: &Path,
    rows: &[Row],
    timings: &mut [Timing],
    format: Format,
) -> Result<(), CliError> {
    let missing: Vec<usize> = (1..=plan.sweep.len())
        .filter(|p| rows.binary_search_by_key(p, |r| r.point).is_err())
        .collect();
    if !missing.is_empty() {
        return Err(argument(format!(
            "{}: {} of {} points have no complete rows (first: {:?})",
            folder.display(),
            missing.len(),
            plan.sweep.len(),
            &missing[..missing.len().min(10)]
        )));
    }
    let mut points = rows::header_line(&plan.sweep);
    points.extend(rows::encode(&plan.sweep, rows));
    output::write_file(&folder.join("points.csv"), &points)?;
    timings.sort_by_key(|t| (t.point, t.solver));
    let mut timing = rows::TIMING_HEADER.as_bytes().to_vec();
    timing.extend(rows::encode_timing(timings));
    output::write_file(&folder.join("timing.csv"), &timing)?;
    let summary = sweep::summary::summarize(&plan.sweep, rows);
    for (name, bytes) in render::sweep::files(&plan.sweep, rows, &summary) {
        output::write_file(&folder.join(name), &bytes)?;
    }
    match format {
        Format::Text => print!(
            "{}",
            render::sweep::console(&plan.sweep, &summary, &folder.display().to_string())
        ),
        Format::Json => println!(
            "{}",
            serde_json::to_string_pretty(&render::sweep::summary_value(&plan.sweep, &summary))
                .expect("serializable")
        ),
    }
    Ok(())
}

/// `solidpend sweep-merge`: the shards of one sweep into its points.csv, summary and report.
pub(super) fn merge_command(
    target: &Path,
    out: Option<&Path>,
    format: Format,
) -> Result<(), CliError> {
    let (plan, folder) = if target.is_file() {
        let plan = sweep::plan(sweep::read(target)?)?;
        let folder = out.unwrap_or(Path::new("reports")).join(&plan.sweep.name);
        let inputs = [target, Path::new(plan.record.base_file.as_str())];
        if output::check_folder(&folder, Kind::Sweep, &inputs)? {
            check_folder_files(&folder, &[])?;
        }
        if !check_record(&folder, &plan)? {
            return Err(argument(format!(
                "{}: no sweep was started there ({RECORD} is missing); run the shards first",
                folder.display()
            )));
        }
        (plan, folder)
    } else {
        if out.is_some() {
            return Err(argument(
                "sweep-merge FOLDER takes no --out: the folder is where the shards are".into(),
            ));
        }
        if std::fs::symlink_metadata(target).is_ok_and(|m| !m.is_dir() && !m.is_symlink()) {
            return Err(InputError::folder(
                target,
                "is neither a sweep folder nor a sweep file (a regular .toml file)",
            )
            .into());
        }
        if output::check_folder(target, Kind::Sweep, &[])? {
            check_folder_files(target, &[])?;
        }
        let path = target.join(RECORD);
        let bytes = output::read_if_exists(&path)?.ok_or_else(|| {
            argument(format!(
                "{}: not a sweep folder ({RECORD} is missing)",
                target.display()
            ))
        })?;
        let record: Record = serde_json::from_slice(&bytes)
            .map_err(|e| argument(format!("{}: not a sweep record ({e})", path.display())))?;
        (sweep::plan(record)?, target.to_path_buf())
    };
    // The merge writes points.csv: no whole sweep or other merge may journal there meanwhile.
    let _lock = JournalLock::try_take(&folder.join("points.csv"))?;
    output::clean_stale(&folder);
    let dir = folder.join("shards");
    let mut shards: Vec<(usize, usize)> = Vec::new();
    let entries = std::fs::read_dir(&dir).map_err(|e| {
        argument(format!(
            "{}: no shards to merge ({e}); run `solidpend sweep --shard K/N` first",
            dir.display()
        ))
    })?;
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        if let Some(stem) = name.strip_suffix(".csv")
            && !stem.ends_with(".timing")
            && let Some((k, n)) = stem.split_once("-of-")
            && let (Ok(k), Ok(n)) = (k.parse::<usize>(), n.parse::<usize>())
        {
            shards.push((k, n));
        }
    }
    let ns: BTreeSet<usize> = shards.iter().map(|s| s.1).collect();
    let n = match ns.len() {
        0 => {
            return Err(argument(format!(
                "{}: no shard files (K-of-N.csv)",
                dir.display()
            )));
        }
        1 => *ns.first().expect("one"),
        _ => {
            return Err(argument(format!(
                "{}: shards of different splits ({}); keep one N",
                dir.display(),
                ns.iter()
                    .map(|n| format!("of-{n}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            )));
        }
    };
    let missing: Vec<String> = (1..=n)
        .filter(|k| !shards.contains(&(*k, n)))
        .map(|k| format!("{k}-of-{n}.csv"))
        .collect();
    if !missing.is_empty() {
        return Err(argument(format!(
            "{}: missing shard(s) {}",
            dir.display(),
            missing.join(", ")
        )));
    }
    let mut rows = Vec::new();
    let mut timings = Vec::new();
    for k in 1..=n {
        let s = Shard::Of { k, n };
        let (p, t) = journal_paths(&folder, s);
        let shard_rows = kept_rows(&plan, &p, s)?;
        let have: BTreeSet<usize> = shard_rows.iter().map(|r| r.point).collect();
        let lacking: Vec<usize> = (1..=plan.sweep.len())
            .filter(|p| s.contains(*p) && !have.contains(p))
            .collect();
        if !lacking.is_empty() {
            return Err(argument(format!(
                "{}: shard {k} of {n} lacks {} of its points (first: {:?}); rerun it with \
                 --shard {k}/{n} to finish it",
                p.display(),
                lacking.len(),
                &lacking[..lacking.len().min(10)]
            )));
        }
        timings.extend(kept_timings(&t, &have)?);
        rows.extend(shard_rows);
    }
    rows.sort_by_key(|r| (r.point, r.solver));
    write_results(&plan, &folder, &rows, &mut timings, format)
}
