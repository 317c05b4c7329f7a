"""Names read from files are data, never markup (reliability issue #15, item 3).

Hostile names — a ``<script>``, an attribute break-out with ``onerror``, an ``</svg>`` escape —
go into every page vibrolab writes (model report, diagnosis report, ride report) through the
files a user would load.  A fast check reads the HTML (no injected tag survives; the only
``<script`` elements are vibrolab's own); the browser check opens each page in headless
Chromium and asserts that none of the payloads ran.  Names with TeX-special characters
(``a%b``, ``a{b``, ``a#b``) must not crash the equation typesetting either.
"""

from __future__ import annotations

import json
import re
import time

import numpy as np
import pytest

PAYLOADS = (
    "<script>window.__pwned=1</script>",
    '"><img src=x onerror="window.__pwned=2">',
    "</svg><script>window.__pwned=3</script>",
)
TEX = "a%b{c#d$e$f}g\\h^i_j"


def _q(s):
    return json.dumps(s)


def _model_file(tmp_path):
    h1, h2, h3 = PAYLOADS
    road = "road" + h2
    text = f"""schema_version = 1
name = {_q(h1 + " " + TEX)}
[dofs.{_q(h2)}]
mass = "250 kg"
[dofs.{_q(h3)}]
mass = "40 kg"
[dofs.{_q(TEX)}]
mass = "1 kg"
[[springs]]
name = {_q(h1)}
between = [{_q(h2)}, {_q(h3)}]
stiffness = "16 kN/m"
[[dampers]]
name = {_q(h3 + "d")}
between = [{_q(h2)}, {_q(h3)}]
damping = "1.0 kN*s/m"
[[springs]]
name = "tyre"
between = [{_q(h3)}, {_q(road)}]
stiffness = "160 kN/m"
[bases.{_q(road)}]
"""
    path = tmp_path / "hostile.toml"
    path.write_text(text)
    return path


def _machine_file(tmp_path):
    h1, h2, h3 = PAYLOADS
    path = tmp_path / "machine.toml"
    path.write_text(f"""[machine]
name = {_q(h1)}
[[shaft]]
name = {_q(h2)}
speed = "1797 rpm"
[[bearing]]
name = {_q(h3)}
designation = "6205"
shaft = {_q(h2)}
""")
    return path


def _vehicle_spec():
    from vibrolab.library import get_spec

    h1, h2, h3 = PAYLOADS
    spec = get_spec("quarter-car-2dof")
    spec["name"] = h1 + " " + TEX
    rename = {"body": h2, "wheel": h3}
    spec["dofs"] = {rename[k]: v for k, v in spec["dofs"].items()}
    for group in ("springs", "dampers"):
        for e in spec[group]:
            e["between"] = [rename.get(x, x) for x in e["between"]]
    spec["metadata"]["comfort_dofs"] = [h2]
    return spec


@pytest.fixture(scope="module")
def pages(tmp_path_factory):
    """{page name: path} of every kind of page vibrolab writes, built from hostile inputs."""
    from vibrolab.cli.main import main
    from vibrolab.io.model_file import load_model
    from vibrolab.io.signals import Signal
    from vibrolab.monitoring.diagnose import diagnose
    from vibrolab.monitoring.machine import load_machine
    from vibrolab.report.diagnosis_report import build_diagnosis_report, build_ride_report
    from vibrolab.vehicle.ride import ride_random

    tmp = tmp_path_factory.mktemp("hostile")
    out = {}
    # the model report through the CLI, as a user would write it
    try:
        main(["report", str(_model_file(tmp)), "--out", str(tmp / "model.html"), "--quiet"])
    except SystemExit as e:
        assert not e.code, e.code
    out["model"] = tmp / "model.html"
    fs = 4096.0
    t = np.arange(int(2 * fs)) / fs
    x = 0.05 * np.sin(2 * np.pi * 29.95 * t) + 0.01 * np.random.default_rng(0).standard_normal(t.size)
    sig = Signal(x, fs, (PAYLOADS[1],), ("g",), source=PAYLOADS[2])
    d = diagnose(sig, load_machine(_machine_file(tmp)))
    out["diagnosis"] = build_diagnosis_report(d).write_html(tmp / "diagnosis.html")
    system = load_model(_vehicle_spec())
    m = ride_random(system, 20.0, road_class="C")
    out["ride"] = build_ride_report(m, system).write_html(tmp / "ride.html")
    return out


def test_no_payload_survives_in_the_html(pages):
    for name, path in pages.items():
        html = path.read_text()
        for p in PAYLOADS:
            assert p not in html, (name, p)
        assert not re.search(r"<img\b", html), name
        # vibrolab's own scripts only: the model report's animation data and player
        scripts = re.findall(r"<script[^>]*>", html)
        assert all(s in ('<script type="application/json" id="schematic-modes">', "<script>") for s in scripts), scripts
        assert len(scripts) == (2 if name == "model" else 0), (name, scripts)


def test_tex_special_names_typeset_in_the_equations(pages):
    html = pages["model"].read_text()
    assert ">Equations of motion</h2>" in html
    eq = html[html.index(">Equations of motion</h2>"):html.index(">Modes</h2>")]
    assert eq.count("<svg") >= 4  # symbolic and numeric lines, each typeset


@pytest.mark.browser
def test_nothing_runs_in_chromium(pages, chromium):
    from selenium.common.exceptions import NoAlertPresentException

    drv = chromium
    for name, path in pages.items():
        drv.get(path.as_uri())
        time.sleep(0.3)
        with pytest.raises(NoAlertPresentException):
            drv.switch_to.alert.text  # noqa: B018
        assert drv.execute_script("return window.__pwned === undefined"), name
        # the page still works: its own script ran (the model report animates its modes)
        if name == "model":
            assert drv.execute_script("return !!(window.vibrolabAnimations && window.vibrolabAnimations.schematic)")
        assert drv.execute_script("return document.querySelectorAll('img').length") == 0, name
