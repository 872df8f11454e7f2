//! A sweep's figures, written as SVG by hand (cells, contours and outlines are plain SVG
//! elements, so nothing is resampled or smoothed):
//!
//! - one axis: `errors.svg`, the error of every solver against the axis on log-log scales
//!   (a linear axis stays linear), each line labelled with its fitted slope; points that were
//!   refused or failed are drawn as open circles and crosses in a strip under the plot, never
//!   as an error value;
//! - two or three axes: `map-<solver>.svg` per solver, a heatmap of log10 of the error over the
//!   first two axes (one panel per value of the third), on one colour scale shared by every
//!   map of the sweep, with contours at [`THRESHOLDS`] drawn by marching squares between cell
//!   centres, the eq. (25) domain outlined along cell edges, and refused and failed cells
//!   hatched.

use std::fmt::Write as _;

use crate::render::{style, xml};
use crate::spec::{Metric, SolverId};
use crate::sweep::summary::{self, Summary, THRESHOLDS};
use crate::sweep::{Axis, Row, Status, Sweep};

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
pub fn colour_range(sweep: &Sweep, rows: &[Row]) -> (f64, f64) {
    let logs: Vec<f64> = rows
        .iter()
        .filter(|r| r.solver != SolverId::Reference)
        .filter_map(|r| summary::value(r, sweep.metric))
        .filter(|v| *v > 0.0 && v.is_finite())
        .map(f64::log10)
        .collect();
    let hi = logs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let lo = logs.iter().copied().fold(f64::INFINITY, f64::min);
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

/// The heatmaps of `solver`, one panel per value of the third axis (if any).
pub fn map(sweep: &Sweep, rows: &[Row], solver: SolverId, range: (f64, f64)) -> String {
    let (ax, ay) = (&sweep.axes[0], &sweep.axes[1]);
    let (cx, cy) = (Cells::of(ax), Cells::of(ay));
    let panels: Vec<Option<usize>> = match sweep.axes.get(2) {
        Some(a) => Cells::of(a).order.into_iter().map(Some).collect(),
        None => vec![None],
    };
    let cols = panels.len().min(3);
    let nrows = panels.len().div_ceil(cols);
    let bar_x = MARGIN_L + cols as f64 * (PANEL_W + GAP) - GAP + 28.0;
    let width = (bar_x + BAR_W).max(800.0);
    let height = MARGIN_T + nrows as f64 * (PANEL_H + MARGIN_B + 24.0) + LEGEND_H;
    let mut s = svg_start(
        width,
        height,
        &format!("{solver}: {}", metric_label(sweep.metric)),
    );
    text(
        &mut s,
        MARGIN_L,
        40.0,
        "start",
        " fill=\"#444\"",
        &format!(
            "sweep {}; colour: log10 of the error, one scale for every map of this sweep",
            sweep.name
        ),
    );
    // Cell lookup: (x index, y index, panel index) -> row of this solver.
    let by_point = |id: SolverId| -> std::collections::HashMap<usize, &Row> {
        rows.iter()
            .filter(|r| r.solver == id)
            .map(|r| (r.point, r))
            .collect()
    };
    let (mine, reference) = (by_point(solver), by_point(SolverId::Reference));
    for (p, third) in panels.iter().enumerate() {
        let x0 = MARGIN_L + (p % cols) as f64 * (PANEL_W + GAP);
        let y0 = MARGIN_T + (p / cols) as f64 * (PANEL_H + MARGIN_B + 24.0) + 18.0;
        let px = |v: f64| x0 + (v - cx.lo()) / (cx.hi() - cx.lo()) * PANEL_W;
        let py = |v: f64| y0 + PANEL_H - (v - cy.lo()) / (cy.hi() - cy.lo()) * PANEL_H;
        if let (Some(k), Some(a3)) = (third, sweep.axes.get(2)) {
            text(
                &mut s,
                x0 + PANEL_W / 2.0,
                y0 - 6.0,
                "middle",
                " font-weight=\"bold\"",
                &format!("{} = {}", a3.name, tick_label(a3.coords[*k])),
            );
        }
        fn at<'r>(
            sweep: &Sweep,
            idx: [usize; 2],
            third: Option<usize>,
            list: &std::collections::HashMap<usize, &'r Row>,
        ) -> Option<&'r Row> {
            let mut idx = idx.to_vec();
            idx.extend(third);
            list.get(&sweep.point_of(&idx)).copied()
        }
        let nx = cx.centres.len();
        let ny = cy.centres.len();
        let mut grid: Vec<Vec<Option<f64>>> = vec![vec![None; ny]; nx];
        let mut domain = vec![vec![false; ny]; nx];
        // Crisp edges: antialiased abutting cells leave hairline seams of the background.
        s.push_str("<g shape-rendering=\"crispEdges\">\n");
        for i in 0..nx {
            for j in 0..ny {
                let (xa, xb) = (px(cx.edges[i]), px(cx.edges[i + 1]));
                let (ya, yb) = (py(cy.edges[j + 1]), py(cy.edges[j]));
                let cell = [cx.order[i], cy.order[j]];
                let fill = match at(sweep, cell, *third, &mine) {
                    Some(r) => match (r.status, summary::value(r, sweep.metric)) {
                        (Status::Ok, Some(v)) if v > 0.0 && v.is_finite() => {
                            let l = v.log10();
                            grid[i][j] = Some(l);
                            viridis((l - range.0) / (range.1 - range.0))
                        }
                        (Status::Ok, Some(0.0)) => {
                            grid[i][j] = Some(range.0);
                            viridis(0.0)
                        }
                        (Status::Refused, _) => "url(#refused)".into(),
                        _ => "url(#failed)".into(),
                    },
                    None => "url(#failed)".into(),
                };
                if let Some(r) = at(sweep, cell, *third, &reference) {
                    domain[i][j] = summary::in_domain(&r.groups);
                }
                let _ = writeln!(
                    s,
                    "<rect x=\"{:.2}\" y=\"{:.2}\" width=\"{:.2}\" height=\"{:.2}\" fill=\"{fill}\"/>",
                    xa,
                    ya,
                    xb - xa,
                    yb - ya
                );
            }
        }
        s.push_str("</g>\n");
        // Contours between cell centres (marching squares, saddles split by the centre mean).
        for (t, dash) in THRESHOLDS.iter().zip(["", " stroke-dasharray=\"7 4\""]) {
            let level = t.log10();
            let mut d = String::new();
            for i in 0..nx.saturating_sub(1) {
                for j in 0..ny.saturating_sub(1) {
                    let corners = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)];
                    let vals: Option<Vec<f64>> = corners.iter().map(|&(a, b)| grid[a][b]).collect();
                    let Some(v) = vals else { continue };
                    let pos: Vec<(f64, f64)> = corners
                        .iter()
                        .map(|&(a, b)| (cx.centres[a], cy.centres[b]))
                        .collect();
                    for (a, b) in march(&v, &pos, level) {
                        let _ = write!(
                            d,
                            "M{:.2} {:.2}L{:.2} {:.2}",
                            px(a.0),
                            py(a.1),
                            px(b.0),
                            py(b.1)
                        );
                    }
                }
            }
            if !d.is_empty() {
                let _ = writeln!(
                    s,
                    "<path d=\"{d}\" fill=\"none\" stroke=\"white\" stroke-width=\"4.5\" stroke-linecap=\"round\"/>\n<path d=\"{d}\" fill=\"none\" stroke=\"black\" stroke-width=\"2\"{dash} stroke-linecap=\"round\"/>"
                );
            }
        }
        // The domain's outline: every cell edge between a domain cell and a non-domain cell
        // or the map's border.
        let mut d = String::new();
        for i in 0..nx {
            for j in 0..ny {
                if !domain[i][j] {
                    continue;
                }
                let (xa, xb) = (px(cx.edges[i]), px(cx.edges[i + 1]));
                let (ya, yb) = (py(cy.edges[j + 1]), py(cy.edges[j]));
                if i == 0 || !domain[i - 1][j] {
                    let _ = write!(d, "M{xa:.2} {ya:.2}V{yb:.2}");
                }
                if i + 1 == nx || !domain[i + 1][j] {
                    let _ = write!(d, "M{xb:.2} {ya:.2}V{yb:.2}");
                }
                if j == 0 || !domain[i][j - 1] {
                    let _ = write!(d, "M{xa:.2} {yb:.2}H{xb:.2}");
                }
                if j + 1 == ny || !domain[i][j + 1] {
                    let _ = write!(d, "M{xa:.2} {ya:.2}H{xb:.2}");
                }
            }
        }
        if !d.is_empty() {
            let _ = writeln!(
                s,
                "<path d=\"{d}\" fill=\"none\" stroke=\"#e7298a\" stroke-width=\"3\" stroke-dasharray=\"2 3\"/>"
            );
        }
        let _ = writeln!(
            s,
            "<rect x=\"{x0:.2}\" y=\"{y0:.2}\" width=\"{PANEL_W}\" height=\"{PANEL_H}\" fill=\"none\" stroke=\"#333\"/>"
        );
        for (v, label) in ticks(ax, &cx) {
            let x = px(v);
            let _ = writeln!(
                s,
                "<line x1=\"{x:.2}\" y1=\"{:.2}\" x2=\"{x:.2}\" y2=\"{:.2}\" stroke=\"#333\"/>",
                y0 + PANEL_H,
                y0 + PANEL_H + 5.0
            );
            text(&mut s, x, y0 + PANEL_H + 18.0, "middle", "", &label);
        }
        for (v, label) in ticks(ay, &cy) {
            let y = py(v);
            let _ = writeln!(
                s,
                "<line x1=\"{:.2}\" y1=\"{y:.2}\" x2=\"{x0:.2}\" y2=\"{y:.2}\" stroke=\"#333\"/>",
                x0 - 5.0
            );
            text(&mut s, x0 - 8.0, y + 4.0, "end", "", &label);
        }
        text(
            &mut s,
            x0 + PANEL_W / 2.0,
            y0 + PANEL_H + 38.0,
            "middle",
            "",
            &format!("{}{}", ax.name, if ax.log { " (log)" } else { "" }),
        );
        let ylabel = format!("{}{}", ay.name, if ay.log { " (log)" } else { "" });
        let (lx, ly) = (x0 - 54.0, y0 + PANEL_H / 2.0);
        let _ = writeln!(
            s,
            "<text x=\"{lx:.1}\" y=\"{ly:.1}\" text-anchor=\"middle\" transform=\"rotate(-90 {lx:.1} {ly:.1})\">{}</text>",
            xml(&ylabel)
        );
    }
    colour_bar(&mut s, bar_x, MARGIN_T + 18.0, PANEL_H, range, sweep.metric);
    let any_in_domain = rows
        .iter()
        .any(|r| r.solver == SolverId::Reference && summary::in_domain(&r.groups));
    legend(
        &mut s,
        MARGIN_L,
        height - LEGEND_H + 18.0,
        sweep.metric,
        any_in_domain,
    );
    s.push_str("</svg>\n");
    s
}

/// The segments where the bilinear surface over one square crosses `level`: `v` and `pos` are
/// the corners in order (i,j), (i+1,j), (i+1,j+1), (i,j+1).
fn march(v: &[f64], pos: &[(f64, f64)], level: f64) -> Vec<((f64, f64), (f64, f64))> {
    let cross = |a: usize, b: usize| {
        let t = (level - v[a]) / (v[b] - v[a]);
        (
            pos[a].0 + t * (pos[b].0 - pos[a].0),
            pos[a].1 + t * (pos[b].1 - pos[a].1),
        )
    };
    let above: Vec<bool> = v.iter().map(|&x| x > level).collect();
    // Edges 0..4: corner k to corner k+1; a crossing where the ends differ.
    let edges: Vec<(f64, f64)> = (0..4)
        .filter(|&k| above[k] != above[(k + 1) % 4])
        .map(|k| cross(k, (k + 1) % 4))
        .collect();
    match edges.len() {
        2 => vec![(edges[0], edges[1])],
        4 => {
            // A saddle: join so that the centre (the mean) stays on its side.
            let centre_above = v.iter().sum::<f64>() / 4.0 > level;
            if centre_above == above[0] {
                vec![(edges[0], edges[3]), (edges[1], edges[2])]
            } else {
                vec![(edges[0], edges[1]), (edges[2], edges[3])]
            }
        }
        _ => Vec::new(),
    }
}

fn colour_bar(s: &mut String, x: f64, y: f64, h: f64, range: (f64, f64), metric: Metric) {
    let steps = 64;
    for k in 0..steps {
        let t0 = k as f64 / steps as f64;
        let yy = y + h - (k + 1) as f64 / steps as f64 * h;
        let _ = writeln!(
            s,
            "<rect x=\"{x:.1}\" y=\"{yy:.2}\" width=\"18\" height=\"{:.2}\" fill=\"{}\"/>",
            h / steps as f64 + 0.5,
            viridis(t0 + 0.5 / steps as f64)
        );
    }
    let _ = writeln!(
        s,
        "<rect x=\"{x:.1}\" y=\"{y:.1}\" width=\"18\" height=\"{h:.1}\" fill=\"none\" stroke=\"#333\"/>"
    );
    let span = range.1 - range.0;
    let every = (span / 8.0).ceil().max(1.0) as i32;
    let mut e = range.0 as i32;
    while f64::from(e) <= range.1 + 1e-9 {
        let yy = y + h - (f64::from(e) - range.0) / span * h;
        let _ = writeln!(
            s,
            "<line x1=\"{:.1}\" y1=\"{yy:.2}\" x2=\"{:.1}\" y2=\"{yy:.2}\" stroke=\"#333\"/>",
            x + 18.0,
            x + 23.0
        );
        text(s, x + 26.0, yy + 4.0, "start", "", &format!("1e{e}"));
        e += every;
    }
    for (t, dash) in THRESHOLDS.iter().zip(["", " stroke-dasharray=\"4 2\""]) {
        let l = t.log10();
        if l >= range.0 && l <= range.1 {
            let yy = y + h - (l - range.0) / span * h;
            let _ = writeln!(
                s,
                "<line x1=\"{x:.1}\" y1=\"{yy:.2}\" x2=\"{:.1}\" y2=\"{yy:.2}\" stroke=\"black\" stroke-width=\"2\"{dash}/>",
                x + 18.0
            );
        }
    }
    let (lx, ly) = (x + 70.0, y + h / 2.0);
    let _ = writeln!(
        s,
        "<text x=\"{lx:.1}\" y=\"{ly:.1}\" text-anchor=\"middle\" transform=\"rotate(90 {lx:.1} {ly:.1})\">{}</text>",
        xml(match metric {
            Metric::Relative => "relative error",
            Metric::MaxAbs => "max-abs error, rad",
            Metric::Rms => "RMS error, rad",
        })
    );
}

fn legend(s: &mut String, x: f64, y: f64, metric: Metric, any_in_domain: bool) {
    let line = |s: &mut String, y: f64, stroke: &str, extra: &str| {
        let _ = writeln!(
            s,
            "<line x1=\"{x:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"{stroke}\"{extra}/>",
            y - 4.0,
            x + 30.0,
            y - 4.0
        );
    };
    let swatch = |s: &mut String, y: f64, fill: &str| {
        let _ = writeln!(
            s,
            "<rect x=\"{x:.1}\" y=\"{:.1}\" width=\"30\" height=\"12\" fill=\"{fill}\" stroke=\"#333\"/>",
            y - 10.0
        );
    };
    let contours: Vec<String> = THRESHOLDS
        .iter()
        .map(|t| threshold_label(metric, *t))
        .collect();
    line(s, y, "black", " stroke-width=\"2\"");
    text(
        s,
        x + 36.0,
        y,
        "start",
        "",
        &format!("error = {} (contour)", contours[0]),
    );
    line(
        s,
        y + 18.0,
        "black",
        " stroke-width=\"2\" stroke-dasharray=\"7 4\"",
    );
    text(
        s,
        x + 36.0,
        y + 18.0,
        "start",
        "",
        &format!("error = {} (contour)", contours[1]),
    );
    line(
        s,
        y + 36.0,
        "#e7298a",
        " stroke-width=\"3\" stroke-dasharray=\"2 3\"",
    );
    text(
        s,
        x + 36.0,
        y + 36.0,
        "start",
        "",
        &format!(
            "the paper's eq. (25) domain: eps, omega_n^2 >= 10; gamma, Omega^2, delta, sigma <= 0.1{}",
            if any_in_domain {
                ""
            } else {
                " (no point of this sweep lies in it)"
            }
        ),
    );
    swatch(s, y + 54.0, "url(#refused)");
    text(
        s,
        x + 36.0,
        y + 54.0,
        "start",
        "",
        "refused: does not exist here (a vanishing series denominator, no periodic orbit)",
    );
    swatch(s, y + 72.0, "url(#failed)");
    text(
        s,
        x + 36.0,
        y + 72.0,
        "start",
        "",
        "failed: diverged or errored, or the string goes slack; never drawn as an error value",
    );
}

/// One axis: every solver's error against the axis.
pub fn curves(sweep: &Sweep, rows: &[Row], summary: &Summary) -> String {
    let axis = &sweep.axes[0];
    let cells = Cells::of(axis);
    let (lo, hi) = colour_range(sweep, rows);
    // Room on the left for the strip's solver names.
    let left = 150.0;
    let width = left + 620.0 + 300.0;
    let plot_w = 620.0;
    let plot_h = 380.0;
    let strip = 22.0 * sweep.solvers.len() as f64 + 12.0;
    let height = MARGIN_T + plot_h + strip + 70.0;
    let (x0, y0) = (left, MARGIN_T + 8.0);
    let px = |v: f64| x0 + (scale(axis, v) - cells.lo()) / (cells.hi() - cells.lo()) * plot_w;
    let py = |l: f64| y0 + plot_h - (l - lo) / (hi - lo) * plot_h;
    let mut s = svg_start(
        width,
        height,
        &format!("{}: {}", sweep.name, metric_label(sweep.metric)),
    );
    // Decade grid and labels.
    let mut e = lo as i32;
    while f64::from(e) <= hi + 1e-9 {
        let y = py(f64::from(e));
        let _ = writeln!(
            s,
            "<line x1=\"{x0:.1}\" y1=\"{y:.2}\" x2=\"{:.1}\" y2=\"{y:.2}\" stroke=\"#e3e3e3\"/>",
            x0 + plot_w
        );
        text(&mut s, x0 - 8.0, y + 4.0, "end", "", &format!("1e{e}"));
        e += ((hi - lo) / 8.0).ceil().max(1.0) as i32;
    }
    for t in THRESHOLDS {
        let l = t.log10();
        if (lo..=hi).contains(&l) {
            let y = py(l);
            let _ = writeln!(
                s,
                "<line x1=\"{x0:.1}\" y1=\"{y:.2}\" x2=\"{:.1}\" y2=\"{y:.2}\" stroke=\"#999\" stroke-dasharray=\"5 4\"/>",
                x0 + plot_w
            );
            text(
                &mut s,
                x0 + plot_w - 4.0,
                y - 4.0,
                "end",
                " fill=\"#666\"",
                &threshold_label(sweep.metric, t),
            );
        }
    }
    for (v, label) in ticks(axis, &cells) {
        let x = x0 + (v - cells.lo()) / (cells.hi() - cells.lo()) * plot_w;
        let _ = writeln!(
            s,
            "<line x1=\"{x:.2}\" y1=\"{:.1}\" x2=\"{x:.2}\" y2=\"{:.1}\" stroke=\"#333\"/>",
            y0 + plot_h + strip,
            y0 + plot_h + strip + 5.0
        );
        text(&mut s, x, y0 + plot_h + strip + 18.0, "middle", "", &label);
    }
    text(
        &mut s,
        x0 + plot_w / 2.0,
        y0 + plot_h + strip + 38.0,
        "middle",
        "",
        &format!("{}{}", axis.name, if axis.log { " (log)" } else { "" }),
    );
    let mut ly = y0 + 10.0;
    for (k, &id) in sweep.solvers.iter().enumerate() {
        let st = style::of(id);
        let colour = st.hex();
        let mine: Vec<&Row> = {
            let mut v: Vec<&Row> = rows.iter().filter(|r| r.solver == id).collect();
            v.sort_by(|a, b| a.coords[0].total_cmp(&b.coords[0]));
            v
        };
        let mut d = String::new();
        let mut pen = false;
        let mut marks = String::new();
        let strip_y = y0 + plot_h + 16.0 + 22.0 * k as f64;
        for r in &mine {
            let x = px(r.coords[0]);
            match summary::value(r, sweep.metric).filter(|v| *v > 0.0 && v.is_finite()) {
                Some(v) => {
                    let y = py(v.log10().max(lo));
                    let _ = write!(d, "{}{x:.2} {y:.2}", if pen { "L" } else { "M" });
                    pen = true;
                    let _ = writeln!(
                        marks,
                        "<circle cx=\"{x:.2}\" cy=\"{y:.2}\" r=\"3\" fill=\"{colour}\"/>"
                    );
                }
                None => {
                    pen = false;
                    if r.status == Status::Refused {
                        let _ = writeln!(
                            marks,
                            "<circle cx=\"{x:.2}\" cy=\"{strip_y:.2}\" r=\"4\" fill=\"none\" stroke=\"{colour}\" stroke-width=\"1.5\"/>"
                        );
                    } else {
                        let _ = writeln!(
                            marks,
                            "<path d=\"M{:.2} {:.2}l8 8m0 -8l-8 8\" stroke=\"{colour}\" stroke-width=\"1.5\"/>",
                            x - 4.0,
                            strip_y - 4.0
                        );
                    }
                }
            }
        }
        let dash = st
            .dash
            .map(|d| format!(" stroke-dasharray=\"{d}\""))
            .unwrap_or_default();
        if !d.is_empty() {
            let _ = writeln!(
                s,
                "<path d=\"{d}\" fill=\"none\" stroke=\"{colour}\" stroke-width=\"{}\"{dash}/>",
                st.width.min(3)
            );
        }
        s.push_str(&marks);
        text(
            &mut s,
            x0 - 8.0,
            strip_y + 4.0,
            "end",
            " fill=\"#444\"",
            id.as_str(),
        );
        let slope = summary
            .solvers
            .iter()
            .find(|x| x.solver == id)
            .and_then(|x| x.slopes.first())
            .and_then(|sl| sl.slope)
            .map(|v| format!(" (slope {v:.2})"))
            .unwrap_or_default();
        let lx = x0 + plot_w + 20.0;
        let _ = writeln!(
            s,
            "<line x1=\"{lx:.1}\" y1=\"{ly:.1}\" x2=\"{:.1}\" y2=\"{ly:.1}\" stroke=\"{colour}\" stroke-width=\"3\"{dash}/>",
            lx + 30.0
        );
        text(
            &mut s,
            lx + 36.0,
            ly + 4.0,
            "start",
            "",
            &format!("{id}{slope}"),
        );
        ly += 20.0;
    }
    let _ = writeln!(
        s,
        "<rect x=\"{x0:.1}\" y=\"{y0:.1}\" width=\"{plot_w}\" height=\"{plot_h}\" fill=\"none\" stroke=\"#333\"/>"
    );
    let _ = writeln!(
        s,
        "<line x1=\"{x0:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"#999\"/>",
        y0 + plot_h + 4.0,
        x0 + plot_w,
        y0 + plot_h + 4.0
    );
    let lx = x0 + plot_w + 20.0;
    text(
        &mut s,
        lx,
        ly + 20.0,
        "start",
        " fill=\"#444\"",
        "below the plot, per solver:",
    );
    text(
        &mut s,
        lx,
        ly + 38.0,
        "start",
        " fill=\"#444\"",
        "o refused (does not exist here)",
    );
    text(
        &mut s,
        lx,
        ly + 56.0,
        "start",
        " fill=\"#444\"",
        "x failed (diverged, errored, slack)",
    );
    s.push_str("</svg>\n");
    s
}
