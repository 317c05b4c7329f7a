"""The rotor report's whirl animation: every mode in a small 3-D view (oblique projection).

The page carries, in ``<script type="application/json" id="rotor-modes">``, the axial node
positions and for each mode the x and y phasors of every node (already scaled for display by
the report).  The script draws, per mode, the undeformed axis, each node's whirl ellipse
(x, y) = Re((X, Y)·e^{iθ}) and the deflected shaft line through the nodes at the current θ,
with θ advancing in time, so a forward mode turns with the spin (x toward y) and a backward
one against it.  Projection: z to the right, x up, y receding at 30° (cabinet, half scale).
Text comes in as data and is set with ``textContent`` (never parsed as markup).
"""

ROTOR_ANIMATION_JS = r"""
(function () {
  var holder = document.getElementById('rotor-modes');
  var grid = document.getElementById('rotor-orbits');
  if (!holder || !grid) return;
  var data = JSON.parse(holder.textContent);
  var NS = 'http://www.w3.org/2000/svg';
  var W = 360, H = 210, PAD = 28, AMP = 46, DEPTH = 0.5, ANG = Math.PI / 6;
  var zmax = data.z[data.z.length - 1] || 1;
  var state = {frames: 0, theta: 0, running: true, views: []};
  window.vibrolabAnimations = window.vibrolabAnimations || {};
  window.vibrolabAnimations.rotorOrbit = {state: state};
  function project(z, x, y) {
    var sx = PAD + (W - 2 * PAD - 40) * z / zmax + DEPTH * AMP * y * Math.cos(ANG);
    var sy = H / 2 - AMP * x - DEPTH * AMP * y * Math.sin(ANG);
    return [sx, sy];
  }
  function el(name, attrs, parent) {
    var e = document.createElementNS(NS, name);
    for (var k in attrs) e.setAttribute(k, attrs[k]);
    if (parent) parent.appendChild(e);
    return e;
  }
  function pts(list) { return list.map(function (p) { return p[0].toFixed(2) + ',' + p[1].toFixed(2); }).join(' '); }
  data.modes.forEach(function (m, j) {
    var box = document.createElement('div');
    box.className = 'orbit';
    var svg = el('svg', {viewBox: '0 0 ' + W + ' ' + H, width: W, height: H, 'class': 'rotor-orbit',
                         'data-mode': j}, box);
    var colour = m.whirl === 'forward' ? '#1f6feb' : (m.whirl === 'backward' ? '#cf222e' : '#6e7781');
    el('polyline', {points: pts([project(0, 0, 0), project(zmax, 0, 0)]), stroke: '#8c959f',
                    'stroke-dasharray': '4 3', fill: 'none'}, svg);
    var o = project(0, 0, 0), ax = [[project(0.12 * zmax, 0, 0), 'z'], [project(0, 0.5, 0), 'x'],
                                    [project(0, 0, 0.9), 'y']];
    ax.forEach(function (a) {
      el('line', {x1: o[0], y1: o[1], x2: a[0][0], y2: a[0][1], stroke: '#57606a', 'stroke-width': 0.8}, svg);
      var t = el('text', {x: a[0][0] + 2, y: a[0][1] - 2, 'font-size': 9, fill: '#57606a'}, svg);
      t.textContent = a[1];
    });
    for (var i = 0; i < data.z.length; i++) {
      var ring = [];
      for (var k = 0; k <= 48; k++) {
        var th = 2 * Math.PI * k / 48, c = Math.cos(th), s = Math.sin(th);
        ring.push(project(data.z[i], m.xr[i] * c - m.xi[i] * s, m.yr[i] * c - m.yi[i] * s));
      }
      el('polyline', {points: pts(ring), stroke: colour, 'stroke-opacity': 0.35, fill: 'none', 'stroke-width': 0.8}, svg);
    }
    var line = el('polyline', {stroke: colour, fill: 'none', 'stroke-width': 2, 'class': 'deflected'}, svg);
    var dots = data.z.map(function () { return el('circle', {r: 2.2, fill: colour}, svg); });
    var title = el('text', {x: 6, y: 13, 'font-size': 11, fill: '#1d2430'}, svg);
    title.textContent = m.label;
    var tag = el('text', {x: W - 6, y: H - 8, 'font-size': 11, 'text-anchor': 'end', fill: colour,
                          'font-weight': 'bold'}, svg);
    tag.textContent = m.whirl + ' whirl';
    grid.appendChild(box);
    state.views.push({m: m, line: line, dots: dots});
  });
  function draw() {
    var c = Math.cos(state.theta), s = Math.sin(state.theta);
    state.views.forEach(function (v) {
      var m = v.m, p = [];
      for (var i = 0; i < data.z.length; i++) {
        var q = project(data.z[i], m.xr[i] * c - m.xi[i] * s, m.yr[i] * c - m.yi[i] * s);
        p.push(q);
        v.dots[i].setAttribute('cx', q[0].toFixed(2));
        v.dots[i].setAttribute('cy', q[1].toFixed(2));
      }
      v.line.setAttribute('points', pts(p));
    });
  }
  var last = null;
  function tick(t) {
    if (last !== null && state.running) state.theta += 2 * Math.PI * (t - last) / 1600;
    last = t;
    if (state.running) { draw(); state.frames += 1; }
    window.requestAnimationFrame(tick);
  }
  var button = document.getElementById('rotor-orbit-toggle');
  if (button) button.addEventListener('click', function () {
    state.running = !state.running;
    button.textContent = state.running ? 'Pause' : 'Play';
  });
  draw();
  window.requestAnimationFrame(tick);
})();
"""
