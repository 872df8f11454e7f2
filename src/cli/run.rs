//! `solidpend run`: run every scenario's solvers, write its folder, print a summary table.

use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use serde_json::json;

use solidpend::analysis::{self, Prepared, Streams};
use solidpend::error::OutputError;
use solidpend::output::Kind;
use solidpend::render::csv::Csv;
use solidpend::solvers::{Sample, Samples};
use solidpend::spec::SolverId;
use solidpend::{output, render};

use super::progress::Progress;
use super::{CliError, Format, load_all};

pub(super) fn run_command(
    paths: &[PathBuf],
    out: &std::path::Path,
    selection: Option<&[SolverId]>,
    convergence: Option<u32>,
    jobs: Option<usize>,
    format: Format,
) -> Result<(), CliError> {
    let pool = super::pool(jobs)?;
    // Everything that can be refused is refused before anything runs or is written.
    super::check_writable(out, "--out")?;
    let prepared = load_all(paths)?
        .into_iter()
        .map(|s| {
            let s = match convergence {
                None => s,
                Some(1) => s.with_convergence(None, "--convergence")?,
                Some(n) => s.with_convergence(Some(i64::from(n)), "--convergence")?,
            };
            analysis::prepare(s, selection)
        })
        .collect::<Result<Vec<Prepared>, _>>()?;
    // Each folder is replaced only if it is a run report that holds none of the inputs.
    output::check_names(out)?;
    for p in &prepared {
        let inputs: Vec<&Path> = paths.iter().map(PathBuf::as_path).collect();
        output::check_folder(&out.join(&p.scenario.name), Kind::RunReport, &inputs)?;
    }
    let now = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let invocation = render::Invocation {
        command: std::env::args().collect(),
        started_utc: render::utc(now),
    };
    let total: usize = prepared.iter().map(Prepared::tasks).sum();
    let progress = Progress::new(total as u64);
    let mut reports = Vec::new();
    for p in prepared {
        let name = p.scenario.name.clone();
        // The CSVs are written into the staging folder as the solvers run; the rest after.
        let staging = output::Staging::begin(out, &name, Kind::RunReport)?;
        let streams = Folder {
            staging: &staging,
            target: out.join(&name),
            error: Mutex::new(None),
        };
        let start = |id: SolverId| progress.start(&name, id.as_str());
        let a = pool.install(|| analysis::execute(p, &start, &streams))?;
        if let Some(e) = streams
            .error
            .into_inner()
            .unwrap_or_else(|e| e.into_inner())
        {
            return Err(e.into());
        }
        let dir = staging.commit(&render::scenario_files(&a, &invocation))?;
        progress.suspend(|| {
            for w in &a.warnings {
                eprintln!("warning: {name}: {}", w.message);
            }
            if format == Format::Text {
                print!("{}", render::console::run_text(&a, &dir));
            }
        });
        reports.push((a, dir));
    }
    progress.finish();
    let failed: usize = reports.iter().map(|(a, _)| a.failed.len()).sum();
    // Several scenarios: an index across them beside their folders.
    if reports.len() >= 2 {
        let analyses: Vec<_> = reports.iter().map(|(a, _)| a).collect();
        for (name, bytes) in render::index::render(&analyses) {
            output::write_file(&out.join(&name), &bytes)?;
        }
    }
    match format {
        Format::Text => {}
        Format::Json => {
            let all: Vec<_> = reports
                .iter()
                .map(|(a, dir)| {
                    let mut summary = render::summary::value(a);
                    summary["out"] = json!(dir);
                    summary["run"] = render::summary::run_value(a, &invocation);
                    summary
                })
                .collect();
            println!(
                "{}",
                serde_json::to_string_pretty(&all).expect("serializable")
            );
        }
    }
    if failed > 0 {
        return Err(CliError::SolversFailed(failed));
    }
    Ok(())
}

/// The analysis' samples streamed as CSV files into a staging folder; the first write error
/// is kept (and the run fails with it once the solvers are done).
struct Folder<'a> {
    staging: &'a output::Staging,
    /// Where the folder goes: what an error names.
    target: PathBuf,
    error: Mutex<Option<OutputError>>,
}

impl Folder<'_> {
    fn keep(&self, e: OutputError) {
        let mut slot = self.error.lock().unwrap_or_else(|e| e.into_inner());
        slot.get_or_insert(e);
    }
}

impl Streams for Folder<'_> {
    fn open(&self, name: &str) -> Option<Box<dyn Samples + Send + '_>> {
        let file = format!("{name}.csv");
        match self.staging.create(&file) {
            Ok(f) => Some(Box::new(CsvFile {
                csv: Some(Csv::new(BufWriter::with_capacity(1 << 16, f))),
                file,
                folder: self,
            })),
            Err(e) => {
                self.keep(OutputError {
                    path: self.target.join(&file).display().to_string(),
                    source: e.source,
                });
                None
            }
        }
    }

    fn discard(&self, name: &str) {
        self.staging.remove(&format!("{name}.csv"));
    }

    fn scratch(&self) -> Option<std::fs::File> {
        self.staging.scratch().map_err(|e| self.keep(e)).ok()
    }
}

/// One CSV file being written; closed (flushed, its error kept) when dropped.
struct CsvFile<'a> {
    csv: Option<Csv<BufWriter<std::fs::File>>>,
    file: String,
    folder: &'a Folder<'a>,
}

impl Samples for CsvFile<'_> {
    fn push(&mut self, s: &Sample) {
        if let Some(csv) = self.csv.as_mut() {
            csv.push(s);
        }
    }
}

impl Drop for CsvFile<'_> {
    fn drop(&mut self) {
        let Some(csv) = self.csv.take() else { return };
        if let Err(source) = csv
            .finish()
            .and_then(|w| w.into_inner().map_err(|e| e.into_error()))
        {
            self.folder.keep(OutputError {
                path: self.folder.target.join(&self.file).display().to_string(),
                source,
            });
        }
    }
}
