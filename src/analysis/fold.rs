//! Folding a solver's samples as they arrive, so that memory does not grow with the run's
//! duration: the error metrics against the reference, the diagnostics' summaries, and the
//! [`Shown`] rows the figures and the animation draw, each computed in one pass without
//! keeping the samples. Only the reference's states are kept (every other solver is measured
//! against them). The samples also go on, untouched, to the caller's sink (a CSV file).
//!
//! A short run keeps every sample for its figures ([`KEEP_ALL`]); a longer one keeps, per
//! bucket of consecutive samples, the samples at which each drawn quantity is smallest and
//! largest, plus the animation's frames and the ends: the figures decimate by the same rule
//! (bucket extremes), so every visible peak survives.

use serde::Serialize;

use super::metrics::{Accumulated, ErrorMetrics};
use crate::model::{Params, State, diagnostics};
use crate::series::Harmonics;
use crate::solvers::{Sample, Samples};

/// A run of at most this many samples keeps every one for its figures (about 0.6 MB a solver):
/// short runs are drawn exactly as computed.
pub const KEEP_ALL: usize = 4_000;
/// A longer run keeps the extremes of this many buckets: twice the figures' own 250 buckets of
/// extremes, so their decimation finds every peak among the rows kept.
pub const BUCKETS: usize = 500;
/// The animation shows at most this many frames, evenly spaced over the samples.
pub const FRAMES: usize = 600;

/// The sample stride between the animation's frames for `n` samples.
pub fn frame_stride(n: usize) -> usize {
    n.div_ceil(FRAMES).max(1)
}

/// One kept sample of a solver, with what the figures draw of it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Row {
    /// The sample's index on the grid.
    pub k: usize,
    /// s.
    pub t: f64,
    pub state: State,
    /// state - the reference's state at the same sample (zero for the reference).
    pub error: State,
    /// The solver's tension, N (the model's for ODE solvers, the joint's for the engine).
    pub tension: Option<f64>,
    /// E - E0 - W, J.
    pub energy_residual: Option<f64>,
    /// The engine's |O1 O2| - l, m.
    pub drift: Option<f64>,
    /// The engine's tension minus the model's at the reference state, N.
    pub tension_error: Option<f64>,
}

impl Row {
    /// The values whose extremes a long run keeps.
    fn channels(&self) -> [Option<f64>; 12] {
        let s = |q: usize| Some(self.state[q]);
        let e = |q: usize| Some(self.error[q]);
        [
            s(0),
            s(1),
            s(2),
            s(3),
            e(0),
            e(1),
            e(2),
            e(3),
            self.tension,
            self.energy_residual,
            self.drift,
            self.tension_error,
        ]
    }
}

/// What the figures and the animation show of one solver: rows in sample order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Shown {
    pub rows: Vec<Row>,
}

impl Shown {
    /// The row of sample `k`, if it was kept (the animation's frames always are).
    pub fn at(&self, k: usize) -> Option<&Row> {
        self.rows
            .binary_search_by_key(&k, |r| r.k)
            .ok()
            .map(|i| &self.rows[i])
    }
}

/// Keeps every row of a short run, the bucket extremes of a long one.
struct Keeper {
    n: usize,
    /// Samples per bucket; 0 keeps every row.
    bucket: usize,
    stride: usize,
    lo: [Option<(f64, Row)>; 12],
    hi: [Option<(f64, Row)>; 12],
    must: Vec<Row>,
    shown: Shown,
}

impl Keeper {
    fn new(n: usize) -> Keeper {
        Keeper {
            n,
            bucket: if n <= KEEP_ALL {
                0
            } else {
                n.div_ceil(BUCKETS)
            },
            stride: frame_stride(n),
            lo: [None; 12],
            hi: [None; 12],
            must: Vec::new(),
            shown: Shown::default(),
        }
    }

    fn push(&mut self, row: Row) {
        if self.bucket == 0 {
            self.shown.rows.push(row);
            return;
        }
        if row.k == 0 || row.k + 1 == self.n || row.k.is_multiple_of(self.stride) {
            self.must.push(row);
        }
        for (c, v) in row.channels().into_iter().enumerate() {
            let Some(v) = v else { continue };
            if self.lo[c].is_none_or(|(m, _)| v < m) {
                self.lo[c] = Some((v, row));
            }
            if self.hi[c].is_none_or(|(m, _)| v > m) {
                self.hi[c] = Some((v, row));
            }
        }
        if (row.k + 1).is_multiple_of(self.bucket) || row.k + 1 == self.n {
            self.flush();
        }
    }

    fn flush(&mut self) {
        let mut rows = std::mem::take(&mut self.must);
        for slot in self.lo.iter_mut().chain(self.hi.iter_mut()) {
            if let Some((_, r)) = slot.take() {
                rows.push(r);
            }
        }
        rows.sort_by_key(|r| r.k);
        rows.dedup_by_key(|r| r.k);
        self.shown.rows.extend(rows);
    }

    fn finish(mut self) -> Shown {
        if self.bucket != 0 {
            self.flush();
        }
        self.shown
    }
}

/// Summaries of a solver's diagnostics (each `None` when the solver does not provide it).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct DiagnosticSummary {
    /// The smallest string tension along the trajectory, N.
    pub min_tension_n: Option<f64>,
    /// The first sample time with negative tension, s.
    pub first_slack_s: Option<f64>,
    /// max |E - E0 - W|, J.
    pub max_abs_energy_residual_j: Option<f64>,
    /// E - E0 - W at the last sample, J (signed: negative when energy was lost).
    pub final_energy_residual_j: Option<f64>,
    /// max ||O1 O2| - l| of the engine, m.
    pub max_abs_drift_m: Option<f64>,
    /// The fraction of samples at which the engine's rope carried no force.
    pub slack_fraction: Option<f64>,
}

/// max |x| per quantity, folded.
pub(crate) fn widen(amplitudes: &mut [f64; 4], x: &State) {
    for (a, v) in amplitudes.iter_mut().zip(x) {
        *a = a.max(v.abs());
    }
}

/// A closed-form companion the solver is also compared with at each sample (the paper's ODE
/// against its printed series: the paper's own "full agreement").
pub struct Companion {
    pub harmonics: Harmonics,
    pub omega: f64,
}

/// The fold of one solver's samples: a [`Samples`] sink.
pub struct Fold<'a> {
    params: &'a Params,
    /// The reference's states; `None` while folding the reference itself (which keeps its
    /// states instead).
    reference: Option<&'a [State]>,
    kept: Option<Vec<State>>,
    /// Whether the solver's tension is the engine's own (compared with the model's).
    engine: bool,
    companion: Option<(Companion, Accumulated, [f64; 4])>,
    difference: Accumulated,
    amplitudes: [f64; 4],
    n: usize,
    min_tension: Option<f64>,
    first_slack: Option<f64>,
    max_energy: Option<f64>,
    last_energy: Option<f64>,
    max_drift: Option<f64>,
    slack: Option<usize>,
    keeper: Keeper,
    tee: Option<Box<dyn Samples + Send + 'a>>,
}

/// What a fold found.
pub struct Folded {
    pub diagnostics: DiagnosticSummary,
    pub shown: Shown,
    /// max |quantity| of the solver's own trajectory.
    pub amplitudes: [f64; 4],
    /// The differences from the reference (over the reference's amplitudes); zero for the
    /// reference itself.
    pub error: ErrorMetrics,
    /// The solver's states: the reference's, or an engine's asked for with
    /// [`Fold::keeping_states`].
    pub states: Option<Vec<State>>,
    /// Against the companion, over the companion's amplitudes.
    pub companion: Option<ErrorMetrics>,
}

impl<'a> Fold<'a> {
    /// The fold of the reference over `n` samples: it keeps its states.
    pub fn reference(
        params: &'a Params,
        n: usize,
        tee: Option<Box<dyn Samples + Send + 'a>>,
    ) -> Fold<'a> {
        let mut f = Fold::new(params, None, false, n, tee);
        f.kept = Some(Vec::with_capacity(n));
        f
    }

    /// The fold of a solver measured against `reference`'s states; `engine` when its tension
    /// is the engine's own.
    pub fn new(
        params: &'a Params,
        reference: Option<&'a [State]>,
        engine: bool,
        n: usize,
        tee: Option<Box<dyn Samples + Send + 'a>>,
    ) -> Fold<'a> {
        Fold {
            params,
            reference,
            kept: None,
            engine,
            companion: None,
            difference: Accumulated::default(),
            amplitudes: [0.0; 4],
            n: 0,
            min_tension: None,
            first_slack: None,
            max_energy: None,
            last_energy: None,
            max_drift: None,
            slack: None,
            keeper: Keeper::new(n),
            tee,
        }
    }

    /// Also keeps the solver's states (32 B a sample), returned in [`Folded::states`]: an
    /// engine's, for its partner of another engine to be compared with (`engines`).
    pub fn keeping_states(mut self) -> Fold<'a> {
        self.kept = Some(Vec::with_capacity(self.keeper.n));
        self
    }

    /// Also compares every sample with `companion`.
    pub fn with_companion(mut self, companion: Companion) -> Fold<'a> {
        self.companion = Some((companion, Accumulated::default(), [0.0; 4]));
        self
    }

    /// The results, with relative errors over the reference's `amplitudes` (`None` while
    /// folding the reference: over its own). The caller's sink is closed (dropped) here.
    pub fn finish(self, amplitudes: Option<&[f64; 4]>) -> Folded {
        let own = self.amplitudes;
        let n = self.n.max(1);
        Folded {
            diagnostics: DiagnosticSummary {
                min_tension_n: self.min_tension,
                first_slack_s: self.first_slack,
                max_abs_energy_residual_j: self.max_energy,
                final_energy_residual_j: self.last_energy,
                max_abs_drift_m: self.max_drift,
                slack_fraction: self.slack.map(|s| s as f64 / n as f64),
            },
            shown: self.keeper.finish(),
            amplitudes: own,
            error: self.difference.metrics(n, amplitudes.unwrap_or(&own)),
            states: self.kept,
            companion: self
                .companion
                .map(|(_, d, amplitudes)| d.metrics(n, &amplitudes)),
        }
    }
}

impl Samples for Fold<'_> {
    fn push(&mut self, s: &Sample) {
        let x = &s.state;
        self.n += 1;
        widen(&mut self.amplitudes, x);
        let mut error = [0.0; 4];
        let mut tension_error = None;
        if let Some(reference) = self.reference {
            let r = &reference[s.k];
            self.difference.add(x, r);
            error = std::array::from_fn(|q| x[q] - r[q]);
            if self.engine {
                tension_error = s
                    .tension
                    .map(|e| e - diagnostics::tension(self.params, s.t, r));
            }
        }
        if let Some(kept) = self.kept.as_mut() {
            kept.push(*x);
        }
        if let Some((c, d, amplitudes)) = self.companion.as_mut() {
            let y = c.harmonics.state(c.omega, s.t);
            d.add(x, &y);
            widen(amplitudes, &y);
        }
        if let Some(v) = s.tension {
            self.min_tension = Some(self.min_tension.map_or(v, |m| m.min(v)));
            if v < 0.0 && self.first_slack.is_none() {
                self.first_slack = Some(s.t);
            }
        }
        let max_abs = |slot: &mut Option<f64>, v: Option<f64>| {
            if let Some(v) = v {
                *slot = Some(slot.unwrap_or(0.0).max(v.abs()));
            }
        };
        max_abs(&mut self.max_energy, s.energy_residual);
        if s.energy_residual.is_some() {
            self.last_energy = s.energy_residual;
        }
        max_abs(&mut self.max_drift, s.drift);
        if let Some(b) = s.slack {
            *self.slack.get_or_insert(0) += usize::from(b);
        }
        self.keeper.push(Row {
            k: s.k,
            t: s.t,
            state: *x,
            error,
            tension: s.tension,
            energy_residual: s.energy_residual,
            drift: s.drift,
            tension_error,
        });
        if let Some(tee) = self.tee.as_mut() {
            tee.push(s);
        }
    }
}
