"""The workbench's request handlers under hostile requests (issue #15 campaign, in-process).

``vibrolab app`` serves until Ctrl-C, so the CLI campaign leaves it out; here the Starlette app
object is driven through ``TestClient`` with a valid token: hostile model keys, parameter
names and values (every HOSTILE string, huge and non-finite numbers, wrong types), sizes, FRF
and excitation options, actions, whole messages and state fragments.  Every reply must be one
JSON object with a field-level error (``result.errors[field]``, or ``error`` for the message
itself), one line each, never a traceback, a 500 or a hang (≤ 10 s CPU); HTTP routes answer
4xx to bad paths and tokens.  ~60 cases in the normal run, ten times more with
``VIBROLAB_LONG_TESTS=1``.
"""

from __future__ import annotations

import json
import os
import time

import pytest
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st

import fuzz_harness as fh

pytest.importorskip("starlette")
pytest.importorskip("httpx")
from starlette.testclient import TestClient  # noqa: E402

from vibrolab.app.server import build_catalogue, create_app  # noqa: E402

PORT, TOKEN = 8765, "fuzz-token"
HOST = f"127.0.0.1:{PORT}"
GOOD = {"host": HOST, "origin": f"http://{HOST}"}
LONG = os.environ.get("VIBROLAB_LONG_TESTS") == "1"
N = 600 if LONG else 60


@pytest.fixture(scope="module")
def app_client():
    return TestClient(create_app(build_catalogue(None), TOKEN, PORT), base_url=f"http://{HOST}")


@pytest.fixture(scope="module")
def socket(app_client):
    with app_client.websocket_connect(f"/ws?token={TOKEN}", headers=GOOD) as ws:
        yield ws


hostile = st.one_of(st.sampled_from([h for h in fh.HOSTILE if len(h) < 10_000]),
                    st.floats(allow_nan=True, allow_infinity=True), st.integers(-10**30, 10**30),
                    st.none(), st.booleans(), st.just([1, 2]), st.just({"a": 1}), st.text(max_size=20))
PARAMS = ["body.mass", "tyre.stiffness", "suspension.damping", "wheel.mass", "mass.mass", "spring.stiffness", "n",
          "nope", "__class__", "<script>", ""]
MODELS = ["quarter-car-2dof", "sdof", "chain", "../../etc/passwd", "/dev/zero", "", "<img src=x onerror=1>"]


@st.composite
def messages(draw):
    state = {}
    if draw(st.booleans()):
        state["model"] = draw(st.one_of(st.sampled_from(MODELS), hostile))
    if draw(st.booleans()):
        state["params"] = draw(st.one_of(st.dictionaries(st.sampled_from(PARAMS), hostile, max_size=3), hostile))
    if draw(st.booleans()):
        state["frf"] = draw(st.one_of(st.dictionaries(st.sampled_from(["input", "output", "quantity", "fmin", "fmax",
                                                                       "points", "frequency", "amplitude"]),
                                                      hostile, max_size=3), hostile))
    if draw(st.booleans()):
        state["excitation"] = draw(st.one_of(st.dictionaries(
            st.sampled_from(["kind", "frequency", "amplitude", "speed", "duration", "road_class", "height"]), hostile,
            max_size=3), hostile))
    action = draw(st.sampled_from(["compute", "compute", "compute", "export", "report", "<x>", None]))
    msg = {"id": draw(st.integers(0, 100)), "state": state if draw(st.integers(0, 9)) else draw(hostile)}
    if action is not None:
        msg["action"] = action
    return msg


def _one_line(text) -> bool:
    return isinstance(text, str) and "\n" not in text and "Traceback" not in text and len(text) <= 400


@settings(max_examples=N, derandomize=True, deadline=None, database=None, phases=(Phase.explicit, Phase.generate),
          suppress_health_check=list(HealthCheck))
@given(msg=messages())
def test_every_request_is_answered_with_field_level_errors(socket, msg):
    t0 = time.process_time()
    socket.send_text(json.dumps(msg))
    reply = json.loads(socket.receive_text())
    assert time.process_time() - t0 < 10
    assert reply["id"] in (msg["id"], None)
    if "error" in reply:
        assert _one_line(reply["error"]), reply["error"]
        return
    result = reply.get("result")
    if result is None:  # export (toml) or report (html)
        assert isinstance(reply.get("toml", reply.get("html")), str)
        return
    errors = result["errors"]
    assert all(isinstance(k, str) and _one_line(v) for k, v in errors.items()), errors
    params = msg["state"].get("params") if isinstance(msg["state"], dict) else None
    known = {row.get("name") for row in result.get("parameters", []) if isinstance(row, dict)}
    for name, value in params.items() if isinstance(params, dict) else ():  # a refused value: its own field
        if name not in known or _never_a_value(value):
            assert name in errors or "params" in errors, (name, value, errors)


BAD = {"", " ", "nan", "inf", "-inf", "kg", "Hz", "9**9**9", "10**400", "1,5", "2,5 Hz", "\x00", "nan Hz", "1e400",
       "<script>alert(1)</script>", "1 Hz Hz", "'", "%s%n", "1e", "--", "-", ":", "::"}


def _never_a_value(v) -> bool:
    """Values no parameter accepts: non-numbers, non-finite numbers, the clearly malformed strings."""
    if isinstance(v, bool) or v is None or isinstance(v, (list, dict)):
        return True
    if isinstance(v, float):
        return v != v or v in (float("inf"), float("-inf"))
    return isinstance(v, str) and v in BAD


@pytest.mark.parametrize("raw", ["", "{", "[]", "null", "1e999", '"x"', json.dumps({"id": 1, "state": "x" * 200_000}),
                                 "x" * 2_000_000])
def test_malformed_messages_get_one_line_errors(socket, raw):
    socket.send_text(raw)
    reply = json.loads(socket.receive_text())
    assert "error" in reply or "result" in reply
    assert _one_line(reply.get("error", "")) if "error" in reply else True


@pytest.mark.parametrize("path", ["/?token=wrong", "/", "/static/../../etc/passwd?token=" + TOKEN,
                                  "/static/%2e%2e%2fserver.py?token=" + TOKEN, "/static/nope.js?token=" + TOKEN,
                                  "/static/" + "a" * 5000 + "?token=" + TOKEN, "/nope?token=" + TOKEN])
def test_http_routes_answer_4xx_to_bad_paths_and_tokens(app_client, path):
    r = app_client.get(path, headers={"host": HOST})
    assert 400 <= r.status_code < 500 and "Traceback" not in r.text, (r.status_code, r.text[:200])
