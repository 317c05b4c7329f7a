"""The fleet dashboard in headless Chromium: no console errors, the trend plot has its alarm lines."""

from __future__ import annotations

import os
import time
from pathlib import Path

import pytest

pytestmark = pytest.mark.browser


def test_dashboard_in_chromium(cwru_dashboard, tmp_path, chromium):
    out = cwru_dashboard
    drv = chromium
    drv.get(out.as_uri())
    time.sleep(0.5)
    logs = [e for e in drv.get_log("browser") if e["level"] in ("SEVERE", "ERROR")]
    assert logs == [], logs
    # the trend plot's ALERT/DANGER step lines are drawn (non-empty paths with a visible box)
    n_alert = drv.execute_script(
        "return Array.from(document.querySelectorAll('[id^=alarm-alert] path, [id^=alarm-danger] path'))"
        ".filter(p => p.getBBox().width > 50).length")
    assert n_alert >= 2
    rows = drv.execute_script("return document.querySelectorAll('table.fleet tr').length")
    assert rows == 2  # header + the one point
    link = drv.execute_script("return document.querySelector('table.fleet a').getAttribute('href')")
    assert drv.execute_script(f"return document.querySelector('{link}') !== null")
    shots = Path(os.environ.get("VIBROLAB_SCREENSHOTS", tmp_path))
    shots.mkdir(parents=True, exist_ok=True)
    drv.save_screenshot(str(shots / "history_dashboard.png"))
