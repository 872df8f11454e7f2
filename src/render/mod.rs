//! Every output format, as pure functions from an [`Analysis`] (or a study) to bytes: the CSV
//! trajectories ([`csv`]), summary.json ([`summary`]), the tables ([`tables`], one
//! [`table::Table`] model rendered to Markdown, HTML and text), JUnit ([`junit`]), the console
//! lines ([`console`]), the report with its figures ([`report`]) and the convergence plots
//! ([`convergence`]). Nothing here computes a metric or touches the file system: the analysis
//! computed the numbers and `output` writes the bytes.

pub mod claims;
pub mod console;
pub mod convergence;
pub mod csv;
pub mod diff;
pub mod explain;
pub mod index;
pub mod junit;
pub mod report;
pub mod style;
pub mod summary;
pub mod sweep;
pub mod table;
pub mod tables;

use crate::analysis::Analysis;

/// The name of the per-folder file that holds what belongs to one invocation rather than to
/// the scenario: the path it was read from, the command line, the version, the wall-clock
/// times. Everything else in a scenario's folder is a function of the scenario's content alone
/// (so the committed reports regenerate byte for byte, whatever path or build made them);
/// this file is not, and `.gitignore` keeps it out of the repository.
pub const RUN_FILE: &str = "run.json";

/// What belongs to one invocation, for [`RUN_FILE`].
#[derive(Clone, Debug, Default)]
pub struct Invocation {
    /// The command line, program name first.
    pub command: Vec<String>,
    /// When the run started, UTC, as `YYYY-MM-DDTHH:MM:SSZ`.
    pub started_utc: String,
}

/// `YYYY-MM-DDTHH:MM:SSZ` for `secs` seconds after the Unix epoch (UTC; the proleptic
/// Gregorian calendar, by Howard Hinnant's days-to-civil algorithm).
pub fn utc(secs: u64) -> String {
    let (days, rem) = ((secs / 86_400) as i64, secs % 86_400);
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}-{month:02}-{day:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        rem / 60 % 60,
        rem % 60
    )
}

/// The CSV files of one scenario's output folder, which the caller wrote as the solvers ran
/// (through [`csv::Csv`]): each run's, then each convergence study's extrapolation.
pub fn csv_names(analysis: &Analysis) -> Vec<String> {
    let mut names: Vec<String> = analysis.runs().map(|r| format!("{}.csv", r.id())).collect();
    names.extend(
        analysis
            .compared
            .iter()
            .filter(|c| {
                c.convergence
                    .as_ref()
                    .is_some_and(|s| s.extrapolated.is_some())
            })
            .map(|c| format!("{}.extrapolated.csv", c.run.id())),
    );
    names
}

/// The other files of one scenario's output folder, name and contents.
pub fn scenario_files(analysis: &Analysis, invocation: &Invocation) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = vec![
        ("summary.json".into(), summary::render(analysis)),
        (RUN_FILE.into(), summary::run(analysis, invocation)),
    ];
    let mut data = csv_names(analysis);
    data.extend(files.iter().map(|(n, _)| n.clone()));
    files.extend(report::render(analysis, &data));
    files
}

/// The start of every HTML page solidpend writes, up to and including `<body>`: one
/// stylesheet, so that a scenario report and a sweep report look alike; `extra_css` is added
/// to it.
pub fn html_head(title: &str, extra_css: &str) -> String {
    format!(
        "<!DOCTYPE html>\n<html xmlns=\"http://www.w3.org/1999/xhtml\" lang=\"en\">\n<head>\n\
         <meta charset=\"utf-8\"/>\n<title>{}</title>\n\
         <style>body{{font-family:sans-serif;max-width:1250px;margin:1em auto;padding:0 1em;color:#111}}\
         table{{border-collapse:collapse;margin:.5em 0}}td,th{{border:1px solid #bbb;padding:2px 8px;text-align:right}}\
         td.text,th.text{{text-align:left}}img{{max-width:100%;height:auto}}\
         td.pass{{background:#e3f4e3}}td.fail{{background:#f8d7d7}}td.skip{{color:#777}}{extra_css}</style>\n\
         </head>\n<body>\n",
        xml(title)
    )
}

/// Escapes text for XML character data and attributes. Control characters XML 1.0 cannot
/// hold (all below U+0020 but tab, newline and carriage return) become U+FFFD, so that a
/// scenario's description with a stray BEL still gives well-formed XML.
pub fn xml(s: &str) -> String {
    s.chars()
        .map(|c| {
            if (c as u32) < 0x20 && !matches!(c, '\t' | '\n' | '\r') {
                '\u{FFFD}'
            } else {
                c
            }
        })
        .collect::<String>()
        .replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A number to 3 significant digits: plain between 0.01 and 10^4, scientific outside.
pub fn sig(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if !v.is_finite() {
        "n/a".into()
    } else if (1e-2..1e4).contains(&v.abs()) {
        let decimals = (2 - v.abs().log10().floor() as i32).max(0) as usize;
        format!("{v:.decimals$}")
    } else {
        format!("{v:.2e}")
    }
}
