//! report.html: one well-formed (XHTML-compatible) file: the verdict, the tables, the figures
//! (the SVG files beside it, referenced by `<img>` so that no figure is stored twice), and an
//! animation of the setup with every solver's body overlaid, drawn on a canvas by plain inline
//! JavaScript from decimated trajectories embedded in the file. Nothing is fetched from
//! elsewhere: no fonts, scripts or styles.

use std::fmt::Write as _;

use super::{
    CONVERGENCE, NO_CHECKS, RELATIVE, SECTIONS, caption, check_table, engines, shown, tables,
    verdict,
};
use crate::analysis::{Analysis, fold};
use crate::render::{html_head, style, xml};

pub fn render(a: &Analysis, figures: &[(String, String)], data: &[String]) -> String {
    let sc = &a.scenario;
    let mut s = String::new();
    s.push_str(&html_head(
        &format!("solidpend report: {}", sc.name),
        "@media print{#animation{display:none}}",
    ));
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
        if shown(a, anchor) {
            let _ = writeln!(s, "<li><a href=\"#{anchor}\">{}</a></li>", xml(title));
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
    s.push_str("</ul>\n");
    let errata = verdict::errata(a);
    if !errata.is_empty() {
        s.push_str("<h2 id=\"errata\">The paper&#39;s errata, measured</h2>\n<ul>\n");
        for e in &errata {
            let _ = writeln!(s, "<li>{}</li>", xml(e));
        }
        s.push_str("</ul>\n");
    }
    s.push_str("<h2 id=\"inputs\">Inputs and derived groups</h2>\n");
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
    if shown(a, "engines") {
        let _ = writeln!(
            s,
            "<h2 id=\"engines\">Engines against each other</h2>\n<p>{}</p>",
            xml(engines::INTRO)
        );
        if let Some(t) = engines::table(&a.engines) {
            s.push_str(&t.html());
        }
        s.push_str("<ul>\n");
        for v in engines::sentences(&a.engines) {
            let _ = writeln!(s, "<li>{}</li>", xml(&v));
        }
        s.push_str("</ul>\n");
        if let Some(t) = engines::energy_table(&a.engines) {
            let _ = writeln!(s, "<p>{}</p>", xml(engines::ENERGY));
            s.push_str(&t.html());
        }
    }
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
    // At most `fold::FRAMES` frames, at the samples the analysis keeps for them.
    let grid = a.scenario.time;
    let n = grid.n_samples();
    let frames: Vec<usize> = (0..n).step_by(fold::frame_stride(n)).collect();
    // The body's outline in its own frame (O2 at the origin, C at (0, -h) at phi = 0), so
    // that the animation draws the real solid; the reference's largest angle sets the gain.
    let body: Vec<String> = super::outline(p, &a.scenario.body, [0.0, 0.0], 0.0)
        .iter()
        .map(|(x, y)| format!("[{x:.6e},{y:.6e}]"))
        .collect();
    let reference_max = a.amplitudes[0].max(a.amplitudes[1]);
    let mut data = format!(
        "{{\"l\":{},\"h\":{},\"a\":{},\"b\":{},\"w\":{},\"refmax\":{:.6e},\"body\":[{}],\"t\":[",
        p.l,
        p.h,
        p.a,
        p.b,
        p.omega,
        reference_max,
        body.join(",")
    );
    data.push_str(
        &frames
            .iter()
            .map(|&k| format!("{:.6}", grid.time(k)))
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
                    .map(|&k| {
                        let row = r.shown.at(k).expect("the analysis keeps every frame");
                        format!("{:.7e}", row.state[q])
                    })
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
const ANIMATION_HTML: &str = "<div id=\"animation\">\n<canvas id=\"anim\" width=\"1200\" height=\"560\" style=\"border:1px solid #ccc;max-width:100%\"></canvas><br/>\n\
         <button id=\"play\" type=\"button\">pause</button>\n\
         <label>speed <select id=\"speed\"><option value=\"0.25\">0.25x</option><option value=\"1\" selected=\"selected\">1x</option>\
         <option value=\"4\">4x</option><option value=\"16\">16x</option></select></label>\n\
         <input id=\"scrub\" type=\"range\" min=\"0\" value=\"0\" style=\"width:50%\"/>\n\
         <span id=\"clock\"></span>\n\
         <p>Left: the whole pendulum, the string O1-O2 and the body (its outline, or the line O2-C-2h \
         for a body given by its mass properties), every solver overlaid in its style, the reference \
         thin and black on top. Right: the same around the anchor, zoomed so that the ellipse and the \
         string are visible. Angles are exaggerated by the factor shown (set from the reference's \
         largest angle) so that small motions can be seen; the drag handle scrubs through the run.</p>\n</div>\n\
         <script>/*<![CDATA[*/\n@ANIMATION@\n/*]]>*/</script>\n";

const ANIMATION_JS: &str = r#"(function () {
  var D = __DATA__;
  var cv = document.getElementById('anim'), ctx = cv.getContext('2d');
  var play = document.getElementById('play'), speedSel = document.getElementById('speed');
  var clock = document.getElementById('clock'), scrub = document.getElementById('scrub');
  var n = D.t.length, k = 0, playing = true, acc = 0, last = null;
  scrub.max = String(n - 1);
  var gain = D.refmax > 0 ? Math.max(1, Math.min(1000, 0.3 / D.refmax)) : 1;
  var half = cv.width / 2;
  var bodyReach = 0;
  D.body.forEach(function (q) { bodyReach = Math.max(bodyReach, Math.hypot(q[0], q[1])); });
  var reach = D.l + bodyReach + Math.max(D.a, D.b);
  // View 1: everything. View 2: around the anchor, 3 (l + a + b) across.
  var views = [
    { x0: 0, s: Math.min(half / (2.2 * reach), (cv.height - 40) / (1.1 * reach)), cy: Math.max(D.a, D.b) },
    { x0: half, s: Math.min(half, cv.height - 40) / (3 * (D.l + Math.max(D.a, D.b)) + 1e-12), cy: 1.2 * (D.l + Math.max(D.a, D.b)) }
  ];
  function px(v, x, y) { return [v.x0 + half / 2 + x * v.s, 30 + (v.cy - y) * v.s]; }
  function place(v, o2, ph, q) {
    var c = Math.cos(ph), s = Math.sin(ph);
    return px(v, o2[0] + c * q[0] - s * q[1], o2[1] + s * q[0] + c * q[1]);
  }
  // The part of the segment p-q inside the rectangle r = [x0, x1, y0, y1] (Liang-Barsky), or
  // null; its ends are p and q themselves where they are inside. The body is stroked only
  // where a view can show it: the flywheel, 2000 times the string's length, spans 10^5 px in
  // the zoomed view, and Chromium took minutes a frame to stroke that outline dashed.
  function clipSeg(p, q, r) {
    var t0 = 0, t1 = 1, dx = q[0] - p[0], dy = q[1] - p[1];
    var lim = [[-dx, p[0] - r[0]], [dx, r[1] - p[0]], [-dy, p[1] - r[2]], [dy, r[3] - p[1]]];
    for (var i = 0; i < 4; i++) {
      var a = lim[i][0], b = lim[i][1];
      if (a === 0) { if (b < 0) { return null; } continue; }
      var u = b / a;
      if (a < 0) { if (u > t1) { return null; } if (u > t0) { t0 = u; } }
      else { if (u < t0) { return null; } if (u < t1) { t1 = u; } }
    }
    return [t0 === 0 ? p : [p[0] + t0 * dx, p[1] + t0 * dy], t1 === 1 ? q : [p[0] + t1 * dx, p[1] + t1 * dy]];
  }
  function draw() {
    ctx.clearRect(0, 0, cv.width, cv.height);
    ctx.save(); ctx.strokeStyle = '#ccc'; ctx.beginPath(); ctx.moveTo(half, 0); ctx.lineTo(half, cv.height); ctx.stroke(); ctx.restore();
    var t = D.t[k], x1 = D.a * Math.sin(D.w * t), y1 = -D.b * Math.cos(D.w * t);
    views.forEach(function (v, vi) {
      ctx.save();
      ctx.beginPath(); ctx.rect(v.x0, 0, half, cv.height); ctx.clip();
      ctx.strokeStyle = '#bbb'; ctx.lineWidth = 1; ctx.setLineDash([]); ctx.beginPath();
      for (var j = 0; j <= 64; j++) {
        var e = px(v, D.a * Math.sin(j * Math.PI / 32), -D.b * Math.cos(j * Math.PI / 32));
        if (j === 0) { ctx.moveTo(e[0], e[1]); } else { ctx.lineTo(e[0], e[1]); }
      }
      ctx.stroke();
      D.solvers.forEach(function (s) {
        var th = gain * s.th[k], ph = gain * s.ph[k];
        var o2 = [x1 + D.l * Math.sin(th), y1 - D.l * Math.cos(th)];
        var a = px(v, x1, y1), b = px(v, o2[0], o2[1]);
        ctx.strokeStyle = s.colour; ctx.lineWidth = s.width; ctx.setLineDash(s.dash);
        ctx.beginPath(); ctx.moveTo(a[0], a[1]); ctx.lineTo(b[0], b[1]);
        var box = [v.x0 - 10, v.x0 + half + 10, -10, cv.height + 10], prev = null, pen = null;
        D.body.forEach(function (q) {
          var p = place(v, o2, ph, q), c = prev && clipSeg(prev, p, box);
          if (c) {
            if (c[0] !== pen) { ctx.moveTo(c[0][0], c[0][1]); }
            ctx.lineTo(c[1][0], c[1][1]); pen = c[1];
          }
          prev = p;
        });
        ctx.stroke();
      });
      ctx.restore();
    });
    ctx.setLineDash([]);
    D.solvers.forEach(function (s, i) { ctx.fillStyle = s.colour; ctx.fillText(s.id, 10, 16 + 14 * i); });
    ctx.fillStyle = '#000'; ctx.fillText('around the anchor (zoomed)', half + 10, 16);
    scrub.value = String(k);
    clock.textContent = 't = ' + t.toFixed(2) + ' s, tau = ' + (D.w * t).toFixed(2) + ', angles x' + gain.toFixed(0);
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
  scrub.addEventListener('input', function () { k = parseInt(scrub.value, 10); acc = 0; draw(); });
  window.requestAnimationFrame(tick);
})();"#;
