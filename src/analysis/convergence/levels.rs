//! Running a study's levels without holding them: the folds that measure one level as it is
//! made (its angle error against the reference, its angle difference from a stored neighbour,
//! and for the finest level the Richardson extrapolation against the stored coarse level at
//! every candidate order), the levels' compact storage, and the spill of the finest level to a
//! scratch file, read back once the extrapolation's order is known.

use std::io::{BufWriter, Read as _, Seek as _, Write as _};

use super::super::metrics::Accumulated;
use crate::model::State;
use crate::solvers::{Sample, Samples};
use crate::spec::TimeGrid;

/// The extrapolation orders a study can use.
pub(super) const ORDERS: std::ops::RangeInclusive<u32> = 1..=8;

/// max(m, |x - y|) over theta and phi, rad.
fn angle_gap(m: f64, x: &State, y: &[f64]) -> f64 {
    m.max((x[0] - y[0]).abs()).max((x[1] - y[1]).abs())
}

/// max over the samples of |x - against| in theta and phi, rad, folded.
pub(super) struct AngleGap<'a> {
    pub against: &'a [State],
    pub gap: f64,
}

impl Samples for AngleGap<'_> {
    fn push(&mut self, s: &Sample) {
        self.gap = angle_gap(self.gap, &s.state, &self.against[s.k]);
    }
}

/// A stored level, kept only for its comparison with the next one run: whole states for the
/// coarse level of the extrapolation, theta and phi for the others.
pub(super) enum Stored {
    Full(Vec<State>),
    Angles(Vec<[f64; 2]>),
}

impl Stored {
    fn angles(&self, k: usize) -> [f64; 2] {
        match self {
            Stored::Full(v) => [v[k][0], v[k][1]],
            Stored::Angles(v) => v[k],
        }
    }
}

/// x_f + (x_f - x_c) / (2^p - 1).
fn extrapolate(coarse: &State, fine: &State, order: u32) -> State {
    let factor = 1.0 / (2f64.powi(order as i32) - 1.0);
    std::array::from_fn(|q| fine[q] + (fine[q] - coarse[q]) * factor)
}

/// The fold of one level (a [`Samples`] sink); what it does besides measuring its error is set
/// by the builder methods.
pub(super) struct LevelFold<'a> {
    reference: &'a [State],
    neighbour: Option<&'a Stored>,
    store: Option<Stored>,
    /// max theta/phi error against the reference, rad.
    pub error: f64,
    /// max theta/phi difference from the neighbour, rad.
    pub difference: f64,
    candidates: Option<(&'a [State], [Accumulated; 8])>,
    spill: Option<BufWriter<&'a std::fs::File>>,
    spill_error: Option<std::io::Error>,
    tee: Option<&'a mut (dyn Samples + Send)>,
}

impl<'a> LevelFold<'a> {
    pub fn new(reference: &'a [State]) -> LevelFold<'a> {
        LevelFold {
            reference,
            neighbour: None,
            store: None,
            error: 0.0,
            difference: 0.0,
            candidates: None,
            spill: None,
            spill_error: None,
            tee: None,
        }
    }

    /// Also measures the difference from `neighbour`.
    pub fn against(mut self, neighbour: &'a Stored) -> Self {
        self.neighbour = Some(neighbour);
        self
    }

    /// Keeps the level's states whole (`full`) or its angles, `n` samples.
    pub fn storing(mut self, full: bool, n: usize) -> Self {
        self.store = Some(if full {
            Stored::Full(Vec::with_capacity(n))
        } else {
            Stored::Angles(Vec::with_capacity(n))
        });
        self
    }

    /// Also passes every sample on to `tee`.
    pub fn tee(mut self, tee: &'a mut (dyn Samples + Send)) -> Self {
        self.tee = Some(tee);
        self
    }

    /// Also extrapolates against `coarse` at every order of [`ORDERS`], and spills the level to
    /// `scratch` when there is one.
    pub fn extrapolating(
        mut self,
        coarse: &'a [State],
        scratch: Option<&'a std::fs::File>,
    ) -> Self {
        self.candidates = Some((coarse, [Accumulated::default(); 8]));
        self.spill = scratch.map(BufWriter::new);
        self
    }

    /// What it stored.
    pub fn stored(&mut self) -> Option<Stored> {
        self.store.take()
    }

    /// The extrapolation's accumulated errors, by order, and the spill's first error.
    pub fn finish_extrapolation(&mut self) -> ([Accumulated; 8], Option<std::io::Error>) {
        let spilled = match self.spill.take().map(|w| w.into_inner()) {
            Some(Err(e)) => Some(e.into_error()),
            _ => self.spill_error.take(),
        };
        let candidates = self.candidates.take().map(|c| c.1).unwrap_or_default();
        (candidates, spilled)
    }
}

impl Samples for LevelFold<'_> {
    fn push(&mut self, s: &Sample) {
        let (k, x) = (s.k, &s.state);
        self.error = angle_gap(self.error, x, &self.reference[k]);
        if let Some(n) = self.neighbour {
            self.difference = angle_gap(self.difference, x, &n.angles(k));
        }
        match self.store.as_mut() {
            Some(Stored::Full(v)) => v.push(*x),
            Some(Stored::Angles(v)) => v.push([x[0], x[1]]),
            None => {}
        }
        if let Some((coarse, candidates)) = self.candidates.as_mut() {
            for (p, c) in ORDERS.zip(candidates.iter_mut()) {
                c.add(&extrapolate(&coarse[k], x, p), &self.reference[k]);
            }
        }
        if let Some(w) = self.spill.as_mut()
            && self.spill_error.is_none()
        {
            let mut bytes = [0u8; 32];
            for (b, v) in bytes.chunks_exact_mut(8).zip(x) {
                b.copy_from_slice(&v.to_le_bytes());
            }
            if let Err(e) = w.write_all(&bytes) {
                self.spill_error = Some(e);
            }
        }
        if let Some(tee) = self.tee.as_mut() {
            tee.push(s);
        }
    }
}

/// Reads the finest level back from `scratch` and writes the extrapolation at `order` against
/// `coarse` into `sink`.
pub(super) fn replay(
    mut scratch: &std::fs::File,
    coarse: &[State],
    order: u32,
    grid: TimeGrid,
    sink: &mut dyn Samples,
) -> std::io::Result<()> {
    scratch.seek(std::io::SeekFrom::Start(0))?;
    let mut r = std::io::BufReader::new(scratch);
    let mut buf = [0u8; 32];
    for (k, c) in coarse.iter().enumerate() {
        r.read_exact(&mut buf)?;
        let fine: State = std::array::from_fn(|q| {
            f64::from_le_bytes(buf[8 * q..8 * q + 8].try_into().expect("8 bytes"))
        });
        sink.push(&Sample::bare(k, grid.time(k), extrapolate(c, &fine, order)));
    }
    Ok(())
}
