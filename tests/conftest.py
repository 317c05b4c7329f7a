"""Shared test fixtures: deterministic hypothesis profile, the shared data folder, CLI runner."""

from __future__ import annotations

import os

# One BLAS thread: on a shared 2-core machine threaded BLAS is many times slower under load
# (a 480×480 eigenproblem took 15 s instead of 1 s); set before numpy is imported.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")
from pathlib import Path

import pytest

try:
    from hypothesis import HealthCheck, settings

    settings.register_profile(
        "deterministic",
        derandomize=True,
        max_examples=40,
        deadline=None,
        suppress_health_check=[HealthCheck.too_slow],
    )
    settings.load_profile("deterministic")
except ImportError:  # pragma: no cover
    pass

os.environ.setdefault("MPLBACKEND", "Agg")
# vibrolab's record of the files it wrote (io/output.py) goes to a throw-away folder, not ~/.local/state
os.environ.setdefault("VIBROLAB_STATE_DIR", __import__("tempfile").mkdtemp(prefix="vibrolab-state-"))

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT.parent / "shared" / "data"


@pytest.fixture
def data_dir() -> Path:
    """The real measured recordings beside the checkout (../shared/data)."""
    if not DATA.exists():
        pytest.skip("../shared/data is not present")
    return DATA


@pytest.fixture
def run_cli(capsys):
    """Run ``vibrolab ARGS...`` in-process; returns (exit_code, stdout, stderr)."""
    from vibrolab.cli.main import main

    def run(*args):
        code = main([str(a) for a in args])
        out, err = capsys.readouterr()
        return code, out, err

    return run


#: Chromium flags for every browser test: headless, no sandbox (CI containers), nothing that
#: reaches the network (updates, sync, QUIC), /tmp instead of the small /dev/shm.
CHROMIUM_FLAGS = ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                  "--disable-background-networking", "--disable-component-update", "--disable-sync",
                  "--disable-dev-shm-usage")


@pytest.fixture(scope="module")
def chromium(request):
    """One headless Chromium (a selenium WebDriver with the browser console log kept) for a test
    module, quit at its end; the test is skipped where Chromium, chromedriver or selenium is
    missing.  A module sets its window with ``CHROMIUM_WINDOW = (width, height)`` (default
    1280 × 1700)."""
    import shutil

    binary = shutil.which("chromium") or shutil.which("chromium-browser")
    driver = shutil.which("chromedriver")
    if not (binary and driver):
        pytest.skip("headless chromium/chromedriver not installed")
    webdriver = pytest.importorskip("selenium.webdriver")
    from selenium.webdriver.chrome.service import Service

    width, height = getattr(request.module, "CHROMIUM_WINDOW", (1280, 1700))
    opts = webdriver.ChromeOptions()
    opts.binary_location = binary
    for flag in (*CHROMIUM_FLAGS, f"--window-size={width},{height}"):
        opts.add_argument(flag)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    drv = webdriver.Chrome(service=Service(driver), options=opts)
    yield drv
    drv.quit()
