"""An interactive 3-D view of a layout as ONE self-contained HTML file (no network at view time).

:func:`layout_html` builds the page as a string; it does not import matplotlib and writes nothing. The
page draws with its own inline JavaScript on a 2-D canvas (a perspective projection of the body frame,
painter's order far to near): the mount as a wireframe (sphere, cube, board outline, cylinder where the
layout meta records it, otherwise the bounding sphere |r| = max |r_i|), each mounting point as a dot,
each sensing axis as an arrow of 0.45 a with the sensor's name at its tip, and the body axes x, y, z.
Depth is shaded: what is behind the centre is faded, and the mount's hidden half is dashed, so front and
back read apart. Drag (mouse or touch) rotates, the wheel zooms, double-click or the buttons reset to
the standard views; hovering a dot lists its sensors with position [mm] and axes.

The page is silent in the console when all goes well; after drawing it sets
``document.body.dataset.drawn`` to the number of sensors drawn (tests read it with ``--dump-dom``).
"""

from __future__ import annotations

import html
import json
import math

import numpy as np

from . import mount_of, parts_of

__all__ = ["layout_html", "SENSOR_RGB", "AXIS_RGB"]

#: fill colour of the mounting-point dots (tests look for it in screenshots)
SENSOR_RGB = (214, 39, 40)
#: colour of the sensing-axis arrows
AXIS_RGB = (31, 119, 180)
#: arrow length / a
ARROW = 0.45


def _mm(x: float) -> str:
    """A length [mm] for labels: 4 significant digits."""
    return f"{x:.4g}"


def _view_data(layout) -> dict:
    """The numbers the page draws, in millimetres."""
    a_mm = layout.size * 1e3
    pos = layout.positions * 1e3
    s = max(layout.size, layout.bounding_radius) * 1e3
    mount = mount_of(layout)
    if mount is None:
        r = layout.bounding_radius * 1e3 or a_mm
        mount_js = {"kind": "sphere", "r": r, "label": f"bounding sphere |r| = {_mm(r)} mm (no mount recorded)"}
    else:
        kind = mount["mount"]
        a = mount["size"] * 1e3
        how = " (inferred from the positions)" if mount.get("inferred") else ""
        if kind == "cube":
            mount_js = {"kind": "cube", "a": a, "label": f"cube, half-side {_mm(a)} mm{how}"}
        elif kind == "plane":
            b = mount.get("half_width", mount["size"]) * 1e3
            mount_js = {"kind": "board", "a": a, "b": b, "label": f"board {_mm(2 * a)} x {_mm(2 * b)} mm, z = 0{how}"}
        elif kind == "cylinder":
            h = mount["height"] * 1e3
            mount_js = {"kind": "cylinder", "r": a, "h": h,
                        "label": f"cylinder, radius {_mm(a)} mm, height {_mm(h)} mm{how}"}
        elif kind == "sphere":
            mount_js = {"kind": "sphere", "r": a, "label": f"sphere, radius {_mm(a)} mm{how}"}
        else:  # candidate sites or another mount: the bounding sphere
            r = layout.bounding_radius * 1e3 or a_mm
            mount_js = {"kind": "sphere", "r": r, "label": f"{kind}: bounding sphere |r| = {_mm(r)} mm"}
    # one dot per distinct point (sensors of a package share it)
    points: list[dict] = []
    key_of: dict[tuple, int] = {}
    part_of = {i: name for name, idx in parts_of(layout) for i in idx}
    tol = 1e-9 * s
    for i, p in enumerate(pos):
        key = tuple(np.round(p / max(tol, 1e-300)).astype(np.int64).tolist())
        if key not in key_of:
            key_of[key] = len(points)
            points.append({"p": [float(x) for x in p], "sensors": []})
        points[key_of[key]]["sensors"].append(i)
    sensors = [{"name": nm, "p": [float(x) for x in p], "u": [float(x) for x in u], "part": part_of[i]}
               for i, (nm, p, u) in enumerate(zip(layout.names, pos, layout.axes, strict=True))]
    m = mount_js
    reach = {"sphere": lambda: m["r"], "cube": lambda: math.sqrt(3) * m["a"],
             "board": lambda: math.hypot(m["a"], m["b"]), "cylinder": lambda: math.hypot(m["r"], m["h"] / 2)}
    extent = max(s, reach[m["kind"]]())
    return {"name": layout.name, "n": layout.n, "a": a_mm, "arrow": ARROW * a_mm, "extent": extent,
            "mount": mount_js, "points": points, "sensors": sensors,
            "sensor_rgb": list(SENSOR_RGB), "axis_rgb": list(AXIS_RGB)}


def layout_html(layout, *, title: str | None = None) -> str:
    """The interactive 3-D view of ``layout`` as one self-contained HTML page.

    Parameters
    ----------
    layout : Layout
        Positions [m] and unit axes; the mount is read from its meta (:func:`layout_opt.export.mount_of`).
    title : str, optional
        Page heading (default: the layout name, N and a).

    Returns
    -------
    str
        The HTML text (UTF-8), no external resources.
    """
    data = _view_data(layout)
    n_parts = len(parts_of(layout))
    heading = title or (f"{layout.name}: N = {layout.n} single-axis accelerometers in {n_parts} parts, "
                        f"a = {_mm(data['a'])} mm")
    # JSON inside <script>: "</" would end the element, so escape the slash
    payload = json.dumps(data, allow_nan=False).replace("</", "<\\/")
    if not all(math.isfinite(x) for s in data["sensors"] for x in s["p"] + s["u"]):
        raise ValueError("non-finite position or axis")
    rs, gs, bs = SENSOR_RGB
    ra, ga, ba = AXIS_RGB
    return (_PAGE.replace("__TITLE__", html.escape(heading))
            .replace("__MOUNT__", html.escape(data["mount"]["label"]))
            .replace("__SENSOR_CSS__", f"rgb({rs},{gs},{bs})")
            .replace("__AXIS_CSS__", f"rgb({ra},{ga},{ba})")
            .replace("__DATA__", payload))


_PAGE = r"""<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>__TITLE__</title>
<style>
  html, body { margin: 0; height: 100%; overflow: hidden; background: #fff; color: #222;
               font: 13px/1.35 system-ui, sans-serif; }
  #bar { position: absolute; left: 0; right: 0; top: 0; padding: 6px 10px; background: rgba(255,255,255,0.85);
         border-bottom: 1px solid #ddd; z-index: 2; }
  #bar h1 { font-size: 14px; margin: 0 0 2px 0; }
  #bar .legend span { margin-right: 14px; white-space: nowrap; }
  #bar button { font: inherit; margin: 3px 4px 0 0; padding: 1px 8px; }
  .dot { display: inline-block; width: 10px; height: 10px; border-radius: 50%; background: __SENSOR_CSS__;
         vertical-align: middle; }
  .arr { display: inline-block; width: 18px; height: 2px; background: __AXIS_CSS__; vertical-align: middle; }
  #tip { position: absolute; display: none; background: #fffbe6; border: 1px solid #bbb; padding: 4px 6px;
         pointer-events: none; white-space: pre; font: 12px ui-monospace, monospace; z-index: 3; }
  canvas { display: block; touch-action: none; cursor: grab; }
</style>
</head>
<body>
<div id="bar">
  <h1>__TITLE__</h1>
  <div class="legend"><span><span class="dot"></span> mounting point</span>
    <span><span class="arr"></span> sensing axis (0.45 a)</span>
    <span>mount: __MOUNT__</span>
    <span>faded / dashed: behind the centre</span></div>
  <div><button data-view="iso">3-D</button><button data-view="+z">top (+z)</button>
    <button data-view="-z">bottom (-z)</button><button data-view="+x">+x</button>
    <button data-view="+y">+y</button><label><input type="checkbox" id="labels" checked> labels</label>
    <span style="color:#777"> drag: rotate, wheel: zoom, double-click: reset</span></div>
</div>
<div id="tip"></div>
<canvas id="view"></canvas>
<script>
"use strict";
(function () {
  const D = __DATA__;
  const canvas = document.getElementById("view");
  const ctx = canvas.getContext("2d");
  const tip = document.getElementById("tip");
  const bar = document.getElementById("bar");
  const showLabels = document.getElementById("labels");
  const SRGB = D.sensor_rgb, ARGB = D.axis_rgb;

  // --- small vector algebra (3-vectors as arrays) ---
  const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  const norm = (a) => { const l = Math.hypot(a[0], a[1], a[2]) || 1; return [a[0] / l, a[1] / l, a[2] / l]; };
  const add = (a, b, s) => [a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]];

  // The view is a rotation R (rows: screen right, screen up, towards the viewer) of the body frame.
  function viewFrom(dir, up) {
    const d = norm(dir);
    let r = cross(up, d);
    if (Math.hypot(r[0], r[1], r[2]) < 1e-9) r = cross([0, 1, 0], d);
    r = norm(r);
    return [r, cross(d, r), d];
  }
  const VIEWS = {
    "iso": () => viewFrom([Math.cos(-1.05) * 0.9, Math.sin(-1.05) * 0.9, 0.45], [0, 0, 1]),
    "+z": () => viewFrom([0, 0, 1], [0, 1, 0]),
    "-z": () => viewFrom([0, 0, -1], [0, 1, 0]),
    "+x": () => viewFrom([1, 0, 0], [0, 0, 1]),
    "+y": () => viewFrom([0, 1, 0], [0, 0, 1]),
  };
  let R = VIEWS.iso();
  let zoom = 1;

  let W = 0, H = 0;
  function resize() {
    const dpr = window.devicePixelRatio || 1;
    const barH = bar.offsetHeight;
    W = window.innerWidth; H = Math.max(window.innerHeight - barH, 100);
    canvas.style.marginTop = barH + "px";
    canvas.width = Math.round(W * dpr); canvas.height = Math.round(H * dpr);
    canvas.style.width = W + "px"; canvas.style.height = H + "px";
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  }

  // project a body point [mm]: screen x, y [px], depth (towards viewer, mm) and perspective factor
  const E = D.extent * 1.25 + D.arrow;
  function project(p) {
    const v = [dot(R[0], p), dot(R[1], p), dot(R[2], p)];
    const f = 5 * E / (5 * E - v[2]);
    const s = zoom * 0.46 * Math.min(W, H) / E * f;
    return { x: W / 2 + s * v[0], y: H / 2 - s * v[1], z: v[2], f: f };
  }
  // depth cue t in [0, 1]: 0 far, 1 near
  const shade = (z) => Math.max(0, Math.min(1, 0.5 + z / (2 * E)));
  const rgba = (c, a) => "rgba(" + c[0] + "," + c[1] + "," + c[2] + "," + a.toFixed(3) + ")";

  // --- the scene: mount segments, body axes, arrows, dots, labels ---
  function mountSegments() {
    const m = D.mount, segs = [];
    const poly = (pts, closed) => {
      for (let i = 0; i + 1 < pts.length; i++) segs.push([pts[i], pts[i + 1]]);
      if (closed) segs.push([pts[pts.length - 1], pts[0]]);
    };
    const K = 48;
    if (m.kind === "sphere") {
      for (let lat = -60; lat <= 60; lat += 30) {
        const pts = [], z = m.r * Math.sin(lat * Math.PI / 180), rr = m.r * Math.cos(lat * Math.PI / 180);
        for (let k = 0; k < K; k++) {
          const t = 2 * Math.PI * k / K;
          pts.push([rr * Math.cos(t), rr * Math.sin(t), z]);
        }
        poly(pts, true);
      }
      for (let lon = 0; lon < 180; lon += 30) {
        const pts = [], c = Math.cos(lon * Math.PI / 180), s = Math.sin(lon * Math.PI / 180);
        for (let k = 0; k < K; k++) { const t = 2 * Math.PI * k / K;
          pts.push([m.r * Math.cos(t) * c, m.r * Math.cos(t) * s, m.r * Math.sin(t)]); }
        poly(pts, true);
      }
    } else if (m.kind === "cube") {
      const a = m.a;
      for (let k = 0; k < 3; k++) for (const s1 of [-1, 1]) for (const s2 of [-1, 1]) {
        const i = (k + 1) % 3, j = (k + 2) % 3, pts = [];
        for (let q = 0; q <= 8; q++) {
          const p = [0, 0, 0];
          p[k] = a * (-1 + q / 4); p[i] = s1 * a; p[j] = s2 * a;
          pts.push(p);
        }
        poly(pts, false);
      }
    } else if (m.kind === "board") {
      const a = m.a, b = m.b, pts = [];
      for (let q = 0; q < 8; q++) pts.push([-a + 2 * a * q / 8, -b, 0]);
      for (let q = 0; q < 8; q++) pts.push([a, -b + 2 * b * q / 8, 0]);
      for (let q = 0; q < 8; q++) pts.push([a - 2 * a * q / 8, b, 0]);
      for (let q = 0; q < 8; q++) pts.push([-a, b - 2 * b * q / 8, 0]);
      poly(pts, true);
    } else if (m.kind === "cylinder") {
      for (const z of [-m.h / 2, m.h / 2]) {
        const pts = [];
        for (let k = 0; k < K; k++) {
          const t = 2 * Math.PI * k / K;
          pts.push([m.r * Math.cos(t), m.r * Math.sin(t), z]);
        }
        poly(pts, true);
      }
      for (let k = 0; k < 8; k++) {
        const t = 2 * Math.PI * k / 8, pts = [];
        for (let q = 0; q <= 6; q++) pts.push([m.r * Math.cos(t), m.r * Math.sin(t), -m.h / 2 + m.h * q / 6]);
        poly(pts, false);
      }
    }
    return segs;
  }
  const MOUNT = mountSegments();

  function draw() {
    ctx.clearRect(0, 0, W, H);
    ctx.fillStyle = "#fff"; ctx.fillRect(0, 0, W, H);
    const items = [];  // {z, paint()}
    // mount: faded and dashed behind the centre plane
    for (const [p, q] of MOUNT) {
      const a = project(p), b = project(q), z = (a.z + b.z) / 2, t = shade(z);
      items.push({ z: z - 1e6, paint: () => {
        ctx.setLineDash(z < 0 ? [3, 4] : []);
        ctx.strokeStyle = rgba([120, 120, 120], 0.18 + 0.5 * t);
        ctx.lineWidth = 1;
        ctx.beginPath(); ctx.moveTo(a.x, a.y); ctx.lineTo(b.x, b.y); ctx.stroke();
        ctx.setLineDash([]);
      } });
    }
    if (D.mount.kind === "sphere") {  // the outline (silhouette) of the sphere
      const c = project([0, 0, 0]), s = zoom * 0.46 * Math.min(W, H) / E * D.mount.r;
      items.push({ z: -2e6, paint: () => {
        ctx.strokeStyle = "rgba(120,120,120,0.55)"; ctx.lineWidth = 1.2;
        ctx.beginPath(); ctx.arc(c.x, c.y, s, 0, 2 * Math.PI); ctx.stroke();
      } });
    }
    // body axes x, y, z from the origin
    const L = 0.3 * D.extent;
    [["x", [1, 0, 0]], ["y", [0, 1, 0]], ["z", [0, 0, 1]]].forEach(([nm, e]) => {
      const o = project([0, 0, 0]), q = project(add([0, 0, 0], e, L)), z = q.z, t = shade(z);
      items.push({ z: z, paint: () => {
        ctx.strokeStyle = rgba([60, 60, 60], 0.3 + 0.6 * t); ctx.lineWidth = 1;
        ctx.beginPath(); ctx.moveTo(o.x, o.y); ctx.lineTo(q.x, q.y); ctx.stroke();
        ctx.fillStyle = rgba([60, 60, 60], 0.4 + 0.6 * t); ctx.font = "italic 12px serif";
        ctx.fillText(nm, q.x + 3, q.y - 3);
      } });
    });
    // arrows and dots
    const labels = [];
    for (const s of D.sensors) {
      const a = project(s.p), tipP = add(s.p, s.u, D.arrow), b = project(tipP);
      const z = (a.z + b.z) / 2, t = shade(z);
      items.push({ z: z, paint: () => {
        const col = rgba(ARGB, 0.25 + 0.75 * t);
        ctx.strokeStyle = col; ctx.fillStyle = col; ctx.lineWidth = 1 + 1.5 * t;
        ctx.beginPath(); ctx.moveTo(a.x, a.y); ctx.lineTo(b.x, b.y); ctx.stroke();
        const dx = b.x - a.x, dy = b.y - a.y, l = Math.hypot(dx, dy);
        if (l > 2) {
          const ux = dx / l, uy = dy / l, h = Math.min(9, 0.35 * l);
          ctx.beginPath(); ctx.moveTo(b.x, b.y);
          ctx.lineTo(b.x - h * ux + 0.45 * h * uy, b.y - h * uy - 0.45 * h * ux);
          ctx.lineTo(b.x - h * ux - 0.45 * h * uy, b.y - h * uy + 0.45 * h * ux);
          ctx.closePath(); ctx.fill();
        }
      } });
      const lp = project(add(s.p, s.u, D.arrow * 1.18));
      labels.push({ x: lp.x, y: lp.y, z: lp.z, text: s.name });
    }
    const hits = [];
    for (const pt of D.points) {
      const a = project(pt.p), t = shade(a.z), r = 3 + 3.5 * a.f * (0.6 + 0.4 * t);
      hits.push({ x: a.x, y: a.y, r: r, pt: pt });
      items.push({ z: a.z + 1e-6, paint: () => {
        ctx.fillStyle = rgba(SRGB, 0.3 + 0.7 * t);
        ctx.strokeStyle = "rgba(255,255,255,0.9)"; ctx.lineWidth = 1.2;
        ctx.beginPath(); ctx.arc(a.x, a.y, r, 0, 2 * Math.PI); ctx.fill(); ctx.stroke();
      } });
    }
    items.sort((p, q) => p.z - q.z);
    for (const it of items) it.paint();
    // labels last, near first, each nudged off the ones already placed (no collisions)
    if (showLabels.checked) {
      ctx.font = "12px system-ui, sans-serif";
      const placed = [];
      labels.sort((p, q) => q.z - p.z);
      for (const lb of labels) {
        const w = ctx.measureText(lb.text).width + 4, h = 14;
        let x = lb.x - w / 2, y = lb.y - h / 2, ok = false;
        const tries = [[0, 0], [0, -h], [0, h], [w * 0.6, 0], [-w * 0.6, 0], [0, -2 * h], [0, 2 * h],
                       [w * 0.6, -h], [-w * 0.6, h], [w * 0.6, h], [-w * 0.6, -h]];
        for (const [dx, dy] of tries) {
          const bx = lb.x - w / 2 + dx, by = lb.y - h / 2 + dy;
          if (!placed.some((p) => bx < p.x + p.w && p.x < bx + w && by < p.y + p.h && p.y < by + h)) {
            x = bx; y = by; ok = true; break;
          }
        }
        placed.push({ x: x, y: y, w: w, h: h });
        const t = shade(lb.z);
        ctx.fillStyle = "rgba(255,255,255," + (ok ? 0.7 : 0.4) + ")";
        ctx.fillRect(x, y, w, h);
        ctx.fillStyle = rgba([20, 40, 80], 0.35 + 0.65 * t);
        ctx.fillText(lb.text, x + 2, y + h - 3);
      }
    }
    draw.hits = hits;
  }

  // --- interaction ---
  let drag = null;
  canvas.addEventListener("pointerdown", (e) => {
    drag = { x: e.clientX, y: e.clientY };
    try { canvas.setPointerCapture(e.pointerId); } catch (err) { /* a synthetic pointer: no capture */ }
    canvas.style.cursor = "grabbing";
  });
  canvas.addEventListener("pointerup", (e) => { drag = null; canvas.style.cursor = "grab"; });
  canvas.addEventListener("pointermove", (e) => {
    if (drag) {
      const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
      drag = { x: e.clientX, y: e.clientY };
      const l = Math.hypot(dx, dy);
      if (l > 0) {
        // screen-frame axis perpendicular to the drag, in the screen plane
        const k = [dy / l, dx / l, 0];
        const axis = [0, 1, 2].map((j) => R[0][j] * k[0] + R[1][j] * k[1] + R[2][j] * k[2]);
        rotateBody(axis, -l * 0.01);  // the scene turns with the pointer
        draw();
      }
      tip.style.display = "none";
      return;
    }
    hover(e);
  });
  function rotateBody(axisBody, angle) {
    // R <- R Rot(k, -angle): the rows of R (screen axes in the body frame) turn by angle about k, so
    // the scene turns by -angle about k as seen on screen
    const k = norm(axisBody), c = Math.cos(angle), s = Math.sin(angle);
    const rot = (v) => {  // Rodrigues: v cos + (k x v) sin + k (k.v)(1 - cos)
      const kv = cross(k, v), d = dot(k, v);
      return [v[0] * c + kv[0] * s + k[0] * d * (1 - c), v[1] * c + kv[1] * s + k[1] * d * (1 - c),
              v[2] * c + kv[2] * s + k[2] * d * (1 - c)];
    };
    const r0 = norm(rot(R[0])), r2 = norm(rot(R[2]));
    R = [r0, cross(r2, r0), r2];
  }
  canvas.addEventListener("wheel", (e) => { e.preventDefault();
    zoom = Math.max(0.2, Math.min(8, zoom * Math.exp(-e.deltaY * 0.001))); draw(); }, { passive: false });
  canvas.addEventListener("dblclick", () => { R = VIEWS.iso(); zoom = 1; draw(); });
  for (const b of document.querySelectorAll("button[data-view]"))
    b.addEventListener("click", () => { R = VIEWS[b.dataset.view](); draw(); });
  showLabels.addEventListener("change", draw);
  window.addEventListener("resize", () => { resize(); draw(); });

  const fmt = (x) => (Math.abs(x) < 5e-7 ? 0 : x).toFixed(3);
  function hover(e) {
    const rect = canvas.getBoundingClientRect(), mx = e.clientX - rect.left, my = e.clientY - rect.top;
    let best = null, bd = 1e9;
    for (const h of draw.hits || []) {
      const d = Math.hypot(h.x - mx, h.y - my);
      if (d <= h.r + 4 && d < bd) { best = h; bd = d; }
    }
    if (!best) { tip.style.display = "none"; return; }
    const p = best.pt.p;
    const lines = ["(" + p.map(fmt).join(", ") + ") mm"];
    for (const i of best.pt.sensors) {
      const s = D.sensors[i];
      const u = s.u.map((x) => (Math.abs(x) < 5e-5 ? 0 : x).toFixed(4));
      lines.push(s.name + " [" + s.part + "]  axis (" + u.join(", ") + ")");
    }
    tip.textContent = lines.join("\n");
    tip.style.left = (e.clientX + 14) + "px"; tip.style.top = (e.clientY + 10) + "px";
    tip.style.display = "block";
  }

  resize();
  draw();
  document.body.dataset.drawn = String(D.sensors.length);
})();
</script>
</body>
</html>
"""
