"""The workbench's web layer: a Starlette app served by uvicorn on 127.0.0.1 only.

Security model (as Jupyter's): a random token in the URL guards every request and the
websocket; the ``Host`` header must name the loopback address and port (DNS rebinding); the
websocket ``Origin`` must be the page's own; the page can only ask for models in the
catalogue fixed at start (library models and the files given on the command line), so no
value from the page reaches the file system.  The model state travels in the websocket
messages; the page keeps it in its URL *fragment*, which browsers never send to a server.
"""

from __future__ import annotations

import asyncio
import hmac
import json
from importlib import resources
from pathlib import Path

from starlette.applications import Starlette
from starlette.responses import HTMLResponse, PlainTextResponse, Response
from starlette.routing import Route, WebSocketRoute
from starlette.websockets import WebSocket, WebSocketDisconnect

from ..exceptions import VibrolabError
from . import compute
from .compute import ModelChoice

#: largest websocket message accepted from the page (a state is a few hundred bytes)
MAX_MESSAGE_BYTES = 64 * 1024
_ASSETS = {"app.js": "application/javascript", "app.css": "text/css", "schematic.js": "application/javascript"}
_LOOPBACK = ("127.0.0.1", "localhost")


def build_catalogue(model=None) -> dict[str, ModelChoice]:
    """Library models, with the model given on the command line (a name or a file) first."""
    from ..library import names

    catalogue: dict[str, ModelChoice] = {}
    if model is not None and str(model) not in names():
        path = Path(model)
        if not path.is_file():
            raise VibrolabError(f"model: no such file or library model: {str(model)[:200]!r}")
        catalogue[f"file:{path.name}"] = ModelChoice(f"file:{path.name}", path.resolve(), f"{path.name} (file)")
    first = str(model) if model is not None and str(model) in names() else "quarter-car-2dof"
    for name in [first] + [n for n in names() if n != first]:
        catalogue[name] = ModelChoice(name, name, name)
    return catalogue


def _asset(name: str) -> str:
    if name == "schematic.js":
        from ..report.schematic import ANIMATION_JS

        return ANIMATION_JS
    return resources.files("vibrolab.app").joinpath("static", name).read_text(encoding="utf-8")


class Workbench:
    """Holds the token, the allowed host names and the model catalogue of one server."""

    def __init__(self, catalogue: dict, token: str, port: int):
        self.catalogue = catalogue
        self.token = token
        self.port = port

    # -- guards --------------------------------------------------------------------------------
    def host_ok(self, headers) -> bool:
        host = headers.get("host", "")
        return host in {f"{h}:{self.port}" for h in _LOOPBACK}

    def origin_ok(self, headers) -> bool:
        return headers.get("origin", "") in {f"http://{h}:{self.port}" for h in _LOOPBACK}

    def token_ok(self, given) -> bool:
        return isinstance(given, str) and hmac.compare_digest(given.encode(), self.token.encode())

    # -- HTTP ----------------------------------------------------------------------------------
    def _refuse(self, request) -> Response | None:
        if not self.host_ok(request.headers):
            return PlainTextResponse("forbidden: wrong Host header", status_code=403)
        if not self.token_ok(request.query_params.get("token")):
            return PlainTextResponse("forbidden: missing or wrong token", status_code=403)
        return None

    async def index(self, request):
        refused = self._refuse(request)
        if refused:
            return refused
        page = _asset("index.html").replace("{{TOKEN}}", json.dumps(self.token)[1:-1])
        return HTMLResponse(page, headers=_HEADERS)

    async def static(self, request):
        refused = self._refuse(request)
        if refused:
            return refused
        name = request.path_params["name"]
        if name not in _ASSETS:
            return PlainTextResponse("not found", status_code=404)
        return Response(_asset(name), media_type=_ASSETS[name], headers=_HEADERS)

    # -- websocket -----------------------------------------------------------------------------
    async def socket(self, ws: WebSocket):
        if not (self.host_ok(ws.headers) and self.origin_ok(ws.headers) and self.token_ok(ws.query_params.get("token"))):
            await ws.close(code=1008)  # policy violation; the handshake is refused with 403
            return
        await ws.accept()
        try:
            while True:
                text = await ws.receive_text()
                reply = await asyncio.get_running_loop().run_in_executor(None, self.answer, text)
                await ws.send_text(reply)
        except WebSocketDisconnect:
            return

    def answer(self, text: str) -> str:
        """One request from the page → one JSON reply; never a traceback."""
        if len(text) > MAX_MESSAGE_BYTES:
            return json.dumps({"id": None, "error": f"message too large ({len(text)} bytes, limit {MAX_MESSAGE_BYTES})"})
        try:
            message = json.loads(text)
        except ValueError:
            return json.dumps({"id": None, "error": "message is not JSON"})
        if not isinstance(message, dict):
            return json.dumps({"id": None, "error": "message must be a JSON object"})
        mid, action, state = message.get("id"), message.get("action", "compute"), message.get("state", {})
        if not isinstance(state, dict):
            return json.dumps({"id": mid, "error": f"state must be a JSON object, got {type(state).__name__}"})
        try:
            if action == "compute":
                return json.dumps({"id": mid, "result": compute.compute_view(self.catalogue, state)}, allow_nan=False,
                                  default=_jsonable)
            if action == "export":
                return json.dumps({"id": mid, "toml": compute.export_model(self.catalogue, state)})
            if action == "report":
                return json.dumps({"id": mid, "html": compute.report_html(self.catalogue, state)})
            return json.dumps({"id": mid, "error": f"unknown action {str(action)[:40]!r}"})
        except (VibrolabError, ValueError) as e:  # ValueError: a NaN that JSON refuses
            return json.dumps({"id": mid, "error": str(e).splitlines()[0][:300]})


def _jsonable(x):
    try:
        return float(x)
    except (TypeError, ValueError):
        return str(x)


#: no framing by other sites, no referrer (the token is in the URL), no MIME sniffing
_HEADERS = {"X-Frame-Options": "DENY", "Referrer-Policy": "no-referrer", "X-Content-Type-Options": "nosniff",
            "Cache-Control": "no-store"}


def create_app(catalogue: dict, token: str, port: int) -> Starlette:
    """The Starlette application of one workbench server."""
    bench = Workbench(catalogue, token, port)
    app = Starlette(routes=[Route("/", bench.index), Route("/static/{name}", bench.static),
                            WebSocketRoute("/ws", bench.socket)])
    app.state.workbench = bench
    return app
