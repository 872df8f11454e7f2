//! The progress bar: on stderr, shown only once the work has lasted about a second, and never
//! when stderr is not a terminal.

use std::time::Duration;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// A progress bar on stderr that appears only once the work has lasted about a second, and
/// never when stderr is not a terminal (indicatif hides it then).
pub(super) struct Progress {
    bar: ProgressBar,
}

impl Progress {
    pub(super) fn new(total: u64) -> Progress {
        Self::with_template(total, "{elapsed_precise} [{bar:30}] {pos}/{len} {msg}")
    }

    /// A bar counting a sweep's points, with their rate and the time left.
    pub(super) fn points(total: u64) -> Progress {
        Self::with_template(
            total,
            "{elapsed_precise} [{bar:30}] {pos}/{len} points, {per_sec}, ETA {eta} {msg}",
        )
    }

    /// One point (or task) finished.
    pub(super) fn inc(&self) {
        self.bar.inc(1);
    }

    fn with_template(total: u64, template: &str) -> Progress {
        let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::hidden());
        bar.set_style(
            ProgressStyle::with_template(template)
                .expect("valid template")
                .progress_chars("=> "),
        );
        let delayed = bar.clone();
        // Under a thread limit the workers may start and this thread not: then no bar, not a
        // panic (the bar only shows progress).
        let _ = std::thread::Builder::new().spawn(move || {
            std::thread::sleep(Duration::from_secs(1));
            if !delayed.is_finished() {
                delayed.set_draw_target(ProgressDrawTarget::stderr());
                delayed.enable_steady_tick(Duration::from_millis(200));
            }
        });
        Progress { bar }
    }

    pub(super) fn start(&self, scenario: &str, solver: &str) {
        if self.bar.message().is_empty() {
            self.bar.set_message(format!("{scenario}: {solver}"));
        } else {
            self.bar.inc(1);
            self.bar.set_message(format!("{scenario}: {solver}"));
        }
    }

    /// Runs `f` (which prints) with the bar cleared, so lines and bar do not interleave.
    pub(super) fn suspend(&self, f: impl FnOnce()) {
        self.bar.suspend(f);
    }

    pub(super) fn finish(&self) {
        self.bar.finish_and_clear();
    }
}
