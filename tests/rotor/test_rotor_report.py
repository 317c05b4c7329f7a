"""``vibrolab report ROTOR``: the rotor report shows the library's numbers, judges the margins
right, escapes every text from the file, needs no network, and animates in Chromium."""

from __future__ import annotations

import json
import math
import re
import shutil
import time

import numpy as np
import pytest

from vibrolab.rotor.campbell import campbell
from vibrolab.rotor.library import library_rotor

RPM = 60 / (2 * math.pi)
HOSTILE = """
name = "<script>alert(1)</script>"
[[shaft]]
length = "0.8 m"
outer_diameter = "30 mm"
elements = 4
[[disks]]
node = 2
mass = "20 kg"
polar_inertia = "0.1 kg*m^2"
diametral_inertia = "0.05 kg*m^2"
name = "<img src=x onerror=alert(2)>"
[[bearings]]
node = 0
kxx = "500 MN/m"
cxx = "200 N*s/m"
name = "\\"&'<b>bold</b>"
[[bearings]]
node = 4
kxx = "500 MN/m"
cxx = "200 N*s/m"
[operating]
minimum = "3000 rpm"
maximum = "3600 rpm"
"""


def _report(run_cli, tmp_path, *args):
    out = tmp_path / "rotor.html"
    code, stdout, err = run_cli("report", *args, "--out", out)
    assert code == 0, err
    html = out.read_text()
    data = json.loads(re.search(r'<script type="application/json" id="rotor-report-data">(.*?)</script>', html, re.S).group(1))
    return html, data


def test_critical_speeds_are_the_librarys(run_cli, tmp_path):
    """The table and the embedded data hold exactly the critical speeds campbell() finds over
    the same speeds (0–15000 rpm, 161 speeds, 8 branches, orders 1 and 2)."""
    html, data = _report(run_cli, tmp_path, "compressor", "--speed", "0:15000 rpm", "--operating", "9000:12000 rpm")
    ref = campbell(library_rotor("compressor"), np.linspace(0, 15000 / RPM, 161), n_modes=8, orders=(1, 2)).critical_speeds
    got = data["critical_speeds"]
    assert len(got) == len(ref) >= 4
    for g, c in zip(got, ref):
        assert g["speed_rad_s"] == pytest.approx(c.speed, rel=1e-12)
        assert (g["order"], g["whirl"]) == (c.order, c.whirl)
        assert f'<td class="num">{c.speed * RPM:.6g}</td>' in html
    assert data["operating_range_rpm"] == pytest.approx([9000, 12000])
    assert not re.search(r"""(src|href)\s*=\s*["']?(https?:)?//""", html)  # self-contained: no external resource
    assert "<script src" not in html and "<link" not in html


@pytest.fixture(scope="module")
def jeffcott_peaks():
    from vibrolab.rotor.assessment import critical_speed_check

    rotor = library_rotor("jeffcott")
    return critical_speed_check(rotor, 0.0, 4000 / RPM)[1].peaks


@pytest.mark.parametrize("operating, side, passes", [
    ((3000, 3600), "below", True),    # (3000 − 1797)/3000 = 40 % ≥ 16 %
    ((2000, 2400), "below", False),   # 10 % < 16 %
    ((1700, 1900), "inside", False),  # a critical with AF ≥ 2.5 inside the range
    ((1000, 1400), "above", True),    # 28 % ≥ 26 %
    ((1000, 1500), "above", False),   # 20 % < 26 %
])
def test_margin_verdict(jeffcott_peaks, operating, side, passes):
    """Jeffcott rotor: one critical near √(k_e/m) ≈ 1797 rpm with AF ≫ 2.5 (required margins at the
    caps, 16 % below and 26 % above; REFERENCE §12); ranges chosen several % from every boundary."""
    from vibrolab.rotor.unbalance import separation_margins

    (m,) = separation_margins(jeffcott_peaks, operating[0] / RPM, operating[1] / RPM)
    nc = m.critical_speed * RPM
    assert nc == pytest.approx(1797, rel=0.01)
    assert m.amplification_factor > 50
    assert (m.side, m.passes) == (side, passes)
    lo, hi = operating
    expected = {"below": 100 * (lo - nc) / lo, "inside": 0.0, "above": 100 * (nc - hi) / hi}[side]
    assert m.actual_percent == pytest.approx(expected, rel=1e-9, abs=1e-12)


def test_report_shows_the_failed_margin(run_cli, tmp_path):
    html, data = _report(run_cli, tmp_path, "jeffcott", "--operating", "2000:2400 rpm")
    (m,) = data["separation_margins"]
    assert (m["side"], m["passes"], m["required_margin_percent"]) == ("below", False, 16.0)
    row = re.search(r"<tr><td class=\"num\">%s</td>.*?</tr>" % re.escape(f"{m['critical_speed_rpm']:.6g}"), html).group(0)
    assert "FAIL" in row and "below" in row
    assert "API 684 separation margins: FAIL at" in html


def test_operating_range_from_the_rotor_file_and_escaping(run_cli, tmp_path):
    path = tmp_path / "evil.toml"
    path.write_text(HOSTILE)
    html, data = _report(run_cli, tmp_path, str(path))
    assert data["operating_range_rpm"] == pytest.approx([3000, 3600])  # the file's [operating] table
    assert data["separation_margins"] and data["separation_margins"][0]["passes"] is True
    for raw in ("<script>alert", "<img src", "<b>bold"):
        assert raw not in html
    assert "&lt;script&gt;alert(1)&lt;/script&gt;" in html
    assert "&lt;img src=x onerror=alert(2)&gt;" in html
    assert html.count("<script") == 3  # the two JSON data blocks and the animation


def test_rotor_options_and_errors(run_cli, tmp_path):
    code, _, err = run_cli("report", "jeffcott", "--operating", "3600:3000 rpm", "--out", tmp_path / "a.html")
    assert code == 2 and "descending" in err
    code, _, err = run_cli("report", "jeffcott", "--set", "a=1", "--out", tmp_path / "b.html")
    assert code == 2 and "--set" in err
    theirs = tmp_path / "theirs.html"
    theirs.write_text("not vibrolab's")
    code, _, err = run_cli("report", "jeffcott", "--out", theirs)
    assert code == 2 and "not written by vibrolab" in err and theirs.read_text() == "not vibrolab's"
    code, _, err = run_cli("report", "quarter-car-2dof", "--operating", "3000:3600 rpm", "--out", tmp_path / "c.html")
    assert code == 2 and "rotor reports only" in err
    assert not any((tmp_path / n).exists() for n in ("a.html", "b.html", "c.html"))


def test_rotor_toml_operating_table_checked(tmp_path):
    from vibrolab.exceptions import ModelError
    from vibrolab.io.rotor_file import load_rotor

    path = tmp_path / "r.toml"
    path.write_text(HOSTILE.replace('maximum = "3600 rpm"', 'maximum = "2000 rpm"'))
    with pytest.raises(ModelError, match="maximum continuous speed"):
        load_rotor(path)
    path.write_text(HOSTILE.replace('maximum = "3600 rpm"', 'top = "2000 rpm"'))
    with pytest.raises(ModelError, match="operating: unknown field 'top'"):
        load_rotor(path)


CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
DRIVER = shutil.which("chromedriver")


@pytest.mark.browser
@pytest.mark.skipif(not (CHROMIUM and DRIVER), reason="headless chromium/chromedriver not installed")
def test_orbit_animation_runs_in_chromium(run_cli, tmp_path):
    webdriver = pytest.importorskip("selenium.webdriver")
    from selenium.webdriver.chrome.service import Service

    out = tmp_path / "fan.html"
    assert run_cli("report", "overhung-fan", "--out", out)[0] == 0
    opts = webdriver.ChromeOptions()
    opts.binary_location = CHROMIUM
    for flag in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--window-size=1200,1600"):
        opts.add_argument(flag)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    drv = webdriver.Chrome(service=Service(DRIVER), options=opts)
    try:
        drv.get(out.as_uri())
        time.sleep(1.0)
        assert [e for e in drv.get_log("browser") if e["level"] in ("SEVERE", "ERROR")] == []
        views = drv.execute_script("return document.querySelectorAll('svg.rotor-orbit').length")
        assert views == 6
        before = drv.execute_script("return document.querySelector('svg.rotor-orbit .deflected').getAttribute('points')")
        frames = drv.execute_script("return window.vibrolabAnimations.rotorOrbit.state.frames")
        time.sleep(0.5)
        after = drv.execute_script("return document.querySelector('svg.rotor-orbit .deflected').getAttribute('points')")
        assert drv.execute_script("return window.vibrolabAnimations.rotorOrbit.state.frames") > frames > 0
        assert before != after  # the shaft line moves on its orbits
        labels = drv.execute_script("return Array.from(document.querySelectorAll('svg.rotor-orbit text')).map(t => t.textContent)")
        assert "forward whirl" in labels and "backward whirl" in labels
    finally:
        drv.quit()
