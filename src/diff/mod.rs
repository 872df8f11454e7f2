//! `solidpend diff`: what changed between two runs, two builds or two engine versions. Each
//! side is a report folder, a sweep folder, a claims ledger, a `summary.json`, or a folder of
//! any of them (`load`); documents are paired by kind and name, each is flattened into the
//! values its analysis states, keyed by subject and measure (`items`), and every pair of values
//! is classed ([`Class`]): unchanged within the tolerance or below the reference's measured
//! resolution, improved, regressed, changed (a value with no better direction), new or gone.
//! A changed word (a verdict, a check's outcome, a claim's verdict, a sweep row's status) is
//! never hidden by the tolerance. What differs in the inputs themselves (the scenario, the
//! sweep or claims file) and in the builds is stated beside the values (`content`).
//!
//! The renderers (`render::diff`) only format a [`Diff`].

mod classify;
mod content;
mod items;
mod load;

use std::path::PathBuf;

use serde::Serialize;

use crate::error::InputError;

pub use content::ContentChange;
pub use items::{Better, Item, Val};
pub use load::{Doc, DocKind, Side, load};

/// The default `--tolerance`: a value whose relative change is at most this is unchanged.
/// A build's results are deterministic (the committed reports regenerate byte for byte, and
/// the goldens compare to 1e-9 relative), so any change above rounding is a change of code or
/// input; 1e-6 is three decades above the goldens' cross-machine allowance and three below
/// the third significant figure the reports print.
pub const DEFAULT_TOLERANCE: f64 = 1e-6;

/// The rule for "below the resolution", as the output states it.
pub const RESOLUTION_RULE: &str = "a value is below the resolution when it is at most the \
    reference's measured accuracy: for an error of quantity q in rad or rad/s, r times the \
    reference's amplitude of q, and r for a relative error, where r is the resolution a \
    convergence study states (twice the reference's difference from a run at 100x tighter \
    tolerances) over the larger angle amplitude, and the round-off floor 1e-11 when the \
    scenario has no study (in a sweep's rows, always the floor, on the point's own \
    amplitude); a drift's floor is 1e-11 of the string's length and an energy residual's \
    1e-11 of m g (l + h); two values both below their side's resolution are unchanged";

/// How one value compares.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Class {
    /// Within the tolerance, both below the resolution, or the same word.
    Unchanged,
    /// Moved the better way (a smaller error, a check that now passes).
    Improved,
    /// Moved the worse way.
    Regressed,
    /// Moved, and has no better direction (a physical value, a claim's verdict).
    Changed,
    /// Only in NEW.
    New,
    /// Only in OLD.
    Gone,
}

impl Class {
    pub fn as_str(self) -> &'static str {
        match self {
            Class::Unchanged => "unchanged",
            Class::Improved => "improved",
            Class::Regressed => "regressed",
            Class::Changed => "changed",
            Class::New => "new",
            Class::Gone => "gone",
        }
    }
}

/// One compared value.
#[derive(Clone, Debug, Serialize)]
pub struct Entry {
    /// The solver, point and solver, check, or claim and world the value belongs to.
    pub subject: String,
    /// What is measured: `theta max-abs error`, `verdict`, `status`, ...
    pub what: String,
    /// Its unit (`rad`, `rad/s`, `J`, ...), empty when it has none.
    pub unit: &'static str,
    pub old: Option<Val>,
    pub new: Option<Val>,
    pub class: Class,
    /// (new - old) / |old| for two numbers.
    pub relative: Option<f64>,
    /// A word (verdict, status, finding): reported whenever it differs.
    pub word: bool,
}

impl Entry {
    /// Anything other than unchanged.
    pub fn moved(&self) -> bool {
        self.class != Class::Unchanged
    }
}

/// The build that wrote one side: from run.json or sweep.json.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Build {
    pub version: String,
    pub commit: Option<String>,
}

impl std::fmt::Display for Build {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "solidpend {}", self.version)?;
        if let Some(c) = &self.commit {
            write!(f, " (commit {})", &c[..c.len().min(12)])?;
        }
        Ok(())
    }
}

/// A figure whose bytes differ on the two sides, or that one side lacks (its path there
/// names where it would be).
#[derive(Clone, Debug, Serialize)]
pub struct FigurePair {
    /// The file's name, `errors.svg`.
    pub name: String,
    pub old: PathBuf,
    pub new: PathBuf,
}

/// One document (a scenario's report, a sweep, a claims ledger) on both sides, or one side.
#[derive(Clone, Debug, Serialize)]
pub struct DocDiff {
    pub kind: DocKind,
    pub name: String,
    pub old_path: Option<String>,
    pub new_path: Option<String>,
    /// The builds, when the files say.
    pub old_build: Option<Build>,
    pub new_build: Option<Build>,
    /// Where the inputs (the scenario, the sweep or claims file) differ; empty when the same.
    pub content: Vec<ContentChange>,
    /// Every compared value, unchanged ones too, in the document's order.
    pub entries: Vec<Entry>,
    /// The figures that differ, for the HTML to show side by side.
    pub figures: Vec<FigurePair>,
}

impl DocDiff {
    /// `scenario paper-h200`, `sweep engine-dt`, `claims paper`.
    pub fn label(&self) -> String {
        format!("{} {}", self.kind.as_str(), self.name)
    }
}

/// Everything `solidpend diff` found.
#[derive(Clone, Debug, Serialize)]
pub struct Diff {
    pub old: String,
    pub new: String,
    pub tolerance: f64,
    pub docs: Vec<DocDiff>,
}

/// The counts of each class over every value.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct Counts {
    pub values: usize,
    pub unchanged: usize,
    pub improved: usize,
    pub regressed: usize,
    pub changed: usize,
    pub new: usize,
    pub gone: usize,
}

impl Counts {
    pub fn get(&self, c: Class) -> usize {
        let mut copy = *self;
        *copy.slot(c)
    }

    fn slot(&mut self, c: Class) -> &mut usize {
        match c {
            Class::Unchanged => &mut self.unchanged,
            Class::Improved => &mut self.improved,
            Class::Regressed => &mut self.regressed,
            Class::Changed => &mut self.changed,
            Class::New => &mut self.new,
            Class::Gone => &mut self.gone,
        }
    }
}

impl Diff {
    pub fn entries(&self) -> impl Iterator<Item = (&DocDiff, &Entry)> {
        self.docs
            .iter()
            .flat_map(|d| d.entries.iter().map(move |e| (d, e)))
    }

    pub fn counts(&self) -> Counts {
        let mut c = Counts::default();
        for (_, e) in self.entries() {
            c.values += 1;
            *c.slot(e.class) += 1;
        }
        c
    }

    /// Documents only on one side count as a change: a report that vanished is not "nothing".
    pub fn docs_one_sided(&self) -> usize {
        self.docs
            .iter()
            .filter(|d| d.old_path.is_none() || d.new_path.is_none())
            .count()
    }

    /// Exit 1 without `--strict`: any value regressed.
    pub fn regressed(&self) -> bool {
        self.counts().regressed > 0
    }

    /// Exit 1 with `--strict`: any value, input or figure moved, or a document is on one side
    /// only.
    pub fn any_change(&self) -> bool {
        self.entries().any(|(_, e)| e.moved())
            || self.docs_one_sided() > 0
            || self
                .docs
                .iter()
                .any(|d| !d.content.is_empty() || !d.figures.is_empty())
    }
}

/// `--tolerance REL` is a relative change: finite and >= 0. The commands call this before
/// any work; [`compare`] calls it too, for the library's callers.
pub fn check_tolerance(tolerance: f64) -> Result<(), InputError> {
    if tolerance.is_finite() && tolerance >= 0.0 {
        return Ok(());
    }
    Err(InputError::Argument {
        message: format!(
            "--tolerance {tolerance}: a relative change, a finite number >= 0 (default \
             {DEFAULT_TOLERANCE:e})"
        ),
    })
}

/// Compares two loaded sides. Refused (exit 2) when their kinds cannot be paired.
pub fn compare(old: &Side, new: &Side, tolerance: f64) -> Result<Diff, InputError> {
    check_tolerance(tolerance)?;
    let pairs = load::pair(old, new)?;
    let docs = pairs
        .into_iter()
        .map(|(o, n)| compare_docs(o, n, tolerance))
        .collect::<Result<_, _>>()?;
    Ok(Diff {
        old: old.path.clone(),
        new: new.path.clone(),
        tolerance,
        docs,
    })
}

/// A document's items, refused when two state the same value (a solver id twice, a sweep's
/// row twice): which one to compare would be a guess.
fn unique_items(doc: &Doc) -> Result<Vec<Item>, InputError> {
    let items = items::items(doc);
    let mut seen = std::collections::HashSet::with_capacity(items.len());
    for i in &items {
        let key = match &i.key {
            Some(k) => (k.as_str(), ""),
            None => (i.subject.as_str(), i.what.as_str()),
        };
        if !seen.insert(key) {
            return Err(InputError::Folder {
                path: doc.path.clone(),
                problem: format!(
                    "states `{}` of {} twice, so the diff cannot tell which to compare: a \
                     file edited by hand, or two runs merged?",
                    i.what, i.subject
                ),
            });
        }
    }
    Ok(items)
}

fn compare_docs(
    old: Option<&Doc>,
    new: Option<&Doc>,
    tolerance: f64,
) -> Result<DocDiff, InputError> {
    let any = old.or(new).expect("a pair has a side");
    let old_items = old.map(unique_items).transpose()?.unwrap_or_default();
    let new_items = new.map(unique_items).transpose()?.unwrap_or_default();
    let entries = classify::join(&old_items, &new_items, tolerance);
    let content = match (old, new) {
        (Some(o), Some(n)) => content::changes(o, n),
        _ => Vec::new(),
    };
    let figures = match (old, new) {
        (Some(o), Some(n)) => load::changed_figures(o, n),
        _ => Vec::new(),
    };
    Ok(DocDiff {
        kind: any.kind,
        name: any.name.clone(),
        old_path: old.map(|d| d.path.clone()),
        new_path: new.map(|d| d.path.clone()),
        old_build: old.and_then(|d| d.build.clone()),
        new_build: new.and_then(|d| d.build.clone()),
        content,
        entries,
        figures,
    })
}

/// `v` to three significant figures, as the reports print it.
pub fn sig(v: f64) -> String {
    sig_n(v, 3)
}

/// `v` to `n` significant figures (at least 1).
pub fn sig_n(v: f64, n: usize) -> String {
    let n = n.max(1);
    if v == 0.0 {
        "0".into()
    } else if !v.is_finite() {
        format!("{v}")
    } else if (1e-2..1e4).contains(&v.abs()) {
        let decimals = (n as i32 - 1 - v.abs().log10().floor() as i32).max(0) as usize;
        format!("{v:.decimals$}")
    } else {
        format!("{v:.prec$e}", prec = n - 1)
    }
}

/// Two values shown with as many significant figures as it takes (three at least, 17 at
/// most) for them to read differently when they differ.
pub fn shown_pair(old: &Val, new: &Val) -> (String, String) {
    if let (Val::Num(a), Val::Num(b)) = (old, new) {
        for n in 3..=17 {
            let (x, y) = (sig_n(*a, n), sig_n(*b, n));
            if x != y || a == b {
                return (x, y);
            }
        }
    }
    (old.to_string(), new.to_string())
}
