//! Journals (points.csv, `shards/K-of-N.csv`) read back without being held in memory: one
//! pass parses and checks every row ([`super::check`]) and keeps a [`Key`] per row, 40 bytes
//! (the row's [`Entry`] and where its line is); the keys are sorted, and the sorted journal is
//! written by copying those lines in order. A finish or a merge of 10^6 points of two solvers
//! so holds about 120 MB of keys, where holding the rows took 2.7 GB.

use std::fs::File;
use std::io::{self, BufReader, Read, Seek, SeekFrom, Write};

use thiserror::Error;

use crate::error::{InputError, OutputError};

use super::Plan;
use super::rows::{self, Row};
use super::summary::Entry;

/// One row of a journal, as the summary needs it and where its line is.
#[derive(Clone, Copy, Debug)]
pub struct Key {
    pub entry: Entry,
    /// The line's first byte in its file, and its length (its newline included).
    pub offset: u64,
    pub len: u32,
    /// Which of the files scanned it is in.
    pub file: u32,
}

/// A journal that cannot be kept (exit 2), or one that cannot be read (exit 1).
#[derive(Debug, Error)]
pub enum ReadError {
    #[error(transparent)]
    Input(#[from] InputError),
    #[error(transparent)]
    Io(#[from] OutputError),
}

fn io_error(name: &str) -> impl FnOnce(io::Error) -> ReadError + '_ {
    move |source| {
        ReadError::Io(OutputError {
            path: name.to_string(),
            source,
        })
    }
}

/// The length of `file`'s complete lines: bytes after its last newline are a line cut short
/// by a kill, which a reader drops.
fn complete_len(mut file: &File) -> io::Result<u64> {
    let mut end = file.seek(SeekFrom::End(0))?;
    let mut buf = vec![0u8; 1 << 16];
    while end > 0 {
        let start = end.saturating_sub(buf.len() as u64);
        let chunk = &mut buf[..(end - start) as usize];
        file.seek(SeekFrom::Start(start))?;
        file.read_exact(chunk)?;
        if let Some(i) = chunk.iter().rposition(|&b| b == b'\n') {
            return Ok(start + i as u64 + 1);
        }
        end = start;
    }
    Ok(0)
}

/// Reads journal `file` (`name` in messages), checks every row against `plan`, and adds a
/// [`Key`] (marked `index`) to `keys` for each row of a point that `keep` accepts. Returns
/// the number of rows read.
pub fn scan(
    plan: &Plan,
    mut file: &File,
    name: &str,
    index: u32,
    keep: &dyn Fn(usize) -> bool,
    keys: &mut Vec<Key>,
) -> Result<usize, ReadError> {
    let len = complete_len(file).map_err(io_error(name))?;
    file.seek(SeekFrom::Start(0)).map_err(io_error(name))?;
    let mut reader = rows::reader(BufReader::with_capacity(1 << 16, file.take(len)));
    let refuse = |message: String| ReadError::Input(InputError::Argument { message });
    rows::check_header(&plan.sweep, &mut reader, name).map_err(refuse)?;
    let mut rec = csv::StringRecord::new();
    let mut n = 0;
    loop {
        let start = reader.position().clone();
        match reader.read_record(&mut rec) {
            Ok(true) => {}
            Ok(false) => break,
            Err(e) => return Err(refuse(format!("{name}: {e}"))),
        }
        n += 1;
        let line = rec.position().map_or(start.line(), |p| p.line());
        let offset = rec.position().map_or(start.byte(), |p| p.byte());
        let invalid = |b: super::check::Bad| {
            ReadError::Input(InputError::Invalid {
                file: name.to_string(),
                key: format!("line {line}, column `{}`", b.column),
                value: b.value,
                rule: b.rule,
            })
        };
        let row = rows::parse(&plan.sweep, &rec).map_err(invalid)?;
        super::check::row(plan, &row).map_err(invalid)?;
        if keep(row.point) {
            let end = reader.position().byte();
            keys.push(Key {
                entry: Entry::of(&row, plan.sweep.metric),
                offset,
                len: u32::try_from(end - offset)
                    .map_err(|_| refuse(format!("{name}: line {line} is longer than 4 GiB")))?,
                file: index,
            });
        }
    }
    Ok(n)
}

/// Sorts `keys` by point and solver, keeps the first of any repeated row, and drops the
/// points that lack a row (a journal cut short by a kill may end in a point with some rows
/// written).
pub fn complete(plan: &Plan, keys: &mut Vec<Key>) {
    keys.sort_unstable_by_key(|k| (k.entry.point, k.entry.solver, k.file, k.offset));
    keys.dedup_by_key(|k| (k.entry.point, k.entry.solver));
    let solvers = plan.sweep.row_solvers();
    let mut out = 0;
    let mut i = 0;
    while i < keys.len() {
        let p = keys[i].entry.point;
        let j = keys[i..]
            .iter()
            .position(|k| k.entry.point != p)
            .map_or(keys.len(), |n| i + n);
        if keys[i..j]
            .iter()
            .map(|k| k.entry.solver)
            .eq(solvers.iter().copied())
        {
            keys.copy_within(i..j, out);
            out += j - i;
        }
        i = j;
    }
    keys.truncate(out);
}

/// At most this many scanned files are held open while lines are copied (a merge of many
/// shards reopens the others as needed).
const OPEN_FILES: usize = 256;

/// The scanned files, reopened as their lines are copied.
pub struct Sources<'a> {
    paths: &'a [std::path::PathBuf],
    open: Vec<Option<(BufReader<File>, u64)>>,
    order: std::collections::VecDeque<usize>,
}

impl<'a> Sources<'a> {
    /// `paths[i]` is the file scanned with index `i`.
    pub fn new(paths: &'a [std::path::PathBuf]) -> Sources<'a> {
        Sources {
            paths,
            open: (0..paths.len()).map(|_| None).collect(),
            order: Default::default(),
        }
    }

    /// The line of `key`.
    fn line(&mut self, key: &Key, buf: &mut Vec<u8>) -> Result<(), OutputError> {
        let i = key.file as usize;
        let path = &self.paths[i];
        let err = |source| OutputError {
            path: path.display().to_string(),
            source,
        };
        if self.open[i].is_none() {
            if self.order.len() >= OPEN_FILES
                && let Some(old) = self.order.pop_front()
            {
                self.open[old] = None;
            }
            let f = File::open(path).map_err(err)?;
            self.open[i] = Some((BufReader::with_capacity(1 << 16, f), 0));
            self.order.push_back(i);
        }
        let (reader, pos) = self.open[i].as_mut().expect("opened above");
        if *pos != key.offset {
            reader.seek(SeekFrom::Start(key.offset)).map_err(err)?;
        }
        buf.resize(key.len as usize, 0);
        reader.read_exact(buf).map_err(err)?;
        *pos = key.offset + u64::from(key.len);
        Ok(())
    }
}

/// Writes the lines of `keys`, in order, to `out` (`out_name` in messages), and returns the
/// first `listed` rows that are not ok, parsed again, for the report to list.
pub fn copy(
    plan: &Plan,
    keys: &[Key],
    sources: &mut Sources,
    out: &mut dyn Write,
    out_name: &str,
    listed: usize,
) -> Result<Vec<Row>, OutputError> {
    let mut buf = Vec::new();
    let mut rows = Vec::new();
    for key in keys {
        sources.line(key, &mut buf)?;
        out.write_all(&buf).map_err(|source| OutputError {
            path: out_name.to_string(),
            source,
        })?;
        if key.entry.status != rows::Status::Ok && rows.len() < listed {
            rows.push(
                rows::decode_line(&plan.sweep, &buf)
                    .expect("a line that was checked when it was scanned"),
            );
        }
    }
    Ok(rows)
}
