//! The heatmaps of a sweep of two or three axes: `map-<solver>.svg`, log10 of the error over
//! the first two axes, one panel per value of the third, with the contours, the eq. (25)
//! domain's outline, the colour bar and the legend.

use std::fmt::Write as _;

use super::{
    BAR_W, Cells, GAP, LEGEND_H, MARGIN_B, MARGIN_L, MARGIN_T, PANEL_H, PANEL_W, metric_label,
    svg_start, text, threshold_label, tick_label, ticks, viridis,
};
use crate::render::xml;
use crate::spec::{Metric, SolverId};
use crate::sweep::summary::{Entry, THRESHOLDS};
use crate::sweep::{Status, Sweep};

/// The heatmaps of `solver`, one panel per value of the third axis (if any).
pub fn map(sweep: &Sweep, rows: &[Entry], solver: SolverId, range: (f64, f64)) -> String {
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
    let by_point = |id: SolverId| -> std::collections::HashMap<usize, &Entry> {
        rows.iter()
            .filter(|r| r.solver == id)
            .map(|r| (r.point(), r))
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
            list: &std::collections::HashMap<usize, &'r Entry>,
        ) -> Option<&'r Entry> {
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
                    Some(r) => match (r.status, r.value) {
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
                    domain[i][j] = r.in_domain;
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
        .any(|r| r.solver == SolverId::Reference && r.in_domain);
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
