//! Putting an imported trajectory onto solidpend's sample grid, and estimating what that
//! costs. When every grid time is one of the file's times the file's values are used as they
//! are ([`Method::Exact`]); otherwise the angles are interpolated by cubic Hermite with the
//! file's rates ([`Method::Hermite`]) or, without rates, by a not-a-knot cubic spline whose
//! derivative gives the rates ([`Method::Spline`]).
//!
//! The error estimate of each quantity compares the interpolant with the same interpolant
//! built on every second row of the file (plus the last), a Richardson step: an error that
//! falls as `h^p` is about `|fine - coarse| / (2^p - 1)`. The difference is taken at the grid
//! times and, away from the exact case, at six points across every file interval the run
//! spans, so it catches the coarse interpolant's largest error (at the fine rows midway between
//! coarse rows) whatever the grid's phase; the result is then an estimate of the largest error
//! anywhere in the run, which bounds the largest on the grid. Pointwise the ratio between the
//! two errors is not exactly `2^p` (the error's shape inside an interval and the spline's
//! slopes vary), so the Richardson quotient is multiplied by [`SAFETY`], the factor the
//! accuracy tests show to be enough on smooth data with margin.

use super::Method;
use super::spline::{Cubic, Cursor, not_a_knot_slopes};

/// The multiplier on the Richardson quotients. `every_estimate_bounds_the_actual_error`
/// measures actual / estimate over files every 0.1, 0.05 and 0.025 s of
/// sin(3t) + 0.2 cos(7t) and 0.8 sin(2t + 0.5) - 0.3 cos(5t), with and without rates, on grids
/// at several phases of the file's step. Once asymptotic (0.025 s) the bare quotient is close
/// to the actual error (ratios 0.5 to 0.52 with a factor 2); at 0.1 s, 9 rows per period of
/// cos 7t, the coarse interpolant (4.5 rows a period) is not yet asymptotic, the fine one's
/// error is a larger share of the difference, and the bare quotient reaches only 0.3 of the
/// actual error (spline derivative). 4 covers that with margin (largest ratio 0.83); the
/// estimate is not to be trusted on coarser files than that.
pub(super) const SAFETY: f64 = 4.0;

/// |fine - coarse| of an O(h^4) quantity (values of either interpolant, the spline of the rates)
/// times this estimates the fine one's error: 1/(2^4 - 1), with [`SAFETY`].
const VALUE_SCALE: f64 = SAFETY / 15.0;

/// The same for the spline's derivative, O(h^3): 1/(2^3 - 1), with [`SAFETY`].
const SLOPE_SCALE: f64 = SAFETY / 7.0;

/// Where, across each file interval, the difference is taken (as a fraction of the interval):
/// the knot, where the coarse interpolant's error peaks at its midpoints, the value error's
/// peak at 1/2 and the derivative error's near 0.21 and 0.79.
const PHASES: [f64; 6] = [0.0, 1.0 / 6.0, 1.0 / 3.0, 0.5, 2.0 / 3.0, 5.0 / 6.0];

/// The file's columns in s, rad and rad/s, times strictly increasing, at least 4 rows.
pub(super) struct Knots<'a> {
    pub t: &'a [f64],
    pub angles: [&'a [f64]; 2],
    pub rates: Option<[&'a [f64]; 2]>,
}

/// The trajectory on the grid and its estimated interpolation error.
pub(super) struct Resampled {
    pub method: Method,
    pub states: Vec<[f64; 4]>,
    pub estimate: [f64; 4],
    pub estimate_method: &'static str,
}

const EXACT_GIVEN: &str = "None needed: every grid time is a file time (to 1e-9 of the \
    duration) and the file's values and rates are used as they are.";
const EXACT_SPLINE: &str = "None for the angles (every grid time is a file time, to 1e-9 of \
    the duration, and the file's values are used); the rates are the not-a-knot spline's \
    slopes, their error estimated as 4/7 of the largest difference at the grid times between \
    the spline's derivative on every row and on every second row.";
const HERMITE: &str = "The angles' as the larger of their cubic Hermite's largest difference \
    from the not-a-knot spline of the angles and 4/15 of its largest difference from the \
    Hermite on every second row; the rates' as 4/15 of their spline's largest difference from \
    their spline on every second row; differences taken at the grid times and six points \
    across every file interval in the run.";
const SPLINE: &str = "The angles' as 4/15 and the rates' (the spline's derivative) as 4/7 of \
    the largest difference between the not-a-knot spline on every row and on every second \
    row, taken at the grid times and six points across every file interval in the run.";

/// `v` at every second index and at the last.
fn every_second(v: &[f64]) -> Vec<f64> {
    // Sized once: a push past a collected vector's exact length would double it.
    let mut out = Vec::with_capacity(v.len() / 2 + 2);
    out.extend(v.iter().step_by(2).copied());
    if (v.len() - 1) % 2 == 1 {
        out.push(v[v.len() - 1]);
    }
    out
}

/// The file row of each grid time, if every grid time is a file time within `tol`.
fn coinciding(t: &[f64], grid: &dyn Fn(usize) -> f64, n: usize, tol: f64) -> Option<Vec<usize>> {
    let mut j = 0;
    let mut rows = Vec::with_capacity(n);
    for k in 0..n {
        let g = grid(k);
        while j + 1 < t.len() && t[j] < g - tol {
            j += 1;
        }
        if (t[j] - g).abs() > tol {
            return None;
        }
        rows.push(j);
    }
    Some(rows)
}

/// The largest |a - b| of the values and of the slopes at the grid times and, when `dense`,
/// at [`PHASES`] across every interval of `a` within the grid's span.
fn max_diff(a: &Cubic, b: &Cubic, grid: &dyn Fn(usize) -> f64, n: usize, dense: bool) -> [f64; 2] {
    let (mut ca, mut cb) = (Cursor::new(), Cursor::new());
    let mut worst = [0.0f64; 2];
    let mut at = |t: f64| {
        let (va, sa) = a.eval(ca.locate(a.x, t), t);
        let (vb, sb) = b.eval(cb.locate(b.x, t), t);
        worst[0] = worst[0].max((va - vb).abs());
        worst[1] = worst[1].max((sa - sb).abs());
    };
    for k in 0..n {
        crate::interrupt::check();
        at(grid(k));
    }
    if dense && n > 0 {
        let (lo, hi) = (grid(0), grid(n - 1));
        let first = a.x.partition_point(|&x| x <= lo).saturating_sub(1);
        for i in first..a.x.len() - 1 {
            if a.x[i] > hi {
                break;
            }
            crate::interrupt::check();
            let h = a.x[i + 1] - a.x[i];
            for s in PHASES {
                let t = a.x[i] + s * h;
                if (lo..=hi).contains(&t) {
                    at(t);
                }
            }
        }
    }
    worst
}

/// Evaluates `c` at every grid time: (value, slope) into `put`.
fn on_grid(
    c: &Cubic,
    grid: &dyn Fn(usize) -> f64,
    n: usize,
    mut put: impl FnMut(usize, (f64, f64)),
) {
    let mut cur = Cursor::new();
    for k in 0..n {
        crate::interrupt::check();
        let t = grid(k);
        put(k, c.eval(cur.locate(c.x, t), t));
    }
}

/// The trajectory on the `n` grid times `grid(k)` (increasing), exact where they coincide with
/// the file's times within `tol` s.
pub(super) fn resample(
    knots: &Knots,
    grid: &dyn Fn(usize) -> f64,
    n: usize,
    tol: f64,
) -> Resampled {
    let t = knots.t;
    let mut estimate = [0.0; 4];
    let tc = every_second(t);
    if let Some(rows) = coinciding(t, grid, n, tol) {
        let mut states = vec![[0.0; 4]; n];
        for (q, y) in knots.angles.iter().enumerate() {
            let m;
            let rates = match knots.rates {
                Some(r) => r[q],
                None => {
                    m = not_a_knot_slopes(t, y);
                    let yc = every_second(y);
                    let mc = not_a_knot_slopes(&tc, &yc);
                    let fine = Cubic { x: t, y, m: &m };
                    let coarse = Cubic {
                        x: &tc,
                        y: &yc,
                        m: &mc,
                    };
                    estimate[q + 2] = max_diff(&fine, &coarse, grid, n, false)[1] * SLOPE_SCALE;
                    &m
                }
            };
            for (s, &j) in states.iter_mut().zip(&rows) {
                s[q] = y[j];
                s[q + 2] = rates[j];
            }
        }
        let estimate_method = if knots.rates.is_some() {
            EXACT_GIVEN
        } else {
            EXACT_SPLINE
        };
        return Resampled {
            method: Method::Exact,
            states,
            estimate,
            estimate_method,
        };
    }
    // Two passes, so that the output states and the estimates' coarse copies are never held at
    // once: first every estimate (the fine and the coarse interpolants of one quantity at a
    // time, beside the columns), then the states (each quantity's fine interpolant again,
    // beside the columns and the states). The slopes are solved twice; the 10^6-row budget
    // (benches/import_memory.rs) is what it buys.
    for (q, y) in knots.angles.iter().enumerate() {
        let m = not_a_knot_slopes(t, y);
        let spline = Cubic { x: t, y, m: &m };
        match knots.rates {
            None => {
                let yc = every_second(y);
                let mc = not_a_knot_slopes(&tc, &yc);
                let coarse = Cubic {
                    x: &tc,
                    y: &yc,
                    m: &mc,
                };
                let [dv, ds] = max_diff(&spline, &coarse, grid, n, true);
                estimate[q] = dv * VALUE_SCALE;
                estimate[q + 2] = ds * SLOPE_SCALE;
            }
            Some(r) => {
                let r = r[q];
                let hermite = Cubic { x: t, y, m: r };
                let against_spline = max_diff(&hermite, &spline, grid, n, true)[0];
                drop(m);
                let halved = {
                    let (yc, rc) = (every_second(y), every_second(r));
                    let coarse = Cubic {
                        x: &tc,
                        y: &yc,
                        m: &rc,
                    };
                    max_diff(&hermite, &coarse, grid, n, true)[0] * VALUE_SCALE
                };
                estimate[q] = against_spline.max(halved);
                // The rates: their own not-a-knot spline.
                let mr = not_a_knot_slopes(t, r);
                let rate = Cubic { x: t, y: r, m: &mr };
                let rc = every_second(r);
                let mrc = not_a_knot_slopes(&tc, &rc);
                let rate_coarse = Cubic {
                    x: &tc,
                    y: &rc,
                    m: &mrc,
                };
                estimate[q + 2] = max_diff(&rate, &rate_coarse, grid, n, true)[0] * VALUE_SCALE;
            }
        }
    }
    drop(tc);
    let mut states = vec![[0.0; 4]; n];
    for (q, y) in knots.angles.iter().enumerate() {
        match knots.rates {
            None => {
                let m = not_a_knot_slopes(t, y);
                let spline = Cubic { x: t, y, m: &m };
                on_grid(&spline, grid, n, |k, (v, s)| {
                    states[k][q] = v;
                    states[k][q + 2] = s;
                });
            }
            Some(r) => {
                let r = r[q];
                let hermite = Cubic { x: t, y, m: r };
                on_grid(&hermite, grid, n, |k, (v, _)| states[k][q] = v);
                let mr = not_a_knot_slopes(t, r);
                let rate = Cubic { x: t, y: r, m: &mr };
                on_grid(&rate, grid, n, |k, (v, _)| states[k][q + 2] = v);
            }
        }
    }
    let (method, estimate_method) = match knots.rates {
        Some(_) => (Method::Hermite, HERMITE),
        None => (Method::Spline, SPLINE),
    };
    Resampled {
        method,
        states,
        estimate,
        estimate_method,
    }
}
