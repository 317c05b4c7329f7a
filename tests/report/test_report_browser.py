"""The generated report opened in headless Chromium: no console errors, every figure rendered,
the mode animation running; a screenshot is saved for the developer to look at."""

from __future__ import annotations

import os
import time
from pathlib import Path

import pytest

CHROMIUM_WINDOW = (1280, 2400)  # the shared ``chromium`` fixture (tests/conftest.py)


@pytest.fixture(scope="module")
def browser(chromium):
    return chromium


@pytest.mark.browser
@pytest.mark.parametrize("model", ["quarter-car-2dof", "half-car-4dof"])
def test_report_renders_in_chromium(browser, tmp_path, run_cli, model):
    out = tmp_path / f"{model}.html"
    code, stdout, err = run_cli("report", model, "--out", out, "--quiet")
    assert code == 0, err
    html = out.read_text()
    import re

    assert not re.search(r"""(src|href)\s*=\s*["']?(https?:)?//""", html)  # no external resource: works offline
    assert "<script src" not in html
    browser.get(out.as_uri())
    time.sleep(1.5)
    logs = [e for e in browser.get_log("browser") if e["level"] in ("SEVERE", "ERROR")]
    assert logs == [], logs
    n_svg = browser.execute_script(
        "return Array.from(document.querySelectorAll('svg')).filter(s => s.getBBox().width > 10 && s.querySelectorAll('*').length > 5).length")
    assert n_svg >= 4  # schematic, mode shapes, FRF, time response (+ equations)
    frames1 = browser.execute_script("return window.vibrolabAnimations.schematic.state.frames")
    shape_before = browser.execute_script("return document.querySelector('svg.schematic .node:not(.base)').getAttribute('transform')")
    time.sleep(0.6)
    frames2 = browser.execute_script("return window.vibrolabAnimations.schematic.state.frames")
    shape_after = browser.execute_script("return document.querySelector('svg.schematic .node:not(.base)').getAttribute('transform')")
    assert frames2 > frames1 > 0
    assert shape_before != shape_after  # the masses actually move
    shots = Path(os.environ.get("VIBROLAB_SCREENSHOTS", tmp_path))
    shots.mkdir(parents=True, exist_ok=True)
    browser.save_screenshot(str(shots / f"report_{model}.png"))


@pytest.mark.browser
def test_frame_report_animates_in_chromium(browser, tmp_path, run_cli):
    """A beam model: the frame schematic's members move with the selected mode, no console errors."""
    out = tmp_path / "portal.html"
    code, stdout, err = run_cli("report", "portal-frame", "--out", out, "--quiet")
    assert code == 0, err
    browser.get(out.as_uri())
    time.sleep(1.5)
    logs = [e for e in browser.get_log("browser") if e["level"] in ("SEVERE", "ERROR")]
    assert logs == [], logs
    get = "return document.querySelector('svg.frame-schematic .member').getAttribute('points')"
    frames1, pts1 = browser.execute_script("return window.vibrolabAnimations.schematic.state.frames"), browser.execute_script(get)
    time.sleep(0.6)
    frames2, pts2 = browser.execute_script("return window.vibrolabAnimations.schematic.state.frames"), browser.execute_script(get)
    assert frames2 > frames1 > 0 and pts1 != pts2  # the members deform
    browser.execute_script("document.getElementById('schematic-select').value = '2';"
                           "document.getElementById('schematic-select').dispatchEvent(new Event('change'))")
    assert browser.execute_script("return window.vibrolabAnimations.schematic.state.mode") == 2
