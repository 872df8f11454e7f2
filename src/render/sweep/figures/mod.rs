//! A sweep's figures, written as SVG by hand (cells, contours and outlines are plain SVG
//! elements, so nothing is resampled or smoothed):
//!
//! - one axis: `errors.svg`, the error of every solver against the axis on log-log scales
//!   (a linear axis stays linear), each line labelled with its fitted slope; points that were
//!   refused or failed are drawn as open circles and crosses in a strip under the plot, never
//!   as an error value;
//! - two or three axes: `map-<solver>.svg` per solver, a heatmap of log10 of the error over the
//!   first two axes (one panel per value of the third), on one colour scale shared by every
//!   map of the sweep, with contours at
//!   [`THRESHOLDS`](crate::sweep::summary::THRESHOLDS) drawn by marching squares between
//!   cell centres, the eq. (25) domain outlined along cell edges, and refused and failed
//!   cells hatched. The heatmaps are in [`map`], the curves in [`curves`]; the colour scale,
//!   cell edges, ticks and SVG helpers they share are here.

mod curves;
mod map;

use std::fmt::Write as _;

use crate::render::xml;
use crate::spec::{Metric, SolverId};
use crate::sweep::Axis;
use crate::sweep::summary::Entry;

pub use curves::curves;
pub use map::map;

/// Viridis at eleven stops (matplotlib's), interpolated linearly: perceptually uniform and
/// readable in grey.
const VIRIDIS: [(u8, u8, u8); 11] = [
    (68, 1, 84),
    (72, 36, 117),
    (65, 68, 135),
    (53, 95, 141),
    (42, 120, 142),
    (33, 145, 140),
    (34, 168, 132),
    (68, 191, 112),
    (122, 209, 81),
    (189, 223, 38),
    (253, 231, 37),
];

fn viridis(t: f64) -> String {
    let t = t.clamp(0.0, 1.0) * (VIRIDIS.len() - 1) as f64;
    let i = (t.floor() as usize).min(VIRIDIS.len() - 2);
    let f = t - i as f64;
    let (a, b) = (VIRIDIS[i], VIRIDIS[i + 1]);
    let mix = |x: u8, y: u8| (f64::from(x) + f * (f64::from(y) - f64::from(x))).round() as u8;
    format!(
        "#{:02x}{:02x}{:02x}",
        mix(a.0, b.0),
        mix(a.1, b.1),
        mix(a.2, b.2)
    )
}

/// The unit a metric's values are in, for labels.
pub fn metric_label(metric: Metric) -> &'static str {
    match metric {
        Metric::Relative => "relative error (max-abs / amplitude), larger of theta and phi",
        Metric::MaxAbs => "max-abs error, rad, larger of theta and phi",
        Metric::Rms => "RMS error, rad, larger of theta and phi",
    }
}

/// How a threshold is named in a legend.
pub fn threshold_label(metric: Metric, t: f64) -> String {
    match metric {
        Metric::Relative => format!("{}%", t * 100.0),
        _ => format!("{t} rad"),
    }
}

/// A coordinate on an axis's scale.
fn scale(axis: &Axis, v: f64) -> f64 {
    if axis.log { v.log10() } else { v }
}

/// An axis's sampled values sorted, with the cell edges between them on its scale (midpoints,
/// half a gap beyond the ends).
struct Cells {
    /// For each sorted position, the index into the axis's values.
    order: Vec<usize>,
    /// Scaled centres, sorted.
    centres: Vec<f64>,
    /// Scaled edges, one more than the centres.
    edges: Vec<f64>,
}

impl Cells {
    fn of(axis: &Axis) -> Cells {
        let mut order: Vec<usize> = (0..axis.coords.len()).collect();
        order.sort_by(|&a, &b| axis.coords[a].total_cmp(&axis.coords[b]));
        let centres: Vec<f64> = order.iter().map(|&i| scale(axis, axis.coords[i])).collect();
        let n = centres.len();
        let mut edges = Vec::with_capacity(n + 1);
        if n == 1 {
            let w = if axis.log {
                0.5
            } else {
                centres[0].abs().max(1.0) * 0.5
            };
            edges.extend([centres[0] - w, centres[0] + w]);
        } else {
            edges.push(centres[0] - (centres[1] - centres[0]) / 2.0);
            for w in centres.windows(2) {
                edges.push((w[0] + w[1]) / 2.0);
            }
            edges.push(centres[n - 1] + (centres[n - 1] - centres[n - 2]) / 2.0);
        }
        Cells {
            order,
            centres,
            edges,
        }
    }

    fn lo(&self) -> f64 {
        self.edges[0]
    }

    fn hi(&self) -> f64 {
        *self.edges.last().expect("at least two edges")
    }
}

/// A number as a tick label.
fn tick_label(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if (1e-3..1e5).contains(&a) {
        // Three significant digits, trailing zeros dropped: 5, 16.6, 0.001, 2000.
        let decimals = (2 - a.log10().floor() as i32).max(0) as usize;
        let s = format!("{v:.decimals$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        let e = a.log10().floor() as i32;
        let m = v / 10f64.powi(e);
        if (m.abs() - 1.0).abs() < 1e-9 {
            format!("{}1e{e}", if v < 0.0 { "-" } else { "" })
        } else {
            let m = format!("{m:.2}");
            format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.'))
        }
    }
}

/// Ticks for an axis between scaled `lo` and `hi`: the sampled values when there are few,
/// else the decades (log) or the samples thinned to about eight (linear).
fn ticks(axis: &Axis, cells: &Cells) -> Vec<(f64, String)> {
    let sampled: Vec<f64> = cells.order.iter().map(|&i| axis.coords[i]).collect();
    if sampled.len() <= 8 {
        return sampled
            .iter()
            .map(|&v| (scale(axis, v), tick_label(v)))
            .collect();
    }
    if axis.log {
        let (lo, hi) = (cells.lo(), cells.hi());
        return (lo.ceil() as i32..=hi.floor() as i32)
            .map(|e| (f64::from(e), tick_label(10f64.powi(e))))
            .collect();
    }
    let stride = sampled.len().div_ceil(8);
    sampled
        .iter()
        .step_by(stride)
        .map(|&v| (scale(axis, v), tick_label(v)))
        .collect()
}

/// The shared colour range, in log10 of the metric: whole decades covering every ok value of
/// every solver, at most 14 decades below the largest (below that is round-off).
pub fn colour_range(rows: &[Entry]) -> (f64, f64) {
    let logs = rows
        .iter()
        .filter(|r| r.solver != SolverId::Reference)
        .filter_map(|r| r.value)
        .filter(|v| *v > 0.0 && v.is_finite())
        .map(f64::log10);
    let (lo, hi) = logs.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), l| {
        (lo.min(l), hi.max(l))
    });
    if !hi.is_finite() {
        return (-3.0, 0.0);
    }
    let hi = hi.ceil();
    let lo = lo.floor().max(hi - 14.0);
    if lo >= hi { (hi - 1.0, hi) } else { (lo, hi) }
}

const PANEL_W: f64 = 360.0;
const PANEL_H: f64 = 300.0;
const MARGIN_L: f64 = 70.0;
const MARGIN_T: f64 = 58.0;
const GAP: f64 = 84.0;
const MARGIN_B: f64 = 56.0;
const BAR_W: f64 = 130.0;
const LEGEND_H: f64 = 110.0;

/// An SVG of `w` x `h` px with the hatch patterns defined, a white background and `title`.
fn svg_start(w: f64, h: f64, title: &str) -> String {
    let mut s = String::new();
    svg_open(&mut s, w, h);
    text(
        &mut s,
        MARGIN_L,
        22.0,
        "start",
        " font-size=\"15\" font-weight=\"bold\"",
        title,
    );
    s
}

fn svg_open(s: &mut String, w: f64, h: f64) {
    let _ = writeln!(
        s,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" font-family=\"sans-serif\" font-size=\"12\">"
    );
    s.push_str(
        "<defs><pattern id=\"refused\" width=\"8\" height=\"8\" patternUnits=\"userSpaceOnUse\" patternTransform=\"rotate(45)\">\
         <rect width=\"8\" height=\"8\" fill=\"#e6e6e6\"/><line x1=\"0\" y1=\"0\" x2=\"0\" y2=\"8\" stroke=\"#8c8c8c\" stroke-width=\"3\"/></pattern>\
         <pattern id=\"failed\" width=\"8\" height=\"8\" patternUnits=\"userSpaceOnUse\">\
         <rect width=\"8\" height=\"8\" fill=\"#fbe3e3\"/><path d=\"M0 0L8 8M8 0L0 8\" stroke=\"#c0392b\" stroke-width=\"1.2\"/></pattern></defs>\n",
    );
    let _ = writeln!(s, "<rect width=\"{w}\" height=\"{h}\" fill=\"white\"/>");
}

fn text(s: &mut String, x: f64, y: f64, anchor: &str, extra: &str, t: &str) {
    let _ = writeln!(
        s,
        "<text x=\"{x:.1}\" y=\"{y:.1}\" text-anchor=\"{anchor}\"{extra}>{}</text>",
        xml(t)
    );
}
