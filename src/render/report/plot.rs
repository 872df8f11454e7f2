//! Line charts as SVG through plotters (SVG backend only, no system fonts: text is written as
//! SVG `<text>` and laid out with plotters' built-in estimate).
//!
//! - Every curve carries its [`Style`]; curves are drawn in increasing layer, so the thin
//!   reference lies on top of whatever coincides with it.
//! - One legend per figure, in a strip beside the panels, never over the data.
//! - A log panel plots |value| on decades: ticks at whole powers of ten, labelled `1e-k`;
//!   exact zeros (a difference at t = 0) are left out rather than drawn at a floor.
//! - Linear ticks are plain decimals with as many digits as the tick spacing needs.
//! - Curves are decimated to at most [`MAX_POINTS`] points keeping each bucket's extremes, so
//!   no peak a reader could see is lost.
//! - A dashed curve is one `<polyline>` with `stroke-dasharray`: plotters has no dash
//!   attribute (its dashed series writes a polyline per dash), so every curve is drawn solid
//!   and [`svg`] then marks the strokes of the dashed colours. That is exact because every
//!   style's colour is unique, and the legend samples come out dashed too.

use plotters::prelude::*;

use crate::render::style::Style;

/// One curve.
pub struct Curve {
    pub name: String,
    pub points: Vec<(f64, f64)>,
    pub style: Style,
}

/// One chart.
pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub curves: Vec<Curve>,
    /// Plot |y| on decades.
    pub log_y: bool,
    /// Plot x on decades (x > 0).
    pub log_x: bool,
    /// A horizontal reference line (for example T = 0), in data units.
    pub hline: Option<f64>,
    /// Keep one unit on x the same length as one on y (drawings).
    pub equal_aspect: bool,
    /// Fixed axis ranges (x0, x1, y0, y1) instead of the data's; curves are clipped to them.
    pub range: Option<(f64, f64, f64, f64)>,
    /// Text placed at data coordinates (on a log axis: at the value, not its logarithm).
    pub labels: Vec<(String, (f64, f64))>,
    /// Draw a marker at every point (a study's levels) of every curve but the guides (curves
    /// named `slope ...`).
    pub markers: bool,
}

impl Panel {
    pub fn new(title: &str, x_label: &str, y_label: &str, curves: Vec<Curve>) -> Panel {
        Panel {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            curves,
            log_y: false,
            log_x: false,
            hline: None,
            equal_aspect: false,
            range: None,
            labels: Vec::new(),
            markers: false,
        }
    }
}

/// The pieces of the polyline `points` inside the box (x0, x1, y0, y1), each segment clipped
/// where it crosses the box (Liang-Barsky).
pub fn clip(points: &[(f64, f64)], (x0, x1, y0, y1): (f64, f64, f64, f64)) -> Vec<Vec<(f64, f64)>> {
    let mut pieces: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut current: Vec<(f64, f64)> = Vec::new();
    for w in points.windows(2) {
        let ((ax, ay), (bx, by)) = (w[0], w[1]);
        let (dx, dy) = (bx - ax, by - ay);
        let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
        let mut inside = true;
        for (p, q) in [(-dx, ax - x0), (dx, x1 - ax), (-dy, ay - y0), (dy, y1 - ay)] {
            if p == 0.0 {
                if q < 0.0 {
                    inside = false;
                }
            } else {
                let r = q / p;
                if p < 0.0 {
                    t0 = t0.max(r);
                } else {
                    t1 = t1.min(r);
                }
            }
        }
        if !inside || t0 > t1 {
            if current.len() > 1 {
                pieces.push(std::mem::take(&mut current));
            }
            current.clear();
            continue;
        }
        let (s, e) = ((ax + t0 * dx, ay + t0 * dy), (ax + t1 * dx, ay + t1 * dy));
        if current.last() != Some(&s) {
            if current.len() > 1 {
                pieces.push(std::mem::take(&mut current));
            }
            current = vec![s];
        }
        current.push(e);
        if t1 < 1.0 {
            pieces.push(std::mem::take(&mut current));
        }
    }
    if current.len() > 1 {
        pieces.push(current);
    }
    pieces
}

/// Curves are decimated to at most this many points, the extremes of each bucket kept: a
/// panel is about 500 px wide, so 2 points per px-pair leave every visible peak in place.
pub const MAX_POINTS: usize = 500;

/// A log panel spans at most this many decades below its largest value: below that, a
/// difference is round-off of the quantity, not information.
const MAX_DECADES: f64 = 14.0;

/// Width of the legend strip beside the panels, px.
const LEGEND_WIDTH: u32 = 190;

/// The panels laid out `cols` per row in one SVG of `size` pixels (the legend strip
/// included).
pub fn svg(panels: &[Panel], cols: usize, size: (u32, u32)) -> String {
    let mut out = solid_svg(panels, cols, size);
    let mut seen: Vec<Style> = Vec::new();
    for c in panels.iter().flat_map(|p| &p.curves) {
        if let Some(dash) = c.style.dash
            && !seen.contains(&c.style)
        {
            seen.push(c.style);
            let stroke = format!("stroke=\"{}\"", c.style.hex());
            out = out.replace(
                &format!("{stroke} stroke-width="),
                &format!("{stroke} stroke-dasharray=\"{dash}\" stroke-width="),
            );
        }
    }
    out
}

/// Keeps at most [`MAX_POINTS`] of `points`: per bucket of consecutive points, the one with
/// the smallest and the one with the largest y, in their order, plus the last point.
pub fn decimate(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    if points.len() <= MAX_POINTS {
        return points.to_vec();
    }
    let bucket = points.len().div_ceil(MAX_POINTS / 2);
    let mut out = Vec::with_capacity(MAX_POINTS + 1);
    for chunk in points.chunks(bucket) {
        let (mut lo, mut hi) = (0, 0);
        for (i, p) in chunk.iter().enumerate() {
            if p.1 < chunk[lo].1 {
                lo = i;
            }
            if p.1 > chunk[hi].1 {
                hi = i;
            }
        }
        let (a, b) = (lo.min(hi), lo.max(hi));
        out.push(chunk[a]);
        if b != a {
            out.push(chunk[b]);
        }
    }
    if out.last() != points.last() {
        out.push(*points.last().expect("non-empty"));
    }
    out
}

/// A tick label for a linear axis whose ticks are about `step` apart and whose largest
/// |value| is `scale`: plain decimals with the digits the step needs, or, on an axis of very
/// large or small values, mantissa and exponent; one format for the whole axis.
fn tick(v: f64, step: f64, scale: f64) -> String {
    if v.abs() < 1e-9 * step.abs() {
        return "0".into();
    }
    if !(1e-3..1e5).contains(&scale) {
        let digits = ((scale / step.abs()).log10().ceil().max(1.0) as usize).min(4);
        return format!("{v:.digits$e}");
    }
    let decimals = (-(step.abs().log10().floor()) as i32).max(0) as usize;
    format!("{v:.decimals$}")
}

fn solid_svg(panels: &[Panel], cols: usize, size: (u32, u32)) -> String {
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, size).into_drawing_area();
        root.fill(&WHITE).expect("drawing to a string");
        let (plots, legend) = root.split_horizontally(size.0 - LEGEND_WIDTH);
        let rows = panels.len().div_ceil(cols);
        let areas = plots.split_evenly((rows, cols));
        for (panel, area) in panels.iter().zip(areas) {
            draw(panel, &area);
        }
        draw_legend(panels, &legend);
        root.present().expect("drawing to a string");
    }
    out
}

/// One entry per distinct curve name, in the order the panels first list them.
fn draw_legend<DB: DrawingBackend>(
    panels: &[Panel],
    area: &DrawingArea<DB, plotters::coord::Shift>,
) {
    let mut entries: Vec<(&str, Style)> = Vec::new();
    for c in panels.iter().flat_map(|p| &p.curves) {
        if !entries.iter().any(|(n, _)| *n == c.name) {
            entries.push((&c.name, c.style));
        }
    }
    for (i, (name, style)) in entries.iter().enumerate() {
        let y = 40 + 20 * i as i32;
        let colour = RGBColor(style.rgb.0, style.rgb.1, style.rgb.2);
        area.draw(&PathElement::new(
            [(8, y), (44, y)],
            colour.stroke_width(style.width.max(2)),
        ))
        .expect("drawing to a string");
        area.draw(&Text::new(
            name.to_string(),
            (52, y - 6),
            ("sans-serif", 13).into_font().color(&BLACK),
        ))
        .expect("drawing to a string");
    }
}

fn draw<DB: DrawingBackend>(panel: &Panel, area: &DrawingArea<DB, plotters::coord::Shift>) {
    let transform = |v: f64, log: bool| if log { v.abs().log10() } else { v };
    let keep = |v: f64, log: bool| !log || v != 0.0;
    let mut order: Vec<&Curve> = panel.curves.iter().collect();
    order.sort_by_key(|c| c.style.layer);
    let pts: Vec<Vec<(f64, f64)>> = order
        .iter()
        .map(|c| {
            let shown: Vec<(f64, f64)> = c
                .points
                .iter()
                .filter(|&&(x, y)| keep(x, panel.log_x) && keep(y, panel.log_y))
                .map(|&(x, y)| (transform(x, panel.log_x), transform(y, panel.log_y)))
                .filter(|(x, y)| x.is_finite() && y.is_finite())
                .collect();
            decimate(&shown)
        })
        .collect();
    let all = pts.iter().flatten();
    let (mut x0, mut x1, mut y0, mut y1) = all.fold(
        (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ),
        |(a, b, c, d), &(x, y)| (a.min(x), b.max(x), c.min(y), d.max(y)),
    );
    if let Some(h) = panel.hline {
        y0 = y0.min(h);
        y1 = y1.max(h);
    }
    if !x0.is_finite() {
        (x0, x1, y0, y1) = (0.0, 1.0, 0.0, 1.0);
    }
    if panel.log_y {
        y0 = y0.max(y1 - MAX_DECADES).floor();
        y1 = y1.ceil().max(y0 + 1.0);
    }
    let pad = |a: f64, b: f64| {
        let d = if b > a {
            0.05 * (b - a)
        } else {
            0.5 * a.abs().max(1e-12)
        };
        (a - d, b + d)
    };
    let (x0, x1) = if panel.log_x {
        (x0.floor(), x1.ceil().max(x0.floor() + 1.0))
    } else {
        pad(x0, x1)
    };
    let (mut y0, mut y1) = if panel.log_y { (y0, y1) } else { pad(y0, y1) };
    let (x0, x1) = panel.range.map_or((x0, x1), |r| (r.0, r.1));
    if let Some(r) = panel.range {
        (y0, y1) = (r.2, r.3);
    }
    let (mut x0, mut x1) = (x0, x1);
    if panel.equal_aspect {
        // One metre the same length on both axes: widen whichever axis is short, about its
        // centre, to the plotting area's proportions (the area less the label margins).
        let (w, h) = area.dim_in_pixel();
        let (w, h) = (
            w.saturating_sub(80).max(1) as f64,
            h.saturating_sub(70).max(1) as f64,
        );
        let per_px = ((x1 - x0) / w).max((y1 - y0) / h);
        let (xm, ym) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
        (x0, x1) = (xm - 0.5 * per_px * w, xm + 0.5 * per_px * w);
        (y0, y1) = (ym - 0.5 * per_px * h, ym + 0.5 * per_px * h);
    }
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, ("sans-serif", 16))
        .margin(8)
        .x_label_area_size(36)
        .y_label_area_size(64)
        .build_cartesian_2d(x0..x1, y0..y1)
        .expect("valid ranges");
    let (x_step, y_step) = ((x1 - x0) / 6.0, (y1 - y0) / 6.0);
    let (x_scale, y_scale) = (x0.abs().max(x1.abs()), y0.abs().max(y1.abs()));
    let x_fmt = move |v: &f64| decade_or(*v, panel.log_x, x_step, x_scale);
    let y_fmt = move |v: &f64| decade_or(*v, panel.log_y, y_step, y_scale);
    let label = |s: &str, log: bool| {
        if log {
            format!("{s} (log scale)")
        } else {
            s.to_string()
        }
    };
    chart
        .configure_mesh()
        .x_desc(label(&panel.x_label, panel.log_x))
        .y_desc(label(&panel.y_label, panel.log_y))
        .x_labels(7)
        .y_labels(7)
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .draw()
        .expect("drawing to a string");
    if let Some(h) = panel.hline {
        chart
            .draw_series(LineSeries::new(
                [(x0, h), (x1, h)],
                BLACK.mix(0.4).stroke_width(1),
            ))
            .expect("drawing to a string");
    }
    for (curve, pts) in order.iter().zip(pts) {
        let s = curve.style;
        let colour = RGBColor(s.rgb.0, s.rgb.1, s.rgb.2);
        let pieces = match panel.range {
            Some(r) => clip(&pts, r),
            None => vec![pts],
        };
        for piece in pieces {
            if panel.markers && !curve.name.starts_with("slope ") {
                chart
                    .draw_series(piece.iter().map(|&p| Circle::new(p, 4, colour.filled())))
                    .expect("drawing to a string");
            }
            chart
                .draw_series(LineSeries::new(piece, colour.stroke_width(s.width)))
                .expect("drawing to a string");
        }
    }
    for (text, (x, y)) in &panel.labels {
        let at = (transform(*x, panel.log_x), transform(*y, panel.log_y));
        chart
            .draw_series(std::iter::once(Text::new(
                text.clone(),
                at,
                ("sans-serif", 12).into_font().color(&BLACK),
            )))
            .expect("drawing to a string");
    }
}

/// A tick label: `1ek` at whole decades of a log axis (nothing between them), else [`tick`].
fn decade_or(v: f64, log: bool, step: f64, scale: f64) -> String {
    if !log {
        return tick(v, step, scale);
    }
    if (v - v.round()).abs() < 1e-6 {
        format!("1e{}", v.round() as i64)
    } else {
        String::new()
    }
}
