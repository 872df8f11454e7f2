//! The figure of a one-axis sweep: `errors.svg`, every solver's error against the axis, with
//! its fitted slope in the legend and its refused and failed points in a strip below.

use std::fmt::Write as _;

use super::{
    Cells, MARGIN_T, colour_range, metric_label, scale, svg_start, text, threshold_label, ticks,
};
use crate::render::style;
use crate::sweep::summary::{Entry, Summary, THRESHOLDS, coord};
use crate::sweep::{Status, Sweep};

/// One axis: every solver's error against the axis.
pub fn curves(sweep: &Sweep, rows: &[Entry], summary: &Summary) -> String {
    let axis = &sweep.axes[0];
    let cells = Cells::of(axis);
    let (lo, hi) = colour_range(rows);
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
        let mine: Vec<(f64, &Entry)> = {
            let mut v: Vec<(f64, &Entry)> = rows
                .iter()
                .filter(|r| r.solver == id)
                .map(|r| (coord(sweep, r.point(), 0), r))
                .collect();
            v.sort_by(|a, b| a.0.total_cmp(&b.0));
            v
        };
        let mut d = String::new();
        let mut pen = false;
        let mut marks = String::new();
        let strip_y = y0 + plot_h + 16.0 + 22.0 * k as f64;
        for &(x, r) in &mine {
            let x = px(x);
            match r.value.filter(|v| *v > 0.0 && v.is_finite()) {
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
