//! report.html: one well-formed (XHTML-compatible) file: the verdict, the tables, the figures
//! (the SVG files beside it, referenced by `<img>` so that no figure is stored twice), and an
//! animation of the setup with every solver's body overlaid, drawn on a canvas by plain inline
//! JavaScript from decimated trajectories embedded in the file. Nothing is fetched from
//! elsewhere: no fonts, scripts or styles.

use std::fmt::Write as _;

use super::{CONVERGENCE, NO_CHECKS, RELATIVE, SECTIONS, caption, check_table, tables, verdict};
use crate::analysis::Analysis;
use crate::render::{style, xml};

/// At most this many animation frames are embedded.
const MAX_FRAMES: usize = 600;

pub fn render(a: &Analysis, figures: &[(String, String)], data: &[String]) -> String {
    let sc = &a.scenario;
    let mut s = String::new();
    s.push_str("<!DOCTYPE html>\n<html xmlns=\"http://www.w3.org/1999/xhtml\" lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n");
    let _ = writeln!(s, "<title>solidpend report: {}</title>", xml(&sc.name));
    s.push_str(
        "<style>body{font-family:sans-serif;max-width:1250px;margin:1em auto;padding:0 1em;color:#111}\
         table{border-collapse:collapse;margin:.5em 0}td,th{border:1px solid #bbb;padding:2px 8px;text-align:right}\
         td.text,th.text{text-align:left}img{max-width:100%;height:auto}\
         td.pass{background:#e3f4e3}td.fail{background:#f8d7d7}td.skip{color:#777}\
         @media print{#animation{display:none}}</style>\n</head>\n<body>\n",
    );
    let _ = writeln!(s, "<h1>solidpend report: {}</h1>", xml(&sc.name));
    if let Some(d) = &sc.description {
        let _ = writeln!(s, "<p>{}</p>", xml(d));
    }
    let _ = writeln!(
        s,
        "<p>solidpend {}. The command, date and wall times of this run are in \
         <a href=\"run.json\">run.json</a>.</p>\n<nav><ul>",
        env!("CARGO_PKG_VERSION")
    );
    for (anchor, title) in SECTIONS {
        if anchor != "convergence" || tables::convergence(a).is_some() {
            let _ = writeln!(s, "<li><a href=\"#{anchor}\">{title}</a></li>");
        }
    }
    s.push_str("</ul></nav>\n");
    let _ = writeln!(
        s,
        "<h2 id=\"verdict\">Verdict</h2>\n<p>{}</p>\n<ul>",
        xml(verdict::THRESHOLDS)
    );
    for v in verdict::sentences(a) {
        let _ = writeln!(s, "<li>{}</li>", xml(&v));
    }
    s.push_str("</ul>\n<h2 id=\"inputs\">Inputs and derived groups</h2>\n");
    s.push_str(&tables::inputs(a).html());
    s.push_str("<h3>Warnings</h3>\n<ul>\n");
    if a.warnings.is_empty() {
        s.push_str("<li>None.</li>\n");
    }
    for w in &a.warnings {
        let _ = writeln!(s, "<li>{}</li>", xml(&w.message));
    }
    let _ = writeln!(
        s,
        "</ul>\n<h2 id=\"initial\">Initial state and solvers</h2>\n{}{}\n<h2 id=\"errors\">Errors against the reference</h2>\n<p>{}</p>",
        tables::initial(a).html(),
        tables::settings(a).html(),
        xml(RELATIVE)
    );
    s.push_str(&tables::errors(a).html());
    if let Some(t) = tables::convergence(a) {
        let _ = writeln!(
            s,
            "<h2 id=\"convergence\">Convergence</h2>\n<p>{}</p>",
            xml(CONVERGENCE)
        );
        s.push_str(&t.html());
    }
    s.push_str("<h2 id=\"cost\">Cost</h2>\n");
    s.push_str(&tables::cost(a).html());
    s.push_str("<h2 id=\"checks\">Checks</h2>\n");
    match check_table(a) {
        Some(t) => s.push_str(&t.html()),
        None => {
            let _ = writeln!(s, "<p>{}</p>", xml(NO_CHECKS));
        }
    }
    s.push_str("<h2>Animation</h2>\n");
    s.push_str(&animation(a));
    s.push_str("<h2 id=\"figures\">Figures</h2>\n");
    for (name, _) in figures {
        let _ = writeln!(
            s,
            "<figure><img src=\"{name}\" alt=\"{name}\"/>\n<figcaption><a href=\"{name}\">{name}</a>: {}</figcaption>\n</figure>",
            xml(caption(name)),
            name = xml(name)
        );
    }
    s.push_str("<h2 id=\"files\">Files</h2>\n<ul>\n");
    for name in data.iter().chain(figures.iter().map(|(n, _)| n)) {
        let _ = writeln!(s, "<li><a href=\"{0}\">{0}</a></li>", xml(name));
    }
    s.push_str("</ul>\n");
    s.push_str("</body>\n</html>\n");
    s
}

fn animation(a: &Analysis) -> String {
    let p = &a.scenario.params;
    let t = &a.reference.trajectory.t;
    let stride = t.len().div_ceil(MAX_FRAMES).max(1);
    let frames: Vec<usize> = (0..t.len()).step_by(stride).collect();
    let mut data = format!(
        "{{\"l\":{},\"h\":{},\"a\":{},\"b\":{},\"w\":{},\"t\":[",
        p.l, p.h, p.a, p.b, p.omega
    );
    data.push_str(
        &frames
            .iter()
            .map(|&k| format!("{:.6}", t[k]))
            .collect::<Vec<_>>()
            .join(","),
    );
    data.push_str("],\"solvers\":[");
    // Drawn in the figures' layer order, so the reference comes last, on top.
    let mut runs: Vec<_> = a.runs().collect();
    runs.sort_by_key(|r| style::of(r.id()).layer);
    let solvers: Vec<String> = runs
        .iter()
        .map(|r| {
            let st = style::of(r.id());
            let series = |q: usize| {
                frames
                    .iter()
                    .map(|&k| format!("{:.7e}", r.trajectory.states[k][q]))
                    .collect::<Vec<_>>()
                    .join(",")
            };
            format!(
                "{{\"id\":\"{}\",\"colour\":\"{}\",\"width\":{},\"dash\":[{}],\"th\":[{}],\"ph\":[{}]}}",
                r.id(),
                st.css(),
                st.width,
                st.dash.unwrap_or("").replace(' ', ","),
                series(0),
                series(1)
            )
        })
        .collect();
    data.push_str(&solvers.join(","));
    data.push_str("]}");
    ANIMATION_HTML
        .to_string()
        .replace("@ANIMATION@", &ANIMATION_JS.replace("__DATA__", &data))
}

/// The animation's controls; `@ANIMATION@` becomes the script.
const ANIMATION_HTML: &str = "<div id=\"animation\">\n<canvas id=\"anim\" width=\"900\" height=\"520\" style=\"border:1px solid #ccc;max-width:100%\"></canvas><br/>\n\
         <button id=\"play\" type=\"button\">pause</button>\n\
         <label>speed <select id=\"speed\"><option value=\"0.25\">0.25x</option><option value=\"1\" selected=\"selected\">1x</option>\
         <option value=\"4\">4x</option><option value=\"16\">16x</option></select></label>\n\
         <span id=\"clock\"></span>\n\
         <p>The string O1-O2 and the line O2-C-(2h) of the body, every solver overlaid in its colour; \
         angles are exaggerated by the factor shown so that small motions are visible.</p>\n</div>\n\
         <script>/*<![CDATA[*/\n@ANIMATION@\n/*]]>*/</script>\n";

const ANIMATION_JS: &str = r#"(function () {
  var D = __DATA__;
  var cv = document.getElementById('anim'), ctx = cv.getContext('2d');
  var play = document.getElementById('play'), speedSel = document.getElementById('speed');
  var clock = document.getElementById('clock');
  var n = D.t.length, k = 0, playing = true, acc = 0, last = null;
  var maxAngle = 0;
  D.solvers.forEach(function (s) { for (var i = 0; i < n; i++) { maxAngle = Math.max(maxAngle, Math.abs(s.th[i]), Math.abs(s.ph[i])); } });
  var gain = maxAngle > 0 ? Math.max(1, Math.min(1000, 0.5 / maxAngle)) : 1;
  var reach = D.l + 2 * D.h + Math.max(D.a, D.b);
  var scale = Math.min(cv.width / (2.2 * reach), (cv.height - 40) / (1.1 * reach));
  function px(x, y) { return [cv.width / 2 + x * scale, 20 + (Math.max(D.a, D.b) - y) * scale]; }
  function draw() {
    ctx.clearRect(0, 0, cv.width, cv.height);
    var t = D.t[k], x1 = D.a * Math.sin(D.w * t), y1 = -D.b * Math.cos(D.w * t);
    D.solvers.forEach(function (s, i) {
      var th = gain * s.th[k], ph = gain * s.ph[k];
      var x2 = x1 + D.l * Math.sin(th), y2 = y1 - D.l * Math.cos(th);
      var x3 = x2 + 2 * D.h * Math.sin(ph), y3 = y2 - 2 * D.h * Math.cos(ph);
      var a = px(x1, y1), b = px(x2, y2), c = px(x3, y3);
      ctx.strokeStyle = s.colour; ctx.lineWidth = s.width; ctx.setLineDash(s.dash);
      ctx.beginPath(); ctx.moveTo(a[0], a[1]); ctx.lineTo(b[0], b[1]); ctx.lineTo(c[0], c[1]); ctx.stroke();
      ctx.setLineDash([]); ctx.fillStyle = s.colour; ctx.fillText(s.id, 10, 16 + 14 * i);
    });
    clock.textContent = 't = ' + t.toFixed(2) + ' s, angles x' + gain.toFixed(0);
  }
  function tick(now) {
    if (last !== null && playing) {
      acc += (now - last) / 1000 * parseFloat(speedSel.value);
      var dt = n > 1 ? D.t[1] - D.t[0] : 1;
      while (acc >= dt) { acc -= dt; k = (k + 1) % n; }
    }
    last = now; draw(); window.requestAnimationFrame(tick);
  }
  play.addEventListener('click', function () { playing = !playing; play.textContent = playing ? 'pause' : 'play'; });
  window.requestAnimationFrame(tick);
})();"#;
