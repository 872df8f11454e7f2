//! Line charts as SVG through plotters (SVG backend only, no system fonts: text is written as
//! SVG `<text>` and laid out with plotters' built-in estimate). Log axes are drawn as log10 of
//! the values on linear axes, labelled so. Every series gets its own colour, odd ones dashed,
//! so coinciding curves stay visible, and a legend entry.
//!
//! A dashed curve is one `<polyline>` with `stroke-dasharray`, not plotters' dashed series
//! (which writes a polyline per dash and made the figures several times larger): plotters
//! has no dash attribute, so every curve is drawn solid and [`svg`] then marks the strokes of
//! the dashed colours. That is exact because a colour belongs to one curve in a figure, and
//! its legend sample is dashed too.

use plotters::prelude::*;

/// One curve.
pub struct Curve {
    pub name: String,
    pub points: Vec<(f64, f64)>,
}

/// One chart.
pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub curves: Vec<Curve>,
    pub log_y: bool,
    pub log_x: bool,
    /// A horizontal reference line (for example T = 0), in data units.
    pub hline: Option<f64>,
    /// Keep one unit on x the same length as one on y (drawings).
    pub equal_aspect: bool,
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
        }
    }
}

/// A colour per series index (distinct for the first ten).
pub fn colour(i: usize) -> RGBColor {
    const PALETTE: [RGBColor; 10] = [
        RGBColor(0, 0, 0),
        RGBColor(31, 119, 180),
        RGBColor(214, 39, 40),
        RGBColor(44, 160, 44),
        RGBColor(255, 127, 14),
        RGBColor(148, 103, 189),
        RGBColor(140, 86, 75),
        RGBColor(227, 119, 194),
        RGBColor(127, 127, 127),
        RGBColor(23, 190, 207),
    ];
    PALETTE[i % PALETTE.len()]
}

/// Curves are thinned to at most this many points (every k-th sample, the last kept), which
/// keeps the figures light while every oscillation of a 10-period run stays resolved.
const MAX_POINTS: usize = 400;

/// Floors |v| at this before taking log10 (an exact zero error).
const LOG_FLOOR: f64 = 1e-17;

fn transform(v: f64, log: bool) -> f64 {
    if log {
        v.abs().max(LOG_FLOOR).log10()
    } else {
        v
    }
}

/// The dash pattern of the dashed curves (px on, px off).
const DASH: &str = "10 6";

fn is_dashed(i: usize) -> bool {
    i % 2 == 1
}

/// The panels laid out `cols` per row in one SVG of `size` pixels.
pub fn svg(panels: &[Panel], cols: usize, size: (u32, u32)) -> String {
    let mut out = solid_svg(panels, cols, size);
    let most = panels.iter().map(|p| p.curves.len()).max().unwrap_or(0);
    for i in (0..most).filter(|&i| is_dashed(i)) {
        let c = colour(i);
        let stroke = format!("stroke=\"#{:02X}{:02X}{:02X}\"", c.0, c.1, c.2);
        out = out.replace(
            &format!("{stroke} stroke-width="),
            &format!("{stroke} stroke-dasharray=\"{DASH}\" stroke-width="),
        );
    }
    out
}

fn solid_svg(panels: &[Panel], cols: usize, size: (u32, u32)) -> String {
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, size).into_drawing_area();
        root.fill(&WHITE).expect("drawing to a string");
        let rows = panels.len().div_ceil(cols);
        let areas = root.split_evenly((rows, cols));
        for (panel, area) in panels.iter().zip(areas) {
            draw(panel, &area);
        }
        root.present().expect("drawing to a string");
    }
    out
}

fn draw<DB: DrawingBackend>(panel: &Panel, area: &DrawingArea<DB, plotters::coord::Shift>) {
    let pts: Vec<Vec<(f64, f64)>> = panel
        .curves
        .iter()
        .map(|c| {
            let stride = c.points.len().div_ceil(MAX_POINTS).max(1);
            let last = c.points.len().saturating_sub(1);
            c.points
                .iter()
                .enumerate()
                .filter(|(k, _)| k % stride == 0 || *k == last)
                .map(|(_, p)| p)
                .map(|&(x, y)| (transform(x, panel.log_x), transform(y, panel.log_y)))
                .filter(|(x, y)| x.is_finite() && y.is_finite())
                .collect()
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
    let pad = |a: f64, b: f64| {
        let d = if b > a {
            0.05 * (b - a)
        } else {
            0.5 * a.abs().max(1e-12)
        };
        (a - d, b + d)
    };
    let (x0, x1) = pad(x0, x1);
    let (mut y0, mut y1) = pad(y0, y1);
    if panel.equal_aspect {
        let (w, h) = area.dim_in_pixel();
        let (w, h) = (
            w.saturating_sub(80).max(1) as f64,
            h.saturating_sub(70).max(1) as f64,
        );
        let need = (x1 - x0) * h / w;
        if need > y1 - y0 {
            let mid = 0.5 * (y0 + y1);
            (y0, y1) = (mid - 0.5 * need, mid + 0.5 * need);
        }
    }
    let label = |s: &str, log: bool| {
        if log {
            format!("log10 {s}")
        } else {
            s.to_string()
        }
    };
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, ("sans-serif", 16))
        .margin(8)
        .x_label_area_size(36)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1, y0..y1)
        .expect("valid ranges");
    chart
        .configure_mesh()
        .x_desc(label(&panel.x_label, panel.log_x))
        .y_desc(label(&panel.y_label, panel.log_y))
        .x_labels(6)
        .y_labels(6)
        .y_label_formatter(&|v| format!("{v:.3e}"))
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
    for (i, (curve, pts)) in panel.curves.iter().zip(pts).enumerate() {
        let style = colour(i).stroke_width(2);
        chart
            .draw_series(LineSeries::new(pts, style))
            .expect("drawing to a string")
            .label(curve.name.clone())
            .legend(move |(x, y)| {
                PathElement::new([(x, y), (x + 18, y)], colour(i).stroke_width(2))
            });
    }
    if !panel.curves.is_empty() {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK.mix(0.3))
            .label_font(("sans-serif", 12))
            .draw()
            .expect("drawing to a string");
    }
}
