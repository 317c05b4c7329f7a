"""Beam models in the report (issue #18): drawn as frames (members, supports, masses, springs),
animated by their mode shapes, every name escaped; defaults on the modes that matter."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

from vibrolab import library
from vibrolab.model.frame import Frame
from vibrolab.report.frame_schematic import animation_payload, frame_svg, is_frame, support_kind
from vibrolab.report.model_report import build_report

HOSTILE = ('<script>window.__pwned=1</script>', '"><img src=x onerror="window.__pwned=2">')


def _payload(html):
    m = re.search(r'<script type="application/json" id="schematic-modes">(.*?)</script>', html, re.S)
    return json.loads(m.group(1))


@pytest.fixture(scope="module")
def machine_report():
    system = library.load("machine-on-frame")
    rep = build_report(system, progress=False)
    yield system, rep.to_html()
    rep.close()


def test_machine_on_frame_is_drawn_as_a_frame_with_its_isolator(machine_report):
    system, html = machine_report
    svg = html[html.index('<svg id="schematic" class="frame-schematic"'):]
    svg = svg[:svg.index("</svg>")]
    assert svg.count('class="member"') == 4  # four beams, one polyline each
    assert svg.count('class="support clamped"') == 2  # feet A and D
    assert 'class="link spring"' in svg and 'class="link damper"' in svg  # isolator between M and machine
    assert "machine (200 kg)" in svg
    assert 'class="schematic"' not in html  # not the lumped mass drawing
    payload = _payload(html)
    assert len(payload["shapes"]) == len(payload["freqs"]) and len(payload["nodes"]) == len(payload["base"])


def test_animated_shape_is_the_mode_shape_on_the_geometry(machine_report):
    system, html = machine_report
    import scipy.linalg as sla

    payload = _payload(html)
    # an independent solve: eigh of the dense K, M; mode 2 is an elastic frame mode (real up to
    # the small non-proportional part of the isolator damper): compare the drawn node motions

    w2, phi = sla.eigh(system.dense("stiffness_matrix"), system.dense("mass_matrix"))
    f2 = np.sqrt(w2[1]) / (2 * np.pi)
    assert payload["freqs"][1] == pytest.approx(f2, rel=1e-3)
    v = phi[:, 1]
    idx = {d: i for i, d in enumerate(system.dofs)}
    motion = np.array([[v[idx[f"{n}.ux"]] if f"{n}.ux" in idx else 0.0,
                        -(v[idx[f"{n}.uy"]] if f"{n}.uy" in idx else 0.0)] for n in payload["nodes"]])
    drawn = np.array(payload["shapes"][1])
    ratio = drawn.ravel() @ motion.ravel() / (motion.ravel() @ motion.ravel())
    assert np.abs(drawn - ratio * motion).max() <= 0.05 * np.abs(drawn).max()  # the shape up to scale
    assert np.hypot(*drawn.T).max() == pytest.approx(0.08 * 640, abs=0.01)  # rounded to 0.01 px


def test_modes_kept_are_stated(machine_report):
    _, html = machine_report
    assert "Modal truncation: 10 elastic mode(s)" in html
    assert "60 higher mode(s)" in html
    assert "Computed from 10 of 70 modes, static correction of the rest" in html


def test_support_kinds():
    assert support_kind({"ux", "uy", "rz"}) == "clamped"
    assert support_kind({"ux", "uy"}) == "pinned"
    assert support_kind({"uy"}) == "roller"
    assert support_kind({"ux", "rz"}) == "sliding"


def test_hostile_names_are_escaped():
    f = Frame(name=HOSTILE[0], dimension=2)
    a, b = HOSTILE[1].replace(".", ""), "tip" + HOSTILE[0].replace(".", "")
    f.add_node(a, (0.0, 0.0))
    f.add_node(b, (1.0, 0.0))
    f.add_beam(HOSTILE[0], a, b, section="rect:b=20mm,h=5mm", youngs_modulus=210e9, density=7850.0, n_elements=4)
    f.support(a, "clamped")
    f.add_mass(b, 0.5)
    f.add_spring(f"{b}.uy", 100.0)
    system = f.build()
    assert is_frame(system)
    svg = frame_svg(system)
    assert "<script" not in svg and "<img" not in svg and "onerror=\"" not in svg
    html = build_report(system, progress=False).to_html()
    for p in HOSTILE:
        assert p not in html
    assert "&lt;script&gt;window.__pwned=1&lt;/script&gt;" in html  # shown as text
    payload = _payload(html)
    assert b in payload["nodes"]  # the JSON carries the name as data (\u003c escapes inside <script>)


def test_payload_scales_each_mode_to_the_same_amplitude():
    system = library.load("portal-frame")
    from vibrolab.analysis.modal import modal_analysis

    modes = modal_analysis(system, n_modes=3)
    p = animation_payload(system, modes.mode_shapes, modes.natural_frequencies_hz, width=500.0)
    for shape in p["shapes"]:
        assert np.hypot(*np.array(shape).T).max() == pytest.approx(0.08 * 500.0, abs=0.01)
