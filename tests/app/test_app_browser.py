"""The workbench in headless Chromium: the page loads with no console errors; moving the quarter
car's suspension-stiffness slider changes the first natural frequency shown to the value
``vibrolab modes`` gives for that stiffness; the FRF and the animation redraw; the round trip
of an update is measured and printed; a wrong token gets 403."""

from __future__ import annotations

import json
import socket
import threading
import time
import urllib.error
import urllib.request

import pytest

pytestmark = pytest.mark.browser
CHROMIUM_WINDOW = (1400, 1800)  # the shared ``chromium`` fixture (tests/conftest.py)
uvicorn = pytest.importorskip("uvicorn")


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def server():
    from vibrolab.app.compute import compute_view
    from vibrolab.app.server import build_catalogue, create_app

    port, token = _free_port(), "browser-test-token"
    catalogue = build_catalogue("quarter-car-2dof")
    compute_view(catalogue, {})  # warm up as `vibrolab app` does
    srv = uvicorn.Server(uvicorn.Config(create_app(catalogue, token, port), host="127.0.0.1", port=port,
                                        log_level="warning", ws="websockets", ws_per_message_deflate=False))
    thread = threading.Thread(target=srv.run, daemon=True)
    thread.start()
    for _ in range(100):
        if srv.started:
            break
        time.sleep(0.05)
    yield f"http://127.0.0.1:{port}", token
    srv.should_exit = True
    thread.join(timeout=5)


@pytest.fixture(scope="module")
def browser(chromium):
    return chromium


def _wait(browser, script, timeout=20.0):
    end = time.time() + timeout
    while time.time() < end:
        value = browser.execute_script(script)
        if value:
            return value
        time.sleep(0.05)
    raise AssertionError(f"timed out waiting for: {script}")


def test_wrong_token_gets_403(server):
    base, _ = server
    for url in (f"{base}/?token=wrong", f"{base}/", f"{base}/static/app.js?token=nope"):
        with pytest.raises(urllib.error.HTTPError) as e:
            urllib.request.urlopen(url, timeout=5)
        assert e.value.code == 403


def test_slider_moves_the_first_natural_frequency(server, browser, run_cli, tmp_path):
    base, token = server
    browser.get(f"{base}/?token={token}")
    _wait(browser, "return window.vibrolab && window.vibrolab.ready")
    logs = [e for e in browser.get_log("browser") if e["level"] in ("SEVERE", "ERROR")]
    assert logs == [], logs
    f_before = float(browser.execute_script("return document.querySelector('#modes .fn').textContent"))
    frf_before = browser.execute_script("return document.querySelector('#frf-mag path.series').getAttribute('d')")
    frames1 = _wait(browser, "return window.vibrolabAnimations.schematic.state.frames")
    # drag the suspension-stiffness slider to the top of its (log) range
    updates = browser.execute_script("return window.vibrolab.updates")
    browser.execute_script("""
        var s = document.querySelector('input[data-param="suspension.stiffness"]');
        s.value = 900; s.dispatchEvent(new Event('input')); s.dispatchEvent(new Event('change'));""")
    _wait(browser, f"return window.vibrolab.updates > {updates}")
    shown_k = browser.execute_script("return document.querySelector('input[data-param-text=\"suspension.stiffness\"]').value")
    f_after = float(browser.execute_script("return document.querySelector('#modes .fn').textContent"))
    code, out, err = run_cli("modes", "quarter-car-2dof", "--set", f"suspension.stiffness={shown_k}", "--json")
    assert code == 0, err
    expected = json.loads(out)["natural_frequencies_hz"][0]
    assert f_after != f_before
    assert f_after == pytest.approx(expected, rel=5e-5)  # the page shows 5 significant digits
    assert browser.execute_script("return document.querySelector('#frf-mag path.series').getAttribute('d')") != frf_before
    frames2 = _wait(browser, f"return window.vibrolabAnimations.schematic.state.frames > {frames1} && "
                             "window.vibrolabAnimations.schematic.state.frames")
    assert frames2 > 0
    assert "#state=" in browser.current_url and token not in browser.current_url.split("#", 1)[1]
    # round-trip time of further updates (slider drag → server → redraw), printed for the record
    times = []
    for v in (300, 500, 700, 400, 600):
        n = browser.execute_script("return window.vibrolab.updates")
        browser.execute_script(f"""var s = document.querySelector('input[data-param="suspension.stiffness"]');
                                   s.value = {v}; s.dispatchEvent(new Event('input'));""")
        _wait(browser, f"return window.vibrolab.updates > {n}")
        times.append(browser.execute_script("return [window.vibrolab.lastRoundTripMs, window.vibrolab.lastResult.compute_ms]"))
    times.sort()
    print(f"\nworkbench update, quarter car (send → server → redraw, after the 40 ms slider debounce): "
          f"median {times[2][0]:.1f} ms, max {times[-1][0]:.1f} ms; server compute median {sorted(t[1] for t in times)[2]:.1f} ms")
    logs = [e for e in browser.get_log("browser") if e["level"] in ("SEVERE", "ERROR")]
    assert logs == [], logs
    import os

    browser.save_screenshot(os.environ.get("VIBROLAB_SCREENSHOT") or str(tmp_path / "workbench.png"))


def test_undo_redo_and_shared_state(server, browser):
    base, token = server
    from vibrolab.app.state import encode_state

    state = encode_state({"model": "sdof", "params": {"spring.stiffness": "9 kN/m"}})
    browser.get(f"{base}/?token={token}#state={state}")
    _wait(browser, "return window.vibrolab && window.vibrolab.ready && window.vibrolab.lastResult.model.key === 'sdof'")
    fn = float(browser.execute_script("return document.querySelector('#modes .fn').textContent"))
    assert fn == pytest.approx((9000 / 10) ** 0.5 / (2 * 3.141592653589793), rel=5e-5)
    assert browser.execute_script("return !document.getElementById('sdof-section').hidden")
    assert browser.execute_script("return document.querySelectorAll('#sdof-mf .operating-point').length") == 1
    n = browser.execute_script("return window.vibrolab.updates")
    browser.execute_script("""var t = document.querySelector('input[data-param-text="spring.stiffness"]');
                              t.value = '16 kN/m'; t.dispatchEvent(new Event('change'));""")
    _wait(browser, f"return window.vibrolab.updates > {n}")
    fn2 = float(browser.execute_script("return document.querySelector('#modes .fn').textContent"))
    assert fn2 == pytest.approx((16000 / 10) ** 0.5 / (2 * 3.141592653589793), rel=5e-5)
    n = browser.execute_script("return window.vibrolab.updates")
    browser.execute_script("document.getElementById('undo').click()")
    _wait(browser, f"return window.vibrolab.updates > {n}")
    assert float(browser.execute_script("return document.querySelector('#modes .fn').textContent")) == pytest.approx(fn, rel=1e-9)
    n = browser.execute_script("return window.vibrolab.updates")
    browser.execute_script("document.getElementById('redo').click()")
    _wait(browser, f"return window.vibrolab.updates > {n}")
    assert float(browser.execute_script("return document.querySelector('#modes .fn').textContent")) == pytest.approx(fn2, rel=1e-9)
    # a malformed value is a field-level message on the page
    n = browser.execute_script("return window.vibrolab.updates")
    browser.execute_script("""var t = document.querySelector('input[data-param-text="spring.stiffness"]');
                              t.value = '-5 kN/m'; t.dispatchEvent(new Event('change'));""")
    _wait(browser, f"return window.vibrolab.updates > {n}")
    assert "spring.stiffness" in browser.execute_script("return document.getElementById('errors').textContent")
    assert browser.execute_script("return document.querySelector('.param.bad') !== null")


def test_update_time_on_the_largest_library_vehicle(server, browser):
    """The 10-dof full car: slider updates measured in the page (printed for the record)."""
    base, token = server
    from vibrolab.app.state import encode_state

    browser.get(f"{base}/?token={token}#state={encode_state({'model': 'full-car-10dof'})}")
    _wait(browser, "return window.vibrolab && window.vibrolab.ready && window.vibrolab.lastResult.model.key === 'full-car-10dof'")
    times = []
    for v in (300, 500, 700, 400, 600):
        n = browser.execute_script("return window.vibrolab.updates")
        browser.execute_script(f"""var s = document.querySelector('input[data-param]');
                                   s.value = {v}; s.dispatchEvent(new Event('input'));""")
        _wait(browser, f"return window.vibrolab.updates > {n}")
        times.append(browser.execute_script("return window.vibrolab.lastRoundTripMs"))
    times.sort()
    print(f"\nworkbench update, full-car-10dof: median {times[2]:.1f} ms, max {times[-1]:.1f} ms; "
          f"page work of the last: {browser.execute_script('return JSON.stringify(window.vibrolab.lastRenderMs)')}")
    assert len(browser.execute_script("return window.vibrolab.lastResult.modes.natural_frequencies_hz")) == 10
