"""``vibrolab report ROTOR``: one self-contained HTML page for a rotor.

The rotor drawn along its axis, the Campbell diagram with the orders and the critical speeds,
the critical-speed table, the API 684 separation margins against the operating range (with the
amplification factors), the unbalance response (Bode), the API 617 Level I screen and the whirl
modes at the operating speed animated in 3-D.  Every number comes from
:func:`vibrolab.rotor.assessment.assess_rotor`; figures from :mod:`vibrolab.plotting.rotor`;
this module only lays them out with the blocks of :mod:`vibrolab.report.html` (every text from
the rotor file is escaped there).
"""

from __future__ import annotations

import math

from .html import Report, escape, json_script
from .rotor_animation import ROTOR_ANIMATION_JS

RPM = 60 / (2 * math.pi)
_ORBIT_CSS = ("<style>.orbits{display:flex;flex-wrap:wrap;gap:10px}.orbit svg{border:1px solid #d8dee6;"
              "background:#fbfcfd}</style>")


def _rpm(speed) -> str:
    """A speed (rad/s) in rpm, as every table of the report writes it."""
    return f"{speed * RPM:.6g}"


def build_rotor_report(assessment) -> Report:
    """The report of a :class:`~vibrolab.rotor.assessment.RotorAssessment`."""
    a = assessment
    r = a.rotor
    lo, hi = a.speed_range
    op = ("no operating range given" if a.operating is None else
          f"operating range {_rpm(a.operating[0])}–{_rpm(a.operating[1])} rpm")
    rep = Report(r.name, f"rotor · {r.n_nodes} nodes, {r.n_dof} dofs · {len(r.disks)} disks · "
                         f"{len(r.bearings)} bearings/seals · speeds {_rpm(lo)}–{_rpm(hi)} rpm · {op}")
    summary = rep.section("Summary")
    _rotor_section(rep, a)
    _campbell_section(rep, a)
    _margin_section(rep, a)
    _unbalance_section(rep, a)
    _stability_section(rep, a)
    _modes_section(rep, a)
    summary.bullets(_summary_points(a))
    summary.raw(json_script("rotor-report-data", a.to_dict()))  # the numbers, for scripts and tests
    return rep


def _rotor_section(rep, a):
    from ..plotting.rotor import plot_rotor_layout

    r = a.rotor
    s = rep.section("Rotor")
    s.figure(plot_rotor_layout(r), "The rotor to scale: shaft elements (grey, bore dashed), disks (blue; drawn "
             "radius √(2Ip/m) where only the inertia is known), bearings and seals (spring and damper to ground; "
             "a pedestal mass where the rotor file gives one), node numbers above the shaft.", name="rotor")
    s.table(["disk", "node", "mass [kg]", "Ip [kg·m²]", "Id [kg·m²]"],
            [[d.name or f"disk {j + 1}", d.node, f"{d.mass:.5g}", f"{d.polar_inertia:.5g}", f"{d.diametral_inertia:.5g}"]
             for j, d in enumerate(r.disks)], caption=f"Total mass {r.total_mass:.5g} kg.")
    rows = []
    for b in r.bearings:
        k, c = b.coefficients(a.operating[1] if a.operating else 0.5 * (a.speed_range[0] + a.speed_range[1]))
        rows.append([b.name or "bearing", b.node, f"{k[0, 0]:.4g}", f"{k[1, 1]:.4g}", f"{k[0, 1]:.4g}", f"{k[1, 0]:.4g}",
                     f"{c[0, 0]:.4g}", f"{c[1, 1]:.4g}", "speed table" if b.speed_dependent else "constant"])
    s.table(["bearing / seal", "node", "kxx [N/m]", "kyy [N/m]", "kxy [N/m]", "kyx [N/m]", "cxx [N·s/m]", "cyy [N·s/m]",
             "coefficients"], rows, caption="Coefficients at the maximum continuous speed (mid-range without one).")
    peds = [(b, b.pedestal) for b in r.bearings if b.pedestal is not None]
    if peds:
        s.table(["pedestal under", "mass [kg]", "kxx [N/m]", "kyy [N/m]", "cxx [N·s/m]", "cyy [N·s/m]"],
                [[b.name or f"node {b.node}", f"{p.mass:.5g}", f"{p.kxx:.4g}", f"{p.kyy:.4g}", f"{p.cxx:.4g}", f"{p.cyy:.4g}"]
                 for b, p in peds], caption="Pedestals: support masses between the bearings and ground.")


def _campbell_section(rep, a):
    s = rep.section("Campbell diagram")
    s.figure(a.campbell.plot(operating=a.operating), "Whirl frequencies against speed (blue forward, red backward), "
             "the excitation orders (dashed) and the critical speeds where a lightly damped branch crosses an order "
             "(circles); the operating range shaded.", name="campbell")
    s.table(["critical speed [rpm]", "order", "mode", "whirl", "frequency [Hz]", "log dec"],
            [[_rpm(c.speed), f"{c.order:g}×", c.mode, c.whirl, f"{c.order * c.speed / (2 * math.pi):.5g}",
              f"{c.logarithmic_decrement:.4g}"] for c in a.campbell.critical_speeds],
            caption="Critical speeds: crossings of the whirl branches with the order lines (damped frequencies).")


def _margin_section(rep, a):
    s = rep.section("Separation margins")
    if a.operating is None:
        s.paragraph("No operating range: give one in the rotor file ([operating] minimum, maximum) or with "
                    "--operating \"MIN:MAX rpm\" to check the API 684 separation margins.")
    s.table(["response peak [rpm]", "AF", "side", "required margin", "actual margin", "check"],
            [[_rpm(m.critical_speed), "–" if m.amplification_factor is None else f"{m.amplification_factor:.4g}", m.side,
              "none (AF < 2.5)" if m.required_percent is None else f"{m.required_percent:.3g} %",
              f"{m.actual_percent:.3g} %", "pass" if m.passes else "FAIL"] for m in a.margins],
            caption="API 684 rule as in REFERENCE §12 (⚑ flagged): AF < 2.5 needs no margin; otherwise "
                    "17(1 − 1/(AF − 1.5)) % below the minimum speed (≤ 16 %) and 10 + 17(1 − 1/(AF − 1.5)) % above the "
                    "maximum (≤ 26 %); no critical with AF ≥ 2.5 inside the range. AF by the half-power method on the "
                    f"unbalance response at node {a.unbalance_node}.")


def _unbalance_section(rep, a):
    s = rep.section("Unbalance response")
    s.figure(a.response.plot(operating=a.operating), f"Major axis of the orbit and the x/y phase at node "
             f"{a.response.probe}, unbalance 100 g·mm at node {a.unbalance_node} (AF and margins do not depend on its "
             "size: the response is linear).", name="unbalance")
    s.table(["peak [rpm]", "major axis [m]", "AF (half-power)"],
            [[_rpm(p.speed), f"{p.amplitude:.4g}", "–" if p.amplification_factor is None else f"{p.amplification_factor:.4g}"]
             for p in a.response.peaks])


def _stability_section(rep, a):
    st = a.stability
    s = rep.section("Stability screen")
    thr = "above the range tried" if st.threshold is None else f"{st.threshold:.4g} N/m"
    verdict = ("" if st.passes is None else
               f" At the anticipated {st.anticipated:.4g} N/m: {'pass' if st.passes else 'FAIL'}.")
    s.paragraph(f"API 617 Level I: log decrement of the first forward mode at {_rpm(st.speed)} rpm as a cross-coupled "
                f"stiffness Q (kxy = Q, kyx = −Q) grows at node {st.node}; criterion δ ≥ {st.criterion:g} (⚑). "
                f"Threshold (δ = 0): {thr}.{verdict}")
    step = max(1, len(st.cross_coupling) // 10)
    s.table(["Q [N/m]", "log dec", "≥ criterion"],
            [[f"{q:.4g}", f"{d:.4g}", "yes" if d >= st.criterion else "no"]
             for q, d in zip(st.cross_coupling[::step], st.logarithmic_decrements[::step])])


def _orbit_payload(a) -> dict:
    """z (m) and every mode's x/y phasors per node, scaled so the largest is 1 (display only)."""
    import numpy as np

    m = a.modes
    n4 = 4 * a.rotor.n_nodes
    modes = []
    for j in range(m.mode_shapes.shape[1]):
        X, Y = m.mode_shapes[0:n4:4, j], m.mode_shapes[1:n4:4, j]
        scale = float(max(np.max(np.abs(X)), np.max(np.abs(Y)))) or 1.0
        X, Y = X / scale, Y / scale
        modes.append({"label": f"mode {j + 1}: {m.damped_natural_frequencies_hz[j]:.4g} Hz, "
                               f"log dec {m.logarithmic_decrements[j]:.3g}", "whirl": m.whirl[j],
                      "xr": X.real.tolist(), "xi": X.imag.tolist(), "yr": Y.real.tolist(), "yi": Y.imag.tolist()})
    return {"z": a.rotor.nodes_z.tolist(), "speed_rpm": m.speed * RPM, "modes": modes}


def _modes_section(rep, a):
    m = a.modes
    s = rep.section("Whirl modes")
    s.raw(f'{_ORBIT_CSS}<div class="figure"><div class="controls">Whirl modes at {escape(_rpm(m.speed))} rpm '
          '<button id="rotor-orbit-toggle">Pause</button></div><div class="orbits" id="rotor-orbits"></div>'
          f'{json_script("rotor-modes", _orbit_payload(a))}<div class="caption">Each view: the shaft axis (dashed), '
          "every node's whirl ellipse and the deflected shaft line turning on it (oblique projection: z right, x up, "
          "y receding). Forward modes (blue) turn with the spin, from x toward y; backward ones (red) against it. "
          "Amplitudes scaled for display.</div></div>", "")
    rep.script(ROTOR_ANIMATION_JS)
    s.table(["mode", "f_d [Hz]", "f_n [Hz]", "log dec", "whirl"],
            [[j + 1, f"{fd:.5g}", f"{fn:.5g}", f"{ld:.4g}", w] for j, (fd, fn, ld, w) in
             enumerate(zip(m.damped_natural_frequencies_hz, m.natural_frequencies_hz, m.logarithmic_decrements, m.whirl))],
            caption="Stable." if m.stable else "UNSTABLE: a mode grows (log dec < 0).")


def _summary_points(a) -> list[str]:
    out = []
    ones = [c for c in a.campbell.critical_speeds if c.order == 1]
    if ones:
        out.append("1× critical speeds: " + ", ".join(f"{_rpm(c.speed)} rpm ({c.whirl})" for c in ones) + ".")
    else:
        out.append("No 1× critical speed in the speed range.")
    if a.margins:
        bad = [m for m in a.margins if not m.passes]
        out.append("API 684 separation margins: " + ("all pass." if not bad else
                   "FAIL at " + ", ".join(f"{_rpm(m.critical_speed)} rpm" for m in bad) + "."))
    st = a.stability
    out.append(f"First forward mode log dec at {_rpm(st.speed)} rpm without cross-coupling: "
               f"{st.logarithmic_decrements[0]:.3g}" + ("" if st.threshold is None else
                                                     f"; it reaches 0 at Q = {st.threshold:.3g} N/m") + ".")
    out.append("The rotor is stable at that speed." if a.modes.stable else "UNSTABLE at that speed: a whirl mode grows.")
    return out
