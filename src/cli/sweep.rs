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

use solidpend::sweep::journal::{self, Key, Sources};
use solidpend::sweep::summary::Entry;
use solidpend::sweep::{self, Plan, Record, Shard, Timing, rows};

use super::progress::Progress;
use super::shard::{ShardArg, check_split, shard};
use super::{CliError, Format};

/// The file in a sweep's folder that records what started it.
const RECORD: &str = "sweep.json";

pub(super) fn argument(message: String) -> CliError {
    CliError::Input(InputError::Argument { message })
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
    // The same record makes the same plan: building every point again costs as much as the
    // plan did (half a minute at 10^6 points).
    if sweep::same_sweep(&record, &plan.record) {
        return Ok(true);
    }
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

/// The sidecar that stamps shard `k` of `n` with its sweep's identity ([`Plan::identity`]):
/// beside the journal rather than in it, so that the journal's bytes stay what a whole sweep
/// writes.
fn identity_path(folder: &Path, k: usize, n: usize) -> PathBuf {
    folder.join("shards").join(format!("{k}-of-{n}.id"))
}

/// Refuses shard `k` of `n` unless its stamp is this sweep's.
fn check_identity(plan: &Plan, folder: &Path, k: usize, n: usize) -> Result<(), CliError> {
    let path = identity_path(folder, k, n);
    let found = output::read_if_exists(&path)?;
    let found = found.as_deref().map(String::from_utf8_lossy);
    let found = found.as_deref().map(str::trim);
    if found == Some(plan.identity().as_str()) {
        return Ok(());
    }
    let journal = journal_paths(folder, Shard::Of { k, n }).0;
    Err(argument(format!(
        "{}: shard {k} of {n} is not of this sweep: {} {}; it was run from another sweep file, \
         base scenario or build than {} ({}). Move it aside and rerun it with --shard {k}/{n}",
        journal.display(),
        path.display(),
        match found {
            None => "is missing".to_string(),
            Some(id) => format!("holds {}", rows::clip(id)),
        },
        plan.record.sweep_file,
        plan.record.base_file
    )))
}

fn read_error(e: journal::ReadError) -> CliError {
    match e {
        journal::ReadError::Input(e) => CliError::Input(e),
        journal::ReadError::Io(e) => CliError::Output(e),
    }
}

/// The keys of the complete points already in a journal, restricted to `shard`'s points,
/// every row checked ([`sweep::check`]). A row that fails is refused rather than dropped and
/// recomputed: a kill cuts at most the last line, which is dropped, so a bad row was edited or
/// written by something else, and the file is the user's to look at, not ours to rewrite.
fn kept_keys(plan: &Plan, path: &Path, shard: Shard, index: u32) -> Result<Vec<Key>, CliError> {
    let Some(file) = output::open_if_exists(path)? else {
        return Ok(Vec::new());
    };
    // A finished journal holds exactly this many rows: reserved once, the keys never double.
    let mut keys =
        Vec::with_capacity(shard.count(plan.sweep.len()) * plan.sweep.row_solvers().len());
    journal::scan(
        plan,
        &file,
        &path.display().to_string(),
        index,
        &|p| shard.contains(p),
        &mut keys,
    )
    .map_err(read_error)?;
    journal::complete(plan, &mut keys);
    Ok(keys)
}

/// Which points `keys` cover, by 1-based point (index 0 unused).
fn covered(plan: &Plan, keys: &[Key]) -> Vec<bool> {
    let mut done = vec![false; plan.sweep.len() + 1];
    for k in keys {
        done[k.entry.point()] = true;
    }
    done
}

/// The timings of a journal's points that `keep` accepts, streamed (a cut-short last line
/// dropped).
fn kept_timings(
    path: &Path,
    keep: &dyn Fn(usize) -> bool,
    out: &mut Vec<Timing>,
) -> Result<(), CliError> {
    use std::io::BufRead as _;
    let Some(file) = output::open_if_exists(path)? else {
        return Ok(());
    };
    let err = |source| OutputError {
        path: path.display().to_string(),
        source,
    };
    let mut reader = std::io::BufReader::new(file);
    let mut line = Vec::new();
    let mut first = true;
    loop {
        line.clear();
        if reader.read_until(b'\n', &mut line).map_err(err)? == 0 {
            break;
        }
        if std::mem::take(&mut first) || line.last() != Some(&b'\n') {
            continue;
        }
        if let Some(t) = rows::decode_timing_line(&line)
            && keep(t.point)
        {
            out.push(t);
        }
    }
    Ok(())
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
    let ShardArg { shard, n_from } = shard(shard_arg)?;
    let pool = super::pool(jobs)?;
    super::check_writable(out, "--out")?;
    output::check_names(out)?;
    let plan = sweep::plan(sweep::read(path)?)?;
    if let Shard::Of { n, .. } = shard {
        check_split(&plan, n, &n_from)?;
    }
    let folder = out.join(&plan.sweep.name);
    let (points_path, timing_path) = journal_paths(&folder, shard);
    let inputs = [path, Path::new(plan.record.base_file.as_str())];
    let (resumed, _lock) = open_folder(&folder, &plan, &inputs, &points_path, &timing_path)?;
    // Rows are kept only from a folder this same sweep started: without its record, a journal
    // there may come from anything (an older build's committed report, say) and is replaced.
    let kept = if resumed {
        if let Shard::Of { k, n } = shard
            && points_path.exists()
        {
            check_identity(&plan, &folder, k, n)?;
        }
        kept_keys(&plan, &points_path, shard, 0)?
    } else {
        Vec::new()
    };
    let done = covered(&plan, &kept);
    let kept_points = kept.len() / plan.sweep.row_solvers().len();
    let mut timings = Vec::new();
    kept_timings(
        &timing_path,
        &|p| done.get(p).copied().unwrap_or(false),
        &mut timings,
    )?;
    let todo: Vec<usize> = (1..=plan.sweep.len())
        .filter(|&i| shard.contains(i) && !done[i])
        .collect();
    let shard_points = shard.count(plan.sweep.len());
    if todo.is_empty() && resumed {
        // Nothing to run: the journal is left as it is, and the rows just read and checked
        // are finished without reading them again.
        return match shard {
            Shard::All => write_results(&plan, &folder, kept, &[points_path], timings, format),
            Shard::Of { k, n } => {
                shard_status(k, n, shard_points, 0, kept_points, &points_path, format);
                Ok(())
            }
        };
    }
    // Everything is checked (`open_folder` wrote the record); from here on, files are written.
    if let Shard::Of { k, n } = shard {
        output::write_file(
            &identity_path(&folder, k, n),
            format!("{}\n", plan.identity()).as_bytes(),
        )?;
    }
    let sources = [points_path.clone()];
    let journal = Journal::start_with(&points_path, |w| {
        w.write_all(&rows::header_line(&plan.sweep))
            .map_err(|source| OutputError {
                path: points_path.display().to_string(),
                source,
            })?;
        let name = points_path.display().to_string();
        journal::copy(&plan, &kept, &mut Sources::new(&sources), w, &name, 0).map(|_| ())
    })?;
    drop(kept);
    let mut timing_head = rows::TIMING_HEADER.as_bytes().to_vec();
    timing_head.extend(rows::encode_timing(&timings));
    drop(timings);
    let timing_journal = Journal::start(&timing_path, &timing_head)?;
    drop(timing_head);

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
    drop((journal, timing_journal));
    match shard {
        Shard::All => finish(&plan, &folder, format),
        Shard::Of { k, n } => {
            shard_status(
                k,
                n,
                shard_points,
                todo.len(),
                kept_points,
                &points_path,
                format,
            );
            Ok(())
        }
    }
}

/// What a shard's run prints: a line, or its JSON.
fn shard_status(
    k: usize,
    n: usize,
    points: usize,
    run_now: usize,
    kept: usize,
    journal: &Path,
    format: Format,
) {
    match format {
        Format::Text => println!(
            "shard {k} of {n}: {points} points ({run_now} run now, {kept} kept from before) in {}",
            journal.display()
        ),
        Format::Json => println!(
            "{}",
            serde_json::to_string_pretty(&serde_json::json!({
                "shard": {
                    "k": k,
                    "n": n,
                    "points": points,
                    "run_now": run_now,
                    "kept": kept,
                    "journal": journal.display().to_string(),
                }
            }))
            .expect("serializable")
        ),
    }
}

/// Reads the finished journal, sorts it and writes points.csv, timing.csv, summary.json and
/// the report.
fn finish(plan: &Plan, folder: &Path, format: Format) -> Result<(), CliError> {
    let (points_path, timing_path) = journal_paths(folder, Shard::All);
    let keys = kept_keys(plan, &points_path, Shard::All, 0)?;
    let done = covered(plan, &keys);
    let mut timings = Vec::new();
    kept_timings(
        &timing_path,
        &|p| done.get(p).copied().unwrap_or(false),
        &mut timings,
    )?;
    write_results(plan, folder, keys, &[points_path], timings, format)
}

/// Writes the results of `keys` (complete points, sorted, every row checked; their lines in
/// `sources`) and `timings`. Only the keys and the timings are held, never the rows.
fn write_results(
    plan: &Plan,
    folder: &Path,
    keys: Vec<Key>,
    sources: &[PathBuf],
    mut timings: Vec<Timing>,
    format: Format,
) -> Result<(), CliError> {
    let done = covered(plan, &keys);
    let missing: Vec<usize> = (1..=plan.sweep.len())
        .filter(|&p| !done[p])
        .take(10)
        .collect();
    if !missing.is_empty() {
        let count = done[1..].iter().filter(|d| !**d).count();
        return Err(argument(format!(
            "{}: {count} of {} points have no complete rows (first: {missing:?})",
            folder.display(),
            plan.sweep.len(),
        )));
    }
    drop(done);
    let points_path = folder.join("points.csv");
    let name = points_path.display().to_string();
    let listed = output::write_file_with(&points_path, |w| {
        w.write_all(&rows::header_line(&plan.sweep))
            .map_err(|source| OutputError {
                path: name.clone(),
                source,
            })?;
        journal::copy(
            plan,
            &keys,
            &mut Sources::new(sources),
            w,
            &name,
            render::sweep::MAX_LISTED,
        )
    })?;
    timings.sort_unstable_by_key(|t| (t.point, t.solver));
    let timing_path = folder.join("timing.csv");
    output::write_file_with(&timing_path, |w| {
        let err = |source| OutputError {
            path: timing_path.display().to_string(),
            source,
        };
        w.write_all(rows::TIMING_HEADER.as_bytes()).map_err(err)?;
        for chunk in timings.chunks(4096) {
            w.write_all(&rows::encode_timing(chunk)).map_err(err)?;
        }
        Ok(())
    })?;
    drop(timings);
    let entries: Vec<Entry> = keys.into_iter().map(|k| k.entry).collect();
    let summary = sweep::summary::summarize(&plan.sweep, &entries);
    let rows = render::sweep::Rows {
        entries: &entries,
        listed: &listed,
    };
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

/// At most this many shard names are listed in a message; the rest are counted.
const LISTED_SHARDS: usize = 5;

/// `names` joined, at most [`LISTED_SHARDS`] of them and a count of the rest.
fn some_of(names: impl Iterator<Item = String>, total: usize) -> String {
    let shown: Vec<String> = names.take(LISTED_SHARDS).collect();
    let more = total.saturating_sub(shown.len());
    if more == 0 {
        shown.join(", ")
    } else {
        format!("{} and {more} more", shown.join(", "))
    }
}

/// The shards in `dir`: every `K-of-N.csv` (K and N whole numbers, 1 <= K <= N <= the sweep's
/// points), refused by name otherwise. N is only ever compared, never counted up to.
fn list_shards(plan: &Plan, dir: &Path) -> Result<Vec<(usize, usize)>, CliError> {
    let entries = std::fs::read_dir(dir).map_err(|e| {
        argument(format!(
            "{}: no shards to merge ({e}); run `solidpend sweep --shard K/N` first",
            dir.display()
        ))
    })?;
    let mut shards = Vec::new();
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        let Some(stem) = name.strip_suffix(".csv") else {
            continue;
        };
        if stem.ends_with(".timing") {
            continue;
        }
        let Some((k, n)) = stem.split_once("-of-") else {
            continue;
        };
        let file = dir.join(&name);
        let (Ok(k), Ok(n)) = (k.parse::<usize>(), n.parse::<usize>()) else {
            return Err(argument(format!(
                "{}: {} is not a shard's name (K-of-N.csv, K and N whole numbers); move it aside",
                dir.display(),
                rows::clip(&name)
            )));
        };
        if k == 0 || k > n {
            return Err(argument(format!(
                "{}: shard {k} of {n} does not exist (K runs from 1 to N); move it aside",
                file.display()
            )));
        }
        check_split(plan, n, &file.display().to_string())?;
        shards.push((k, n));
    }
    Ok(shards)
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
    let shards = list_shards(&plan, &dir)?;
    let ns: BTreeSet<usize> = shards.iter().map(|s| s.1).collect();
    let n = match ns.len() {
        0 => {
            return Err(argument(format!(
                "{}: no shard files (K-of-N.csv)",
                dir.display()
            )));
        }
        1 => *ns.first().expect("one"),
        count => {
            return Err(argument(format!(
                "{}: shards of different splits ({}); keep one N",
                dir.display(),
                some_of(ns.iter().map(|n| format!("of-{n}")), count)
            )));
        }
    };
    // n <= the sweep's points (list_shards), so this is bounded by the sweep, not a name.
    let mut present = vec![false; n + 1];
    for &(k, _) in &shards {
        present[k] = true;
    }
    let count = present[1..].iter().filter(|p| !**p).count();
    if count > 0 {
        let missing = (1..=n)
            .filter(|&k| !present[k])
            .map(|k| format!("{k}-of-{n}.csv"));
        return Err(argument(format!(
            "{}: {count} of {n} shards missing: {}",
            dir.display(),
            some_of(missing, count)
        )));
    }
    drop(present);
    let mut keys = Vec::with_capacity(plan.sweep.len() * plan.sweep.row_solvers().len());
    let mut timings = Vec::new();
    let mut sources = Vec::with_capacity(n);
    for k in 1..=n {
        let s = Shard::Of { k, n };
        check_identity(&plan, &folder, k, n)?;
        let p = journal_paths(&folder, s).0;
        let index = u32::try_from(k - 1).expect("at most 10^6 shards");
        let shard_keys = kept_keys(&plan, &p, s, index)?;
        let expected = s.count(plan.sweep.len());
        let complete = shard_keys.len() / plan.sweep.row_solvers().len();
        if complete < expected {
            // Only now are the shard's points listed (the keys are sorted by point).
            let lacking: Vec<usize> = (k..=plan.sweep.len())
                .step_by(n)
                .filter(|&p| {
                    shard_keys
                        .binary_search_by_key(&p, |key| key.entry.point())
                        .is_err()
                })
                .take(10)
                .collect();
            return Err(argument(format!(
                "{}: shard {k} of {n} lacks {} of its {expected} points (first: {lacking:?}); \
                 rerun it with --shard {k}/{n} to finish it",
                p.display(),
                expected - complete,
            )));
        }
        keys.extend(shard_keys);
        sources.push(p);
    }
    keys.sort_unstable_by_key(|k| (k.entry.point, k.entry.solver));
    let done = covered(&plan, &keys);
    for k in 1..=n {
        let s = Shard::Of { k, n };
        let keep = |p: usize| s.contains(p) && done.get(p).copied().unwrap_or(false);
        kept_timings(&journal_paths(&folder, s).1, &keep, &mut timings)?;
    }
    drop(done);
    write_results(&plan, &folder, keys, &sources, timings, format)
}
