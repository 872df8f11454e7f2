//! Reading an imported trajectory's CSV file: opened without blocking and refused unless it is
//! a regular file, streamed record by record through one reused `csv::ByteRecord` while every
//! byte is hashed (SHA-256) and counted, and only the five columns asked for kept, as `f64`
//! vectors already in seconds and radians. Every refusal names the file line (the header is
//! line 1) and, for a value, the 1-based field index and the column's name.

use std::fs;
use std::io::{self, Read};
use std::os::unix::fs::OpenOptionsExt as _;

use sha2::{Digest, Sha256};

use super::{Angles, ImportError, MAX_BYTES, Request, TimeVar};

const NOT_REGULAR: &str = "not a regular file (a folder, device, FIFO or socket); give a CSV file";

/// At most this many characters of a field are quoted in a message.
const QUOTED_CHARS: usize = 40;

/// The file's kept columns, converted: times in s, angles in rad, rates in rad/s.
pub(super) struct Table {
    pub t: Vec<f64>,
    pub theta: Vec<f64>,
    pub phi: Vec<f64>,
    /// theta_dot and phi_dot, when the header has both.
    pub rates: Option<[Vec<f64>; 2]>,
    pub sha256: String,
    pub bytes: u64,
    /// The file lines of the first and the last data row (`None` for arrays, which have no
    /// lines).
    pub lines: Option<(u64, u64)>,
}

/// The factors that turn a value into rad (`angle`), a time into s (divided by `time_div`)
/// and a rate into rad/s (`rate_mul`); refused when w cannot turn tau into t.
pub(super) fn units(time: TimeVar, angles: Angles, omega: f64) -> Result<(f64, f64, f64), String> {
    let angle = match angles {
        Angles::Rad => 1.0,
        Angles::Deg => std::f64::consts::PI / 180.0,
    };
    let (time_div, rate_mul) = match time {
        TimeVar::T => (1.0, angle),
        TimeVar::Tau => (omega, angle * omega),
    };
    if !(time_div.is_finite() && time_div > 0.0) {
        return Err(format!("w = {omega} rad/s cannot turn tau into t"));
    }
    Ok((angle, time_div, rate_mul))
}

/// A reader that hashes and counts every byte passing through it and fails once more than
/// [`MAX_BYTES`] have come: the limit holds on the bytes read, whatever size the file system
/// lists (0 for `/proc` files). It keeps its last chunk and the newlines before it, so that
/// [`Lines`] can count lines exactly: the csv crate's own line count is not a record's line
/// (it misses comment and blank lines before a record, and counts CRLF lines late).
pub(super) struct Hashing<R> {
    inner: R,
    hasher: Sha256,
    bytes: u64,
    over: bool,
    /// The last non-empty chunk read, the file offset it starts at, and the newlines before it.
    last: Vec<u8>,
    last_start: u64,
    newlines_before_last: u64,
}

/// `inner` read through a [`Hashing`] reader.
pub(super) fn hashing<R: Read>(inner: R) -> Hashing<R> {
    Hashing {
        inner,
        hasher: Sha256::new(),
        bytes: 0,
        over: false,
        last: Vec::new(),
        last_start: 0,
        newlines_before_last: 0,
    }
}

/// The SHA-256 of every byte `h` passed on, lowercase hex.
pub(super) fn digest<R>(h: Hashing<R>) -> String {
    format!("{:x}", h.hasher.finalize())
}

fn newlines(bytes: &[u8]) -> u64 {
    bytes.iter().filter(|&&b| b == b'\n').count() as u64
}

impl<R: Read> Read for Hashing<R> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        let n = self.inner.read(buf)?;
        if n == 0 {
            return Ok(0);
        }
        self.hasher.update(&buf[..n]);
        self.newlines_before_last += newlines(&self.last);
        self.last_start = self.bytes;
        self.last.clear();
        self.last.extend_from_slice(&buf[..n]);
        self.bytes += n as u64;
        if self.bytes > MAX_BYTES {
            self.over = true;
            return Err(io::Error::other("over the size limit"));
        }
        Ok(n)
    }
}

/// Counts the lines up to each record's end as the records come, forward only.
struct Lines {
    pos: u64,
    newlines: u64,
}

impl Lines {
    /// The 1-based line of the byte at `offset`: the csv reader has just consumed it, so it
    /// lies in the reader's last chunk, and no earlier than the last offset asked about.
    fn line_of<R>(&mut self, h: &Hashing<R>, offset: u64) -> u64 {
        if self.pos < h.last_start {
            self.pos = h.last_start;
            self.newlines = h.newlines_before_last;
        }
        let from = (self.pos - h.last_start) as usize;
        let to = ((offset - h.last_start) as usize).clamp(from, h.last.len());
        self.newlines += newlines(&h.last[from..to]);
        self.pos = h.last_start + to as u64;
        self.newlines + 1
    }
}

/// `bytes` as text for a message: lossy UTF-8, control characters escaped, cut to
/// [`QUOTED_CHARS`] characters.
fn quote(bytes: &[u8]) -> String {
    let text = String::from_utf8_lossy(bytes);
    let mut out = String::new();
    for (i, c) in text.chars().enumerate() {
        if i == QUOTED_CHARS {
            out.push_str("...");
            break;
        }
        if c.is_control() {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    out
}

/// The number in a field, or why it is not one.
fn number(field: &[u8]) -> Result<f64, String> {
    if field.is_empty() {
        return Err("empty, not a number".into());
    }
    match std::str::from_utf8(field)
        .ok()
        .and_then(|s| s.parse::<f64>().ok())
    {
        Some(v) if v.is_finite() => Ok(v),
        Some(_) => Err(format!("`{}` is not a finite number", quote(field))),
        None => Err(format!("`{}` is not a number", quote(field))),
    }
}

fn size_message(bytes: u64) -> String {
    format!(
        "{bytes} bytes or more; an imported trajectory may hold at most {MAX_BYTES} bytes \
         ({} MiB)",
        MAX_BYTES >> 20
    )
}

/// Opens `req.path` for reading without blocking and refuses anything but a regular file of at
/// most [`MAX_BYTES`] as the file system lists it: `O_NONBLOCK` keeps a FIFO with no writer
/// from hanging the open, and `fstat` on the opened descriptor (not the path, which could be
/// swapped between a check and the open) says what it is.
fn open(
    req: &Request,
    err: &impl Fn(Option<u64>, Option<u64>, String) -> ImportError,
) -> Result<fs::File, ImportError> {
    let file = fs::OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_NONBLOCK | libc::O_CLOEXEC)
        .open(req.path)
        .map_err(|e| match fs::metadata(req.path) {
            // A socket cannot be opened (ENXIO): say what it is, not the errno.
            Ok(meta) if !meta.is_file() => err(None, None, NOT_REGULAR.into()),
            _ => err(None, None, format!("cannot open it: {e}")),
        })?;
    let meta = file
        .metadata()
        .map_err(|e| err(None, None, format!("cannot read it: {e}")))?;
    if !meta.is_file() {
        return Err(err(None, None, NOT_REGULAR.into()));
    }
    if meta.len() > MAX_BYTES {
        return Err(err(None, None, size_message(meta.len())));
    }
    Ok(file)
}

/// Reads the file `req` names into a [`Table`], or the first reason it cannot be used.
pub(super) fn read(req: &Request) -> Result<Table, ImportError> {
    let err = |line: Option<u64>, column: Option<u64>, message: String| ImportError {
        file: req.shown.to_string(),
        line,
        column,
        message,
    };
    let file = open(req, &err)?;
    let source = hashing(file);
    let mut rdr = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(source);
    let mut rec = csv::ByteRecord::new();
    let mut lines = Lines {
        pos: 0,
        newlines: 0,
    };
    // One record and its file line (of its last byte: a record's line unless a quoted field
    // spans lines), a failure turned into a message (the size limit first: it surfaces as an
    // I/O error inside the csv reader).
    let mut next = |rdr: &mut csv::Reader<Hashing<fs::File>>,
                    rec: &mut csv::ByteRecord|
     -> Result<Option<u64>, ImportError> {
        match rdr.read_byte_record(rec) {
            Ok(false) => Ok(None),
            Ok(true) => {
                let end = rdr.position().byte();
                Ok(Some(lines.line_of(rdr.get_ref(), end.saturating_sub(1))))
            }
            Err(_) if rdr.get_ref().over => Err(err(None, None, size_message(rdr.get_ref().bytes))),
            Err(e) => Err(match e.kind() {
                csv::ErrorKind::Io(io) => err(None, None, format!("cannot read it: {io}")),
                _ => err(None, None, format!("not a readable CSV file: {e}")),
            }),
        }
    };

    // The header.
    let Some(header_line) = next(&mut rdr, &mut rec)? else {
        return Err(err(
            None,
            None,
            "empty: no header line naming the columns".into(),
        ));
    };
    // A column name that is not UTF-8 could never be named in the scenario: refused, not
    // decoded into replacement characters.
    if let Some(i) = rec.iter().position(|f| std::str::from_utf8(f).is_err()) {
        return Err(err(
            Some(header_line),
            Some(i as u64 + 1),
            format!(
                "the header's column {} is not UTF-8 text (`{}`)",
                i + 1,
                quote(&rec[i])
            ),
        ));
    }
    let names: Vec<String> = rec
        .iter()
        .enumerate()
        .map(|(i, f)| {
            let f = if i == 0 {
                f.strip_prefix(b"\xef\xbb\xbf").unwrap_or(f)
            } else {
                f
            };
            quote(f)
        })
        .collect();
    if rec
        .iter()
        .all(|f| std::str::from_utf8(f).is_ok_and(|s| s.parse::<f64>().is_ok()))
    {
        return Err(err(
            Some(header_line),
            None,
            format!(
                "the first line holds numbers (`{}`), not a header: the first line must name \
                 the columns (`{}`, `{}`, `{}` and optionally `{}`, `{}`)",
                quote(&rec.iter().collect::<Vec<_>>().join(&b","[..])),
                req.columns.time,
                req.columns.theta,
                req.columns.phi,
                req.columns.theta_dot,
                req.columns.phi_dot
            ),
        ));
    }
    let listed = names
        .iter()
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ");
    // The field index of a column, if the header has it (twice is refused: which one?).
    let find = |name: &str, quantity: &str| -> Result<Option<usize>, ImportError> {
        let mut at = names.iter().enumerate().filter(|(_, n)| *n == name);
        match (at.next(), at.next()) {
            (Some((i, _)), None) => Ok(Some(i)),
            (None, _) => Ok(None),
            (Some((i, _)), Some((j, _))) => Err(err(
                Some(header_line),
                Some(j as u64 + 1),
                format!(
                    "column `{name}` ({quantity}) appears twice in the header, as fields {} and {}",
                    i + 1,
                    j + 1
                ),
            )),
        }
    };
    let need = |name: &str, quantity: &str, key: &str| -> Result<usize, ImportError> {
        find(name, quantity)?.ok_or_else(|| {
            err(
                Some(header_line),
                None,
                format!(
                    "no column `{name}` ({quantity}; `{}.columns.{key}` names it); the header's \
                     columns are {listed}",
                    req.key
                ),
            )
        })
    };
    let c = &req.columns;
    let time_word = match req.time {
        TimeVar::T => "the time t",
        TimeVar::Tau => "the time tau = w t",
    };
    let time_key = match req.time {
        TimeVar::T => "t",
        TimeVar::Tau => "tau",
    };
    let i_t = need(c.time, time_word, time_key)?;
    let i_theta = need(c.theta, "theta", "theta")?;
    let i_phi = need(c.phi, "phi", "phi")?;
    let rate_cols = match (find(c.theta_dot, "theta_dot")?, find(c.phi_dot, "phi_dot")?) {
        (Some(a), Some(b)) => Some([a, b]),
        (None, None) => None,
        (Some(_), None) | (None, Some(_)) => {
            let (has, lacks) = if find(c.theta_dot, "theta_dot")?.is_some() {
                (c.theta_dot, c.phi_dot)
            } else {
                (c.phi_dot, c.theta_dot)
            };
            return Err(err(
                Some(header_line),
                None,
                format!(
                    "the header has the rate column `{has}` but not `{lacks}`: give both rate \
                     columns or neither (`{}.columns` names them); the header's columns are \
                     {listed}",
                    req.key
                ),
            ));
        }
    };

    // Unit conversions, applied as each value is read.
    let (angle, time_div, rate_mul) =
        units(req.time, req.angles, req.omega).map_err(|m| err(None, None, m))?;

    let mut table = Table {
        t: Vec::new(),
        theta: Vec::new(),
        phi: Vec::new(),
        rates: rate_cols.map(|_| [Vec::new(), Vec::new()]),
        sha256: String::new(),
        bytes: 0,
        lines: None,
    };
    let mut prev: Option<(f64, f64, u64)> = None;
    while let Some(line) = next(&mut rdr, &mut rec)? {
        crate::interrupt::check();
        if rec.len() != names.len() {
            return Err(err(
                Some(line),
                None,
                format!(
                    "{} fields, but the header (line {header_line}) has {}",
                    rec.len(),
                    names.len()
                ),
            ));
        }
        let value = |i: usize| {
            number(&rec[i]).map_err(|m| {
                err(
                    Some(line),
                    Some(i as u64 + 1),
                    format!("column `{}`: {m}", names[i]),
                )
            })
        };
        let raw_t = value(i_t)?;
        let t = raw_t / time_div;
        // Compared after the conversion (two close tau could round to one t), quoted as
        // written.
        if let Some((p, p_t, p_line)) = prev
            && t <= p_t
        {
            return Err(err(
                Some(line),
                Some(i_t as u64 + 1),
                format!(
                    "column `{}`: {raw_t} does not follow {p} (line {p_line}): times must \
                     increase strictly",
                    names[i_t]
                ),
            ));
        }
        prev = Some((raw_t, t, line));
        table.t.push(t);
        table.theta.push(value(i_theta)? * angle);
        table.phi.push(value(i_phi)? * angle);
        if let (Some([a, b]), Some([ra, rb])) = (rate_cols, table.rates.as_mut()) {
            ra.push(value(a)? * rate_mul);
            rb.push(value(b)? * rate_mul);
        }
        let first = table.lines.map_or(line, |l| l.0);
        table.lines = Some((first, line));
    }
    // A vector grown by doubling holds up to twice its length; the last doubling's spare
    // (5% at 10^6 rows) is given back, usually in place.
    for column in [&mut table.t, &mut table.theta, &mut table.phi]
        .into_iter()
        .chain(table.rates.iter_mut().flatten())
    {
        column.shrink_to_fit();
    }
    let source = rdr.into_inner();
    table.bytes = source.bytes;
    table.sha256 = digest(source);
    Ok(table)
}
