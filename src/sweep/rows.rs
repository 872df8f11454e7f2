//! The sweep's results as rows: one per point and solver, with the point's coordinates and
//! groups, a status and the error metrics against the reference, and their CSV form (written
//! as points finish, read back to resume a sweep and to merge shards). Numbers are written in
//! their shortest round-trip form, so rows read back and written again give the same bytes.

use std::fmt;
use std::str::FromStr;

use serde::Serialize;

use crate::spec::{Metric, SolverId};

use super::check::Bad;
use super::spec::Sweep;

/// What became of one solver at one point.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Status {
    /// It ran, and its errors are measured against a reference that holds.
    Ok,
    /// It does not exist here, decided before anything ran: a series whose denominator
    /// vanishes, or no periodic orbit to start from.
    Refused,
    /// It ran and failed (diverged, a solver error), or the reference shows that the
    /// taut-string model does not hold (the string goes slack); errors measured anyway are
    /// kept in the row.
    Failed,
}

impl Status {
    pub const ALL: [Status; 3] = [Status::Ok, Status::Refused, Status::Failed];

    pub fn as_str(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Refused => "refused",
            Status::Failed => "failed",
        }
    }
}

impl fmt::Display for Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for Status {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Status::ALL
            .into_iter()
            .find(|st| st.as_str() == s)
            .ok_or_else(|| format!("unknown status `{s}` (ok, refused, failed)"))
    }
}

/// The derived groups a row carries, in column order.
pub const GROUP_COLUMNS: [&str; 7] = ["eps", "delta", "sigma", "mu", "gamma", "omega_n2", "Omega2"];

/// A solver's errors against the reference at one point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RowErrors {
    /// max |difference| of theta, phi (rad), theta_dot, phi_dot (rad/s).
    pub max_abs: [f64; 4],
    /// max-abs over the reference's amplitude, theta and phi.
    pub relative: [f64; 2],
    /// RMS difference, theta and phi (rad).
    pub rms: [f64; 2],
}

impl RowErrors {
    /// The larger of the theta and phi values of `metric`: the one number a map shows.
    pub fn angle(&self, metric: Metric) -> f64 {
        let pair = match metric {
            Metric::MaxAbs => [self.max_abs[0], self.max_abs[1]],
            Metric::Relative => self.relative,
            Metric::Rms => self.rms,
        };
        // NaN (a zero amplitude) must not hide the other angle's value.
        match (pair[0].is_nan(), pair[1].is_nan()) {
            (true, true) => f64::NAN,
            (true, false) => pair[1],
            (false, true) => pair[0],
            (false, false) => pair[0].max(pair[1]),
        }
    }
}

/// One row of points.csv.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    pub point: usize,
    /// One value per axis.
    pub coords: Vec<f64>,
    /// The point's derived groups, as [`GROUP_COLUMNS`].
    pub groups: [f64; 7],
    pub solver: SolverId,
    pub status: Status,
    /// `None` for the reference's own row and where nothing was measured.
    pub errors: Option<RowErrors>,
    pub steps: Option<u64>,
    pub message: String,
}

/// One row of timing.csv: how long a solver took at a point, s.
#[derive(Clone, Debug, PartialEq)]
pub struct Timing {
    pub point: usize,
    pub solver: SolverId,
    pub wall_s: f64,
}

/// The error columns, in order: `RowErrors` max_abs, relative, rms.
pub const METRIC_COLUMNS: [&str; 8] = [
    "theta_max_abs",
    "phi_max_abs",
    "theta_dot_max_abs",
    "phi_dot_max_abs",
    "theta_rel",
    "phi_rel",
    "theta_rms",
    "phi_rms",
];

/// The axis columns that points.csv writes: every axis's name; a derived group named like an
/// axis is not written twice (the axis column holds the requested value).
fn group_columns(sweep: &Sweep) -> Vec<(usize, &'static str)> {
    written_groups(sweep).collect()
}

/// The groups points.csv writes a column for, with their index in [`GROUP_COLUMNS`].
pub fn written_groups(sweep: &Sweep) -> impl Iterator<Item = (usize, &'static str)> + '_ {
    GROUP_COLUMNS
        .iter()
        .enumerate()
        .filter(|(_, g)| !sweep.axes.iter().any(|a| a.name == **g))
        .map(|(i, g)| (i, *g))
}

/// A fingerprint of the groups a row writes (their bits, in column order): what a plan keeps
/// per point, eight bytes instead of the 56 of the groups, to check rows read back against.
pub fn groups_fingerprint(sweep: &Sweep, groups: &[f64; 7]) -> u64 {
    use sha2::Digest as _;
    let mut h = sha2::Sha256::new();
    for (i, _) in written_groups(sweep) {
        h.update(groups[i].to_bits().to_le_bytes());
    }
    let d = h.finalize();
    u64::from_le_bytes(d[..8].try_into().expect("a SHA-256 digest has 32 bytes"))
}

/// The header of points.csv.
pub fn header(sweep: &Sweep) -> Vec<String> {
    let mut h = vec!["point".to_string()];
    h.extend(sweep.axes.iter().map(|a| a.name.clone()));
    h.extend(group_columns(sweep).iter().map(|(_, g)| g.to_string()));
    h.extend(["solver", "status"].map(String::from));
    h.extend(METRIC_COLUMNS.map(String::from));
    h.extend(["steps", "message"].map(String::from));
    h
}

/// A number as points.csv writes it: shortest round-trip, `NaN`, `inf`, `-inf`.
pub fn num(v: f64) -> String {
    if v.is_nan() {
        "NaN".into()
    } else if v.is_infinite() {
        if v > 0.0 { "inf" } else { "-inf" }.into()
    } else {
        ryu::Buffer::new().format_finite(v).to_string()
    }
}

fn csv_writer() -> csv::Writer<Vec<u8>> {
    csv::WriterBuilder::new()
        .has_headers(false)
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(Vec::new())
}

/// The header line of points.csv.
pub fn header_line(sweep: &Sweep) -> Vec<u8> {
    let mut w = csv_writer();
    w.write_record(header(sweep)).expect("writing to memory");
    w.into_inner().expect("writing to memory")
}

/// `rows` as CSV lines (no header).
pub fn encode(sweep: &Sweep, rows: &[Row]) -> Vec<u8> {
    let groups = group_columns(sweep);
    let mut w = csv_writer();
    for r in rows {
        let mut rec = vec![r.point.to_string()];
        rec.extend(r.coords.iter().map(|&v| num(v)));
        rec.extend(groups.iter().map(|(i, _)| num(r.groups[*i])));
        rec.push(r.solver.to_string());
        rec.push(r.status.to_string());
        match &r.errors {
            Some(e) => rec.extend(
                e.max_abs
                    .iter()
                    .chain(&e.relative)
                    .chain(&e.rms)
                    .map(|&v| num(v)),
            ),
            None => rec.extend(std::iter::repeat_n(String::new(), METRIC_COLUMNS.len())),
        }
        rec.push(r.steps.map(|s| s.to_string()).unwrap_or_default());
        rec.push(r.message.clone());
        w.write_record(&rec).expect("writing to memory");
    }
    w.into_inner().expect("writing to memory")
}

/// The header line of timing.csv.
pub const TIMING_HEADER: &str = "point,solver,wall_s\n";

/// `timings` as CSV lines (no header).
pub fn encode_timing(timings: &[Timing]) -> Vec<u8> {
    let mut out = String::new();
    for t in timings {
        out.push_str(&format!("{},{},{}\n", t.point, t.solver, num(t.wall_s)));
    }
    out.into_bytes()
}

/// Rows read back from a journal held in memory (the tests' way; a sweep streams its
/// journals through [`super::journal`]). A last line cut short by a kill is dropped, not an
/// error; anything else that does not parse is (`name` labels the file in the message).
pub fn decode(sweep: &Sweep, bytes: &[u8], name: &str) -> Result<Vec<Row>, String> {
    let complete = match bytes.iter().rposition(|&b| b == b'\n') {
        Some(end) => &bytes[..=end],
        None => &bytes[..0],
    };
    let mut reader = reader(complete);
    check_header(sweep, &mut reader, name)?;
    let mut rows = Vec::new();
    for rec in reader.records() {
        let rec = rec.map_err(|e| format!("{name}: {e}"))?;
        let line = rec.position().map_or(0, |p| p.line());
        rows.push(parse(sweep, &rec).map_err(|b| {
            format!(
                "{name}: line {line}, column `{}` = {}: {}",
                b.column, b.value, b.rule
            )
        })?);
    }
    Ok(rows)
}

/// One line of points.csv (no header) as a row, if it parses.
pub fn decode_line(sweep: &Sweep, line: &[u8]) -> Option<Row> {
    let mut r = csv::ReaderBuilder::new()
        .has_headers(false)
        .from_reader(line);
    let rec = r.records().next()?.ok()?;
    parse(sweep, &rec).ok()
}

/// A CSV reader of a journal's complete lines.
pub fn reader<R: std::io::Read>(r: R) -> csv::Reader<R> {
    csv::ReaderBuilder::new().has_headers(true).from_reader(r)
}

/// Checks the header a journal starts with (none: an empty journal).
pub fn check_header<R: std::io::Read>(
    sweep: &Sweep,
    reader: &mut csv::Reader<R>,
    name: &str,
) -> Result<(), String> {
    let expected = header(sweep);
    let found: Vec<String> = reader
        .headers()
        .map_err(|e| format!("{name}: {e}"))?
        .iter()
        .map(String::from)
        .collect();
    if !found.is_empty() && found != expected {
        return Err(format!(
            "{name}: its columns are [{}], this sweep writes [{}]",
            found.join(","),
            expected.join(",")
        ));
    }
    Ok(())
}

/// One record of points.csv as a row; what does not parse is named by its column. The point
/// is bounded to the sweep's; everything else about the row is [`super::check`]'s.
pub fn parse(sweep: &Sweep, rec: &csv::StringRecord) -> Result<Row, Bad> {
    // The column names are built only for a message: a finish parses millions of rows.
    let bad = |i: usize, rule: &str| Bad {
        column: header(sweep)[i].clone(),
        value: clip(&rec[i]),
        rule: rule.to_string(),
    };
    let fields = 1 + sweep.axes.len() + written_groups(sweep).count() + 4 + METRIC_COLUMNS.len();
    if rec.len() != fields {
        return Err(Bad {
            column: "(all)".into(),
            value: format!("{} fields", rec.len()),
            rule: format!("a row has {fields}"),
        });
    }
    let f = |i: usize| -> Result<f64, Bad> {
        rec[i].parse::<f64>().map_err(|_| bad(i, "not a number"))
    };
    let point: usize = rec[0].parse().map_err(|_| bad(0, "not a whole number"))?;
    if point == 0 || point > sweep.len() {
        return Err(bad(
            0,
            &format!("outside this sweep's points 1..={}", sweep.len()),
        ));
    }
    let n_axes = sweep.axes.len();
    let coords = (1..=n_axes).map(f).collect::<Result<Vec<_>, _>>()?;
    let mut g = [f64::NAN; 7];
    let mut col = 1 + n_axes;
    for (i, _) in written_groups(sweep) {
        g[i] = f(col)?;
        col += 1;
    }
    // A group named like an axis is that axis's value.
    for (i, name) in GROUP_COLUMNS.iter().enumerate() {
        if let Some(k) = sweep.axes.iter().position(|a| a.name == *name) {
            g[i] = coords[k];
        }
    }
    let solver: SolverId = rec[col].parse().map_err(|_| bad(col, "not a solver"))?;
    let status: Status = rec[col + 1].parse().map_err(|e: String| bad(col + 1, &e))?;
    col += 2;
    let errors = if (col..col + METRIC_COLUMNS.len()).all(|i| rec[i].is_empty()) {
        None
    } else {
        let v = (col..col + METRIC_COLUMNS.len())
            .map(f)
            .collect::<Result<Vec<_>, _>>()?;
        Some(RowErrors {
            max_abs: [v[0], v[1], v[2], v[3]],
            relative: [v[4], v[5]],
            rms: [v[6], v[7]],
        })
    };
    col += METRIC_COLUMNS.len();
    let steps = if rec[col].is_empty() {
        None
    } else {
        Some(
            rec[col]
                .parse()
                .map_err(|_| bad(col, "not a whole number"))?,
        )
    };
    Ok(Row {
        point,
        coords,
        groups: g,
        solver,
        status,
        errors,
        steps,
        message: rec[col + 1].to_string(),
    })
}

/// A value quoted in a message: at most 40 characters, escaped, so that a hostile file cannot
/// flood a terminal.
pub fn clip(v: &str) -> String {
    let mut s: String = v
        .chars()
        .take(40)
        .collect::<String>()
        .escape_debug()
        .to_string();
    if v.chars().count() > 40 {
        s.push_str("...");
    }
    format!("`{s}`")
}

/// One line of timing.csv read back (`None` for the header or a line that does not parse:
/// timings are not reproducible, so nothing is checked against them).
pub fn decode_timing_line(line: &[u8]) -> Option<Timing> {
    let line = std::str::from_utf8(line).ok()?.trim_end_matches('\n');
    let mut it = line.split(',');
    Some(Timing {
        point: it.next()?.parse().ok()?,
        solver: it.next()?.parse().ok()?,
        wall_s: it.next()?.parse().ok()?,
    })
}
