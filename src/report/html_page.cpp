#include "html_page.hpp"

#include <fmt/format.h>

namespace jumpopt::report {

namespace {

const char* kStyle = R"CSS(
:root { --ink: #222; --muted: #666; --rule: #ddd; --accent: #0072B2; }
* { box-sizing: border-box; }
body { font: 15px/1.45 "DejaVu Sans", "Helvetica Neue", Arial, sans-serif; color: var(--ink);
       margin: 0 auto; max-width: 1180px; padding: 24px 28px 60px; background: #fff; }
h1 { font-size: 24px; margin: 0 0 2px; }
h2 { font-size: 19px; margin: 34px 0 10px; border-bottom: 1px solid var(--rule); padding-bottom: 4px; }
h3 { font-size: 16px; margin: 0 0 6px; }
.sub { color: var(--muted); font-size: 13px; margin: 0 0 18px; word-break: break-all; }
.caption { font-weight: 600; margin: 14px 0 6px; }
.legend { color: var(--muted); font-size: 13px; margin: 4px 0 14px; }
table.summary { border-collapse: collapse; width: 100%; font-size: 14px; }
table.summary th, table.summary td { border: 1px solid var(--rule); padding: 5px 8px; text-align: left; vertical-align: top; }
table.summary thead th { background: #f3f6f9; }
table.summary tbody th { background: #fafafa; font-weight: 600; }
.player { display: flex; flex-direction: column; align-items: center; gap: 8px; }
canvas#anim { border: 1px solid var(--rule); background: #fff; max-width: 100%; }
.controls { display: flex; gap: 12px; align-items: center; flex-wrap: wrap; width: 100%; max-width: 900px; }
.controls input[type=range] { flex: 1; min-width: 200px; }
.controls button { font: inherit; padding: 3px 14px; min-width: 80px; }
#readout { font-variant-numeric: tabular-nums; min-width: 250px; }
.figures { display: grid; grid-template-columns: repeat(auto-fill, minmax(520px, 1fr)); gap: 26px; }
figure { margin: 0; }
figure img { width: 100%; height: auto; border: 1px solid var(--rule); background: #fff; }
figcaption { font-size: 13.5px; color: #333; margin-top: 4px; }
figcaption .files { color: var(--muted); font-size: 12.5px; }
.notes { color: #7a4b00; font-size: 13.5px; }
footer { margin-top: 40px; color: var(--muted); font-size: 12px; }
)CSS";

// The animation player and the self-check. No network, no libraries.
const char* kScript = R"JS(
(function () {
  'use strict';
  const A = JSON.parse(document.getElementById('animation-data').textContent);
  const canvas = document.getElementById('anim');
  const state = { t: 0, playing: false, last: null, speed: 0.25 };
  function phaseAt(t) {
    if (!A || !A.phases) return '';
    for (const p of A.phases) if (t >= p[0] - 1e-12 && t <= p[1] + 1e-12) return p[2];
    return '';
  }
  // A sequence's phase lists its feet down (its 4th entry); a simulation's phase is all or none.
  function feetDownAt(t) {
    if (!A || !A.phases) return null;
    for (const p of A.phases) if (t >= p[0] - 1e-12 && t <= p[1] + 1e-12) return p.length > 3 ? p[3] : null;
    return null;
  }
  function indexAt(t) {
    const ts = A.t; let lo = 0, hi = ts.length - 1;
    if (t <= ts[0]) return [0, 0];
    if (t >= ts[hi]) return [hi, 0];
    while (hi - lo > 1) { const mid = (lo + hi) >> 1; if (ts[mid] <= t) lo = mid; else hi = mid; }
    const w = (t - ts[lo]) / Math.max(ts[hi] - ts[lo], 1e-15);
    return [lo, w];
  }
  function pointsAt(t) {
    const [i, w] = indexAt(t);
    const a = A.points[i], b = A.points[Math.min(i + 1, A.points.length - 1)];
    const out = new Array(a.length);
    for (let k = 0; k < a.length; ++k) out[k] = a[k] + w * (b[k] - a[k]);
    return out;
  }
  let view = null;
  // The ground profile: pieces [x0, z0, x1, z1] in order of x; beyond its ends, the ends' height.
  function groundAt(x) {
    const G = A.ground || [];
    if (!G.length) return 0;
    if (x <= G[0][0]) return G[0][1];
    for (const g of G) if (x >= g[0] && x <= g[2]) return g[1] + (g[3] - g[1]) * (x - g[0]) / Math.max(g[2] - g[0], 1e-12);
    if (x >= G[G.length - 1][2]) return G[G.length - 1][3];
    let z = 0; for (let i = 0; i + 1 < G.length; ++i) if (x > G[i][2] && x < G[i + 1][0]) z = Math.min(G[i][3], G[i + 1][1]);
    return z;
  }
  function drawGround(ctx) {
    const G = (A.ground && A.ground.length) ? A.ground : [[-1e3, 0, 1e3, 0]];
    const zb = view.zb, xa = Math.min(view.x0 - 10, G[0][0]), xb = Math.max(view.x1 + 10, G[G.length - 1][2]);
    // The outline: flat beyond the ends, the pieces, a riser where neighbours differ.
    const outline = [[xa, G[0][1]]];
    for (const g of G) { outline.push([g[0], g[1]]); outline.push([g[2], g[3]]); }
    outline.push([xb, G[G.length - 1][3]]);
    ctx.fillStyle = '#e4dccd'; ctx.beginPath(); ctx.moveTo(view.X(xa), view.Z(zb));
    for (const [x, z] of outline) ctx.lineTo(view.X(x), view.Z(z));
    ctx.lineTo(view.X(xb), view.Z(zb)); ctx.closePath(); ctx.fill();
    ctx.strokeStyle = '#8c7b5e'; ctx.lineWidth = 2; ctx.beginPath();
    outline.forEach(([x, z], i) => { if (i) ctx.lineTo(view.X(x), view.Z(z)); else ctx.moveTo(view.X(x), view.Z(z)); });
    ctx.stroke();
    for (const k of (A.keep_out || [])) {
      const X0 = view.X(k[0]), X1 = view.X(k[2]), Z0 = view.Z(k[1]), Z1 = view.Z(k[3]);
      ctx.fillStyle = 'rgba(204,51,17,0.16)'; ctx.fillRect(X0, Z1, X1 - X0, Z0 - Z1);
      ctx.strokeStyle = '#CC3311'; ctx.lineWidth = 1.5; ctx.strokeRect(X0, Z1, X1 - X0, Z0 - Z1);
      if (k[4]) { ctx.fillStyle = '#992200'; ctx.font = '12px "DejaVu Sans", sans-serif'; ctx.fillText(k[4], X0 + 3, Z1 - 4); }
    }
  }
  // The camera: the whole jump, or following the robot (its size fixed by the first posture).
  function setupView() {
    let [x0, x1, z0, z1] = A.bounds;
    if (document.getElementById('camera').value === 'robot') {
      const P0 = A.points[0]; let lo = 1e9, hi = -1e9, zl = 1e9, zh = -1e9;
      for (let k = 0; k < P0.length; k += 2) { lo = Math.min(lo, P0[k]); hi = Math.max(hi, P0[k]); zl = Math.min(zl, P0[k + 1]); zh = Math.max(zh, P0[k + 1]); }
      const size = 1.8 * Math.max(hi - lo, zh - zl, 0.05);
      const P = pointsAt(state.t), bx = P[2 * A.body], bz = P[2 * A.body + 1];
      x0 = bx - size; x1 = bx + size; z0 = Math.max(groundAt(bx) - 0.15 * size, bz - 1.3 * size); z1 = z0 + 2 * size;
    }
    const pad = 0.06 * Math.max(x1 - x0, z1 - z0, 0.2);
    const wx = (x1 - x0) + 2 * pad, wz = (z1 - z0) + 2 * pad;
    const W = canvas.width, H = canvas.height, margin = 30;
    const s = Math.min((W - 2 * margin) / wx, (H - 2 * margin) / wz);
    const cx = (x0 + x1) / 2, cz = (z0 + z1) / 2;
    view = { s: s, X: x => W / 2 + (x - cx) * s, Z: z => H / 2 - (z - cz) * s,
             x0: cx - W / 2 / s, x1: cx + W / 2 / s, zb: cz - H / 2 / s - 0.01 };
  }
  function line(ctx, x0, z0, x1, z1) { ctx.beginPath(); ctx.moveTo(view.X(x0), view.Z(z0)); ctx.lineTo(view.X(x1), view.Z(z1)); ctx.stroke(); }
  function draw() {
    setupView();
    const ctx = canvas.getContext('2d');
    const W = canvas.width, H = canvas.height;
    ctx.fillStyle = '#ffffff'; ctx.fillRect(0, 0, W, H);
    drawGround(ctx);
    // height scale every 0.1 m (labels every 0.5 m)
    ctx.font = '12px "DejaVu Sans", sans-serif'; ctx.fillStyle = '#777'; ctx.strokeStyle = '#eeeeee'; ctx.lineWidth = 1;
    const step = view.s > 1500 ? 0.05 : 0.1, every = view.s > 1500 ? 0.1 : 0.5;
    for (let i = 1; i * step <= A.bounds[3] + 0.05; ++i) {
      const h = i * step;
      line(ctx, view.x0 - 10, h, view.x1 + 10, h);
      if (Math.abs(h / every - Math.round(h / every)) < 1e-6) ctx.fillText(h.toFixed(2) + ' m', 4, view.Z(h) - 3);
    }
    // guides
    ctx.setLineDash([4, 4]); ctx.strokeStyle = '#aaaaaa'; ctx.lineWidth = 1;
    for (const g of A.guides) { if (g[0]) line(ctx, g[1], -1, g[1], A.bounds[3] + 1); else line(ctx, -1e3, g[1], 1e3, g[1]); }
    // predicted apex
    if (A.predicted_apex !== null) {
      ctx.strokeStyle = '#009E73'; ctx.lineWidth = 1.5; line(ctx, view.x0 - 10, A.predicted_apex, view.x1 + 10, A.predicted_apex);
      ctx.fillStyle = '#007a5a'; ctx.fillText(A.predicted_label, W - 12 - ctx.measureText(A.predicted_label).width, view.Z(A.predicted_apex) - 5);
    }
    ctx.setLineDash([]);
    // body and CoM paths so far
    const [iNow] = indexAt(state.t);
    for (const [idx, colour] of [[A.body, 'rgba(0,0,0,0.35)'], [A.com, 'rgba(213,94,0,0.45)']]) {
      ctx.strokeStyle = colour; ctx.lineWidth = 1.5; ctx.beginPath();
      for (let i = 0; i <= iNow; ++i) { const p = A.points[i]; const X = view.X(p[2 * idx]), Z = view.Z(p[2 * idx + 1]); if (i) ctx.lineTo(X, Z); else ctx.moveTo(X, Z); }
      ctx.stroke();
    }
    // the robot
    const P = pointsAt(state.t);
    const stance = phaseAt(state.t) === 'stance';
    const down = feetDownAt(state.t);
    ctx.strokeStyle = '#0b4f8a'; ctx.lineWidth = Math.max(3, 0.012 * view.s); ctx.lineCap = 'round';
    for (const [a, b] of A.segments) line(ctx, P[2 * a], P[2 * a + 1], P[2 * b], P[2 * b + 1]);
    ctx.fillStyle = '#ffffff'; ctx.strokeStyle = '#0b4f8a'; ctx.lineWidth = 2;
    for (const j of A.joints) { ctx.beginPath(); ctx.arc(view.X(P[2 * j]), view.Z(P[2 * j + 1]), 4, 0, 2 * Math.PI); ctx.fill(); ctx.stroke(); }
    const bs = Math.max(8, 0.03 * view.s);
    ctx.fillStyle = '#333333'; ctx.fillRect(view.X(P[2 * A.body]) - bs, view.Z(P[2 * A.body + 1]) - bs / 1.5, 2 * bs, 2 * bs / 1.5);
    for (const [i, f] of A.feet.entries()) {
      ctx.fillStyle = (down ? down.includes(i) : stance) ? '#009E73' : '#D55E00';
      ctx.beginPath(); ctx.arc(view.X(P[2 * f]), view.Z(P[2 * f + 1]), 5, 0, 2 * Math.PI); ctx.fill();
    }
    const cx = view.X(P[2 * A.com]), cz = view.Z(P[2 * A.com + 1]);
    ctx.strokeStyle = '#D55E00'; ctx.lineWidth = 2; ctx.beginPath(); ctx.moveTo(cx - 6, cz); ctx.lineTo(cx + 6, cz); ctx.moveTo(cx, cz - 6); ctx.lineTo(cx, cz + 6); ctx.stroke();
    // legend
    ctx.font = '13px "DejaVu Sans", sans-serif'; ctx.fillStyle = '#333';
    ctx.fillText('\u25A0 body   + CoM (orange)   \u25CF foot: green in stance, orange in flight', 12, 20);
    const z = P[2 * A.body + 1];
    document.getElementById('readout').textContent =
      't = ' + (1e3 * state.t).toFixed(1) + ' ms   ' + (phaseAt(state.t) || '') + '   body x = ' + P[2 * A.body].toFixed(3) + ' m, z = ' + z.toFixed(3) + ' m';
    const slider = document.getElementById('slider');
    slider.value = Math.round(1000 * (state.t - A.t[0]) / Math.max(A.t[A.t.length - 1] - A.t[0], 1e-12));
  }
  function tick(now) {
    if (!state.playing) { state.last = null; return; }
    if (state.last !== null) {
      state.t += state.speed * (now - state.last) / 1000;
      const end = A.t[A.t.length - 1];
      if (state.t > end) state.t = document.getElementById('loop').checked ? A.t[0] : end;
      if (state.t >= end && !document.getElementById('loop').checked) setPlaying(false);
    }
    state.last = now;
    draw();
    if (state.playing) requestAnimationFrame(tick);
  }
  function setPlaying(on) {
    state.playing = on; state.last = null;
    document.getElementById('play').textContent = on ? 'Pause' : 'Play';
    if (on) requestAnimationFrame(tick);
  }
  function selfCheck() {
    const problems = [];
    let canvasInk = 0;
    if (A) {
      const d = canvas.getContext('2d').getImageData(0, 0, canvas.width, canvas.height).data;
      for (let i = 0; i < d.length; i += 4) if (d[i] < 200 || d[i + 1] < 200 || d[i + 2] < 200) ++canvasInk;
      if (canvasInk < 200) problems.push('animation canvas is blank');
    }
    const imgs = Array.from(document.querySelectorAll('figure img'));
    let good = 0;
    for (const img of imgs) {
      if (!img.complete || img.naturalWidth === 0) { problems.push(img.dataset.name + ' did not load'); continue; }
      const c = document.createElement('canvas'); c.width = 240; c.height = Math.max(1, Math.round(240 * img.naturalHeight / img.naturalWidth));
      const ctx = c.getContext('2d'); ctx.fillStyle = '#fff'; ctx.fillRect(0, 0, c.width, c.height); ctx.drawImage(img, 0, 0, c.width, c.height);
      let ink = 0;
      try { const d = ctx.getImageData(0, 0, c.width, c.height).data; for (let i = 0; i < d.length; i += 4) if (d[i] < 220 || d[i + 1] < 220 || d[i + 2] < 220) ++ink; }
      catch (e) { problems.push(img.dataset.name + ': ' + e.message); continue; }
      if (ink < 0.01 * c.width * c.height) problems.push(img.dataset.name + ' is blank'); else ++good;
    }
    const status = (problems.length ? 'fail: ' + problems.join('; ') : 'ok') +
      ' | figures ' + good + '/' + imgs.length + ' | canvas ' + (A ? canvasInk + ' px' : 'none');
    document.body.dataset.selfcheck = status;
    document.getElementById('selfcheck').textContent = 'self-check: ' + status;
  }
  window.addEventListener('load', function () {
    if (A) {
      document.getElementById('camera').value = A.follow ? 'robot' : 'jump';
      state.t = A.t[0]; draw();
      document.getElementById('play').addEventListener('click', () => setPlaying(!state.playing));
      document.getElementById('slider').addEventListener('input', e => {
        setPlaying(false); state.t = A.t[0] + (e.target.value / 1000) * (A.t[A.t.length - 1] - A.t[0]); draw(); });
      document.getElementById('speed').addEventListener('change', e => { state.speed = parseFloat(e.target.value); });
      document.getElementById('camera').addEventListener('change', () => draw());
    }
    const imgs = Array.from(document.querySelectorAll('figure img'));
    Promise.all(imgs.map(i => i.decode().catch(() => null))).then(() => {
      selfCheck();
      if (A && !/[?&]paused/.test(location.search)) setPlaying(true);
    });
  });
})();
)JS";

}  // namespace

std::string renderPage(const PageContent& page) {
  std::string html = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
                     "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
                     "<title>" +
                     page.title + "</title>\n<style>" + kStyle + "</style>\n</head>\n<body>\n";
  html += "<h1>" + page.title + "</h1>\n<p class=\"sub\">" + page.subtitle + "</p>\n";
  html += "<h2>Summary</h2>\n" + page.summary;
  if (page.animation_json != "null") {
    html += "<h2>Animation</h2>\n<div class=\"player\">\n"
            "<canvas id=\"anim\" width=\"900\" height=\"560\"></canvas>\n<div class=\"controls\">"
            "<button id=\"play\" type=\"button\">Play</button>"
            "<input id=\"slider\" type=\"range\" min=\"0\" max=\"1000\" value=\"0\" "
            "aria-label=\"time\">"
            "<label>speed <select id=\"speed\"><option value=\"0.05\">0.05×</option>"
            "<option value=\"0.1\">0.1×</option><option value=\"0.25\" selected>0.25×</option>"
            "<option value=\"0.5\">0.5×</option><option value=\"1\">1× (real "
            "time)</option></select></label>"
            "<label>view <select id=\"camera\"><option value=\"jump\" selected>whole jump</option>"
            "<option value=\"robot\">follow the robot</option></select></label>"
            "<label><input id=\"loop\" type=\"checkbox\" checked> loop</label>"
            "<span id=\"readout\"></span></div>\n</div>\n";
  }
  if (!page.figures.empty()) {
    html += "<h2>Figures</h2>\n<div class=\"figures\">\n";
    for (const PageFigure& f : page.figures) {
      html += fmt::format("<figure id=\"fig-{0}\"><h3>{1}</h3><img data-name=\"{0}\" alt=\"{1}\" "
                          "width=\"{2}\" height=\"{3}\" src=\"{4}\"><figcaption>{5} <span "
                          "class=\"files\">Files: <a href=\"figures/{0}.svg\">{0}.svg</a>{6}</span>"
                          "</figcaption></figure>\n",
                          f.name, f.title, f.width, f.height, f.data_uri, f.caption,
                          f.png ? fmt::format(", <a href=\"figures/{0}.png\">{0}.png</a>", f.name)
                                : "");
    }
    html += "</div>\n";
  }
  if (!page.notes.empty()) {
    html += "<h2>Not shown</h2>\n<ul class=\"notes\">\n";
    for (const std::string& n : page.notes) html += "<li>" + n + "</li>\n";
    html += "</ul>\n";
  }
  html += "<footer>Written by jumpopt report. Self-contained: works offline. "
          "<span id=\"selfcheck\"></span></footer>\n";
  html += "<script type=\"application/json\" id=\"animation-data\">" + page.animation_json +
          "</script>\n";
  html += std::string("<script>") + kScript + "</script>\n</body>\n</html>\n";
  return html;
}

}  // namespace jumpopt::report
