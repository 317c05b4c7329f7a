"""Schematic of a beam model (``system.metadata["frame"]``): members as beams at their real
geometry, supports as symbols (clamped: hatched block, pinned: triangle, roller: triangle on
wheels, sliding: guide), point masses as squares and springs/dampers between node dofs — an
inline SVG the report animates with the selected mode shape (:data:`FRAME_JS`), as the lumped
schematic does.  Layout only: positions come from the model, mode shapes from the modal
analysis; every name is escaped."""

from __future__ import annotations

import numpy as np

from ..plotting.continuous import frame_geometry
from .html import escape

SUPPORT_MARK = {"clamped": "▮", "pinned": "▲", "roller": "●", "sliding": "▭"}
#: Largest node motion of an animated mode, as a fraction of the drawing width.
MODE_AMPLITUDE = 0.08
PAD = 48.0


def is_frame(system) -> bool:
    return isinstance(system.metadata, dict) and "frame" in system.metadata


def support_kind(held: set) -> str:
    """clamped (every dof held), pinned (translations), roller (one translation), sliding (a
    rotation and a translation held, the other translation free)."""
    trans = {d for d in held if d.startswith("u")}
    rot = {d for d in held if d.startswith("r")}
    if trans >= {"ux", "uy"} and rot:
        return "clamped"
    if trans >= {"ux", "uy"}:
        return "pinned"
    return "sliding" if rot and trans else "roller"


class _Screen:
    """Model (x, y) in m → SVG px (y up on the page)."""

    def __init__(self, pos, width):
        pts = np.array(list(pos.values()), dtype=float)
        self.x0, self.y0 = pts[:, 0].min(), pts[:, 1].min()
        span = max(np.ptp(pts[:, 0]), np.ptp(pts[:, 1]), 1e-9)
        self.s = (width - 2 * PAD) / span
        self.width = width
        self.height = np.ptp(pts[:, 1]) * self.s + 2 * PAD + 24 + MODE_AMPLITUDE * width

    def __call__(self, p):
        return PAD + (p[0] - self.x0) * self.s, self.height - PAD - 24 - 0.5 * MODE_AMPLITUDE * self.width \
            - (p[1] - self.y0) * self.s


def _held(frame) -> dict:
    held = {}
    for dof in frame.get("supports", {}):
        node, d = dof.rsplit(".", 1)
        held.setdefault(node, set()).add(d)
    return held


def _support_svg(kind: str, x: float, y: float) -> str:
    hatch = "".join(f'<line x1="{x - 14 + 6 * i:.1f}" y1="{y + 14:.1f}" x2="{x - 20 + 6 * i:.1f}" y2="{y + 21:.1f}"/>'
                    for i in range(6))
    base = f'<line x1="{x - 16:.1f}" y1="{y + 14:.1f}" x2="{x + 16:.1f}" y2="{y + 14:.1f}" stroke-width="2"/>{hatch}'
    if kind == "clamped":
        body = f'<rect x="{x - 12:.1f}" y="{y:.1f}" width="24" height="14" fill="#c9b79c"/>'
    elif kind == "pinned":
        body = f'<path d="M{x:.1f},{y:.1f} L{x - 10:.1f},{y + 14:.1f} L{x + 10:.1f},{y + 14:.1f} Z" fill="#e9dfcf"/>'
    elif kind == "roller":
        body = (f'<path d="M{x:.1f},{y:.1f} L{x - 9:.1f},{y + 10:.1f} L{x + 9:.1f},{y + 10:.1f} Z" fill="#e9dfcf"/>'
                f'<circle cx="{x - 5:.1f}" cy="{y + 12:.1f}" r="2"/><circle cx="{x + 5:.1f}" cy="{y + 12:.1f}" r="2"/>')
    else:
        body = (f'<line x1="{x - 12:.1f}" y1="{y + 4:.1f}" x2="{x + 12:.1f}" y2="{y + 4:.1f}"/>'
                f'<line x1="{x - 12:.1f}" y1="{y + 10:.1f}" x2="{x + 12:.1f}" y2="{y + 10:.1f}"/>')
    return f'<g class="support {kind}" stroke="#6b4f2a" fill="none">{body}{base}</g>'


def _link(kind, name, a, b, pa, pb, offset):
    """A spring (zig-zag) or damper (pot) between two screen points, as a unit path placed by a
    transform (the animation re-places it)."""
    from .schematic import _DASHPOT, _zigzag_unit

    d = _zigzag_unit() if kind == "spring" else _DASHPOT
    color = "#1f6feb" if kind == "spring" else "#b3541e"
    dx, dy = pb[0] - pa[0], pb[1] - pa[1]
    place = (f"translate({pa[0] + offset:.1f},{pa[1]:.1f}) rotate({np.degrees(np.arctan2(-dx, dy)):.2f}) "
             f"scale(1,{max(np.hypot(dx, dy), 1.0):.1f})")
    return (f'<path class="link {kind}" d="{d}" stroke="{color}" stroke-width="1.8" fill="none" transform="{place}" '
            f'vector-effect="non-scaling-stroke" data-a="{escape(a or "")}" data-b="{escape(b or "")}" '
            f'data-pa="{pa[0]:.1f},{pa[1]:.1f}" data-pb="{pb[0]:.1f},{pb[1]:.1f}" data-offset="{offset:.1f}">'
            f"<title>{escape(name)}</title></path>")


def frame_svg(system, *, width: float = 640.0, svg_id: str = "schematic") -> str:
    """Inline SVG of the frame: one polyline per beam member through its mesh nodes, named nodes,
    supports, point masses, springs and dampers (class ``frame-schematic``; animated by
    :data:`FRAME_JS` with :func:`animation_payload`)."""
    pos, chains = frame_geometry(system)
    frame = system.metadata["frame"]
    scr = _Screen(pos, width)
    out = [f'<svg id="{escape(svg_id)}" class="frame-schematic" xmlns="http://www.w3.org/2000/svg" '
           f'viewBox="0 0 {scr.width:.0f} {scr.height:.0f}" width="{scr.width:.0f}" height="{scr.height:.0f}" '
           f'font-family="Helvetica,Arial,sans-serif" font-size="12">']
    held = _held(frame)
    on_beams = {n for _, names in chains for n in names}
    for node, dofs in held.items():
        if node in on_beams:  # a point mass off the beams held in some dofs is not a support drawn
            x, y = scr(pos[node])
            out.append(_support_svg(support_kind(dofs), x, y + 4))
    for name, names in chains:
        pts = " ".join("{:.1f},{:.1f}".format(*scr(pos[k])) for k in names)
        out.append(f'<polyline class="member" data-nodes="{escape(" ".join(names))}" points="{pts}" '
                   f'stroke="#2a3f5f" stroke-width="5" fill="none" stroke-linecap="round" stroke-linejoin="round">'
                   f"<title>{escape(name)}</title></polyline>")
    links = [("spring", a, b) for a, b, _ in frame.get("springs", [])] + \
            [("damper", a, b) for a, b, _ in frame.get("dampers", [])]
    seen = {}
    for kind, a, b in links:
        na, nb = a.rsplit(".", 1)[0], (b.rsplit(".", 1)[0] if b else None)
        if na not in pos or (nb is not None and nb not in pos):
            continue
        pa = scr(pos[na])
        pb = scr(pos[nb]) if nb is not None else (pa[0], pa[1] + 40.0)
        k = seen[(na, nb)] = seen.get((na, nb), -1) + 1
        label = f"{kind} {a}–{b or 'ground'}"
        out.append(_link(kind, label, a, b, pa, pb, (k - 0.5) * 16.0 if k or (na, nb) in _pairs(links) else 0.0))
        if nb is None:
            out.append(f'<g stroke="#444">{_ground_line(pb[0], pb[1])}</g>')
    masses = {node: m for node, m, _ in frame.get("masses", [])}
    for node, p in frame["nodes"].items():
        x, y = scr(p)
        body = (f'<rect x="{x - 9:.1f}" y="{y - 9:.1f}" width="18" height="18" rx="2" fill="#dfe8f5" stroke="#2a3f5f" '
                f'stroke-width="1.5"/>' if masses.get(node) else f'<circle cx="{x:.1f}" cy="{y:.1f}" r="3.5" fill="#2a3f5f"/>')
        label = escape(node) + (f" ({masses[node]:.3g} kg)" if masses.get(node) else "")
        out.append(f'<g class="fnode" data-node="{escape(node)}">{body}'
                   f'<text x="{x + 10:.1f}" y="{y - 10:.1f}">{label}</text></g>')
    out.append("</svg>")
    return "".join(out)


def _pairs(links):
    """Node pairs joined by more than one link (drawn side by side)."""
    count = {}
    for _, a, b in links:
        key = (a.rsplit(".", 1)[0], b.rsplit(".", 1)[0] if b else None)
        count[key] = count.get(key, 0) + 1
    return {k for k, v in count.items() if v > 1}


def _ground_line(x, y):
    return (f'<line x1="{x - 14:.1f}" y1="{y:.1f}" x2="{x + 14:.1f}" y2="{y:.1f}" stroke-width="2"/>'
            + "".join(f'<line x1="{x - 12 + 6 * i:.1f}" y1="{y:.1f}" x2="{x - 18 + 6 * i:.1f}" y2="{y + 6:.1f}"/>'
                      for i in range(5)))


def animation_payload(system, mode_shapes, frequencies_hz, *, width: float = 640.0) -> dict:
    """Per mode, the screen motion (px, y down) of every drawn node (mesh nodes included), the
    largest scaled to :data:`MODE_AMPLITUDE` × the width; and each dof's motion for the links."""
    pos, _ = frame_geometry(system)
    scr = _Screen(pos, width)
    index = {d: i for i, d in enumerate(system.dofs)}
    names = list(pos)
    phi = np.real(np.asarray(mode_shapes, dtype=float))
    rows_x = np.array([index.get(f"{k}.ux", -1) for k in names])
    rows_y = np.array([index.get(f"{k}.uy", -1) for k in names])
    shapes = []
    for j in range(phi.shape[1] if phi.ndim == 2 else 0):
        v = phi[:, j]
        dx = np.where(rows_x >= 0, v[np.maximum(rows_x, 0)], 0.0)
        dy = np.where(rows_y >= 0, v[np.maximum(rows_y, 0)], 0.0)
        peak = float(np.max(np.hypot(dx, dy), initial=0.0))
        f = MODE_AMPLITUDE * width / peak if peak > 1e-300 else 0.0
        shapes.append([[round(float(a * f), 2), round(float(-b * f), 2)] for a, b in zip(dx, dy)])
    return {"nodes": names, "base": [[round(c, 1) for c in scr(pos[k])] for k in names], "shapes": shapes,
            "freqs": [float(x) for x in frequencies_hz]}


#: Moves the mesh nodes by the selected mode (sin of time), re-draws members, named nodes and links.
FRAME_JS = r"""
(function () {
  document.querySelectorAll('svg.frame-schematic').forEach(function (svg) {
    var data = document.getElementById(svg.id + '-modes');
    if (!data) return;
    var P = JSON.parse(data.textContent), at = {};
    P.nodes.forEach(function (n, i) { at[n] = i; });
    var members = Array.prototype.map.call(svg.querySelectorAll('.member'), function (el) {
      return {el: el, idx: el.dataset.nodes.split(' ').map(function (n) { return at[n]; })};
    });
    var nodes = Array.prototype.map.call(svg.querySelectorAll('.fnode'), function (el) {
      return {el: el, i: at[el.dataset.node]};
    });
    var links = Array.prototype.map.call(svg.querySelectorAll('.link'), function (el) {
      var pa = el.dataset.pa.split(',').map(parseFloat), pb = el.dataset.pb.split(',').map(parseFloat);
      var na = el.dataset.a.split('.').slice(0, -1).join('.'), nb = el.dataset.b.split('.').slice(0, -1).join('.');
      return {el: el, pa: pa, pb: pb, ia: at[na], ib: nb ? at[nb] : undefined, off: parseFloat(el.dataset.offset)};
    });
    var state = {mode: 0, t0: performance.now(), running: false, frames: 0};
    function xy(i, s) {
      var b = P.base[i], d = (P.shapes[state.mode] || [])[i] || [0, 0];
      return [b[0] + s * d[0], b[1] + s * d[1]];
    }
    function draw(s) {
      members.forEach(function (m) {
        m.el.setAttribute('points', m.idx.map(function (i) { var p = xy(i, s); return p[0].toFixed(1) + ',' + p[1].toFixed(1); }).join(' '));
      });
      nodes.forEach(function (n) {
        if (n.i === undefined) return;
        var p = xy(n.i, s), b = P.base[n.i];
        n.el.setAttribute('transform', 'translate(' + (p[0] - b[0]).toFixed(2) + ',' + (p[1] - b[1]).toFixed(2) + ')');
      });
      links.forEach(function (l) {
        var A = l.ia === undefined ? l.pa : xy(l.ia, s), B = l.ib === undefined ? l.pb : xy(l.ib, s);
        var dx = B[0] - A[0], dy = B[1] - A[1], L = Math.sqrt(dx * dx + dy * dy) || 1;
        var ang = Math.atan2(-dx, dy) * 57.29578;
        l.el.setAttribute('transform', 'translate(' + (A[0] + l.off) + ',' + A[1] + ') rotate(' + ang + ') scale(1,' + L + ')');
      });
    }
    function frame(now) {
      if (!state.running) return;
      draw(Math.sin(2 * Math.PI * (now - state.t0) / 1600));
      state.frames++;
      requestAnimationFrame(frame);
    }
    draw(0);
    var anim = {state: state, draw: draw,
                start: function () { if (!P.shapes.length || state.running) return; state.running = true; requestAnimationFrame(frame); },
                stop: function () { state.running = false; },
                select: function (k) { state.mode = k; }};
    window.vibrolabAnimations = window.vibrolabAnimations || {};
    window.vibrolabAnimations[svg.id] = anim;
    var sel = document.getElementById(svg.id + '-select');
    if (sel) sel.addEventListener('change', function () { anim.select(parseInt(sel.value, 10)); });
    var btn = document.getElementById(svg.id + '-toggle');
    if (btn) btn.addEventListener('click', function () {
      if (state.running) { anim.stop(); btn.textContent = 'Play'; } else { anim.start(); btn.textContent = 'Pause'; }
    });
    anim.start();
  });
})();
"""


def figure(system):
    """The undeformed frame drawn with matplotlib (the Markdown report's schematic)."""
    from matplotlib.figure import Figure

    from ..plotting.text import plain

    pos, chains = frame_geometry(system)
    fig = Figure(figsize=(6.0, 4.0))
    ax = fig.add_subplot()
    for _, names in chains:
        xy = np.array([pos[k] for k in names])
        ax.plot(xy[:, 0], xy[:, 1], color="#2a3f5f", lw=3)
    for node, p in system.metadata["frame"]["nodes"].items():
        ax.plot([p[0]], [p[1]], "o", color="#2a3f5f", ms=4)
        ax.annotate(plain(node), (p[0], p[1]), xytext=(5, 5), textcoords="offset points", fontsize=8)
    ax.set_aspect("equal")
    ax.axis("off")
    return fig
