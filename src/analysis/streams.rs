//! Where a run's samples go as the solvers make them: the [`Streams`] a caller hands to
//! [`execute`](super::execute). The CLI streams them into CSV files; [`Collect`] keeps them in
//! memory as trajectories (for library users and tests with runs short enough to hold);
//! [`Nowhere`] keeps nothing (`check`, sweeps).

use crate::solvers::{Sample, Samples, Trajectory};

/// Where the samples of each solver's run go as they are made (a report's CSV files): the
/// analysis itself keeps only what it folds. [`Nowhere`] keeps nothing.
pub trait Streams: Sync {
    /// A sink for the output `name` (a solver id, or `<id>.extrapolated`), or `None` when it
    /// is not kept. Dropping the sink closes it.
    fn open(&self, name: &str) -> Option<Box<dyn Samples + Send + '_>>;
    /// The output `name` is incomplete (its solver failed): remove it.
    fn discard(&self, name: &str);
    /// A scratch file for a convergence study to spill its finest level to, or `None` when no
    /// extrapolated trajectory is kept.
    fn scratch(&self) -> Option<std::fs::File>;
}

/// Keeps no samples: for `check`, sweeps and tests.
pub struct Nowhere;

impl Streams for Nowhere {
    fn open(&self, _: &str) -> Option<Box<dyn Samples + Send + '_>> {
        None
    }
    fn discard(&self, _: &str) {}
    fn scratch(&self) -> Option<std::fs::File> {
        None
    }
}

/// Keeps every output's samples in memory, each as a [`Trajectory`]: for a library user (or a
/// test) who wants whole trajectories of a run short enough to hold.
#[derive(Default)]
pub struct Collect {
    kept: std::sync::Mutex<std::collections::BTreeMap<String, Trajectory>>,
}

impl Collect {
    /// The samples of output `name` (a solver id, or `<id>.extrapolated`), if it was kept.
    pub fn trajectory(&self, name: &str) -> Option<Trajectory> {
        let kept = self.kept.lock().unwrap_or_else(|e| e.into_inner());
        kept.get(name).cloned()
    }
}

struct Collecting<'a> {
    into: &'a Collect,
    name: String,
    trajectory: Trajectory,
}

impl Samples for Collecting<'_> {
    fn push(&mut self, s: &Sample) {
        self.trajectory.push(s);
    }
}

impl Drop for Collecting<'_> {
    fn drop(&mut self) {
        let mut kept = self.into.kept.lock().unwrap_or_else(|e| e.into_inner());
        kept.insert(
            std::mem::take(&mut self.name),
            std::mem::take(&mut self.trajectory),
        );
    }
}

impl Streams for Collect {
    fn open(&self, name: &str) -> Option<Box<dyn Samples + Send + '_>> {
        Some(Box::new(Collecting {
            into: self,
            name: name.to_string(),
            trajectory: Trajectory::default(),
        }))
    }
    fn discard(&self, name: &str) {
        let mut kept = self.kept.lock().unwrap_or_else(|e| e.into_inner());
        kept.remove(name);
    }
    /// An anonymous file in the system's temporary folder.
    fn scratch(&self) -> Option<std::fs::File> {
        tempfile::tempfile().ok()
    }
}
