"""A small local web server for the teaching page: the page, the map image, a JSON API.

Only the page it serves may change anything: every request must name this server as its
`Host` (no DNS rebinding) and, when it sends an `Origin`, come from it; every POST must be
JSON and carry the session's token, which only the served page knows. Bad requests get a
JSON reason (400, 403, 408, 411, 413), never a traceback or a thread held forever."""

from __future__ import annotations

import json
import math
import secrets
import sys
from collections.abc import Callable
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from importlib import resources
from typing import Any

from roughdog import RoughdogError
from roughdog.teach.session import TeachSession

MAX_BODY_BYTES = 1 << 20  # advice is a few kB; refused unread beyond this
TOKEN_HEADER = "X-Roughdog-Token"
TOKEN_SLOT = b"__ROUGHDOG_TOKEN__"  # where page.html takes the session's token


class Refused(Exception):
    """A request answered with `code` and a JSON reason."""

    def __init__(self, code: int, reason: str):
        super().__init__(reason)
        self.code = code


def _page(token: str) -> bytes:
    page = resources.files("roughdog.teach").joinpath("page.html").read_bytes()
    return page.replace(TOKEN_SLOT, token.encode())


def _finite(text: str) -> float:
    value = float(text)
    if not math.isfinite(value):
        raise ValueError(f"{text} is not a finite number")
    return value


def _refuse_constant(name: str) -> Any:
    raise ValueError(f"{name} is not JSON")


def parse_body(raw: bytes) -> dict:
    """A JSON object, refusing NaN, Infinity, overflowing numbers and deep nesting."""
    try:
        doc = json.loads(raw.decode("utf-8"), parse_constant=_refuse_constant, parse_float=_finite)
    except RecursionError:
        raise Refused(400, "the JSON is nested too deep") from None
    except ValueError as exc:  # JSONDecodeError, UnicodeDecodeError, the two above
        raise Refused(400, f"bad JSON: {exc}") from None
    if not isinstance(doc, dict):
        raise Refused(400, "expected a JSON object")
    return doc


def make_handler(
    session: TeachSession, token: str, timeout_s: float = 5.0
) -> type[BaseHTTPRequestHandler]:
    png = session.map_png()
    page = _page(token)

    class Handler(BaseHTTPRequestHandler):
        timeout = timeout_s  # a socket timeout: slow or short requests free their thread

        def log_message(self, *args: Any) -> None:  # keep the terminal for the user
            pass

        def _send(self, code: int, body: bytes, kind: str) -> None:
            self.send_response(code)
            self.send_header("Content-Type", kind)
            self.send_header("Content-Length", str(len(body)))
            self.send_header("Cache-Control", "no-store")
            self.send_header("Connection", "close")
            self.end_headers()
            self.wfile.write(body)

        def send_error(
            self, code: int, message: str | None = None, explain: str | None = None
        ) -> None:
            """http.server's own refusals (bad request line, unknown method) as JSON too."""
            self.request_version = "HTTP/1.0"  # unparsed lines count as 0.9: no status line
            self.close_connection = True
            self._send(
                code, _error(message or self.responses.get(code, ("error",))[0]), "application/json"
            )

        def _answer(self, route: Callable[[], tuple[int, bytes, str]]) -> None:
            try:
                code, body, kind = route()
            except Refused as exc:
                code, body, kind = exc.code, _error(str(exc)), "application/json"
            except RoughdogError as exc:
                code, body, kind = 400, _error(str(exc)), "application/json"
            except Exception as exc:  # a bug: say so on both ends, keep serving
                print(
                    f"roughdog teach: {self.command} {self.path} failed: "
                    f"{type(exc).__name__}: {exc}",
                    file=sys.stderr,
                )
                code, body, kind = 500, _error(f"internal error: {exc}"), "application/json"
            self.close_connection = True
            self._send(code, body, kind)

        def _check_peer(self) -> None:
            bound, port = self.server.server_address[:2]
            hosts = {f"{h}:{port}" for h in ("127.0.0.1", "localhost", bound)}
            if self.headers.get("Host", "").lower() not in hosts:
                raise Refused(403, f"Host must be 127.0.0.1:{port} or localhost:{port}")
            origin = self.headers.get("Origin")
            if origin is not None and origin.lower() not in {f"http://{h}" for h in hosts}:
                raise Refused(403, f"requests from {origin[:80]} are not allowed")

        def _read_json(self) -> dict:
            if not secrets.compare_digest(
                self.headers.get(TOKEN_HEADER, "").encode(), token.encode()
            ):
                raise Refused(403, f"missing or wrong {TOKEN_HEADER} (reload the page)")
            kind = self.headers.get("Content-Type", "").split(";")[0].strip().lower()
            if kind != "application/json":
                raise Refused(415, "Content-Type must be application/json")
            length = self.headers.get("Content-Length")
            if length is None:
                raise Refused(411, "Content-Length is required")
            if not (length.isascii() and length.isdigit()):
                raise Refused(400, f"bad Content-Length {length[:40]!r}")
            n = int(length) if len(length) <= 12 else MAX_BODY_BYTES + 1
            if n > MAX_BODY_BYTES:
                raise Refused(413, f"the body is over {MAX_BODY_BYTES} bytes")
            try:
                raw = self.rfile.read(n)
            except OSError:  # timed out (or hung up) before sending it all
                raw = b""
            if len(raw) < n:
                raise Refused(408, "the body was shorter than its Content-Length")
            return parse_body(raw)

        def _get(self) -> tuple[int, bytes, str]:
            self._check_peer()
            if self.path in ("/", "/index.html"):
                return 200, page, "text/html; charset=utf-8"
            if self.path == "/map.png":
                return 200, png, "image/png"
            if self.path == "/api/state":
                with session.lock:
                    return 200, json.dumps(session.state()).encode(), "application/json"
            raise Refused(404, f"no such page {self.path}")

        def _post(self) -> tuple[int, bytes, str]:
            self._check_peer()
            body = self._read_json()
            with session.lock:
                if self.path == "/api/route":
                    session.message = session.add_route(body.get("path_xy_m"))
                elif self.path == "/api/footstep":
                    session.message = session.add_footstep(
                        body.get("index"), body.get("foothold_xy_m")
                    )
                elif self.path == "/api/retrain":
                    session.message = session.retrain()
                else:
                    raise Refused(404, f"no such action {self.path}")
                return 200, json.dumps(session.state()).encode(), "application/json"

        def do_GET(self) -> None:
            self._answer(self._get)

        def do_POST(self) -> None:
            self._answer(self._post)

    return Handler


def _error(reason: str) -> bytes:
    return json.dumps({"error": reason}).encode()


class _Server(ThreadingHTTPServer):
    daemon_threads = True  # Ctrl-C stops the server without waiting for open requests

    def handle_error(self, request: Any, client_address: Any) -> None:
        """A client that hung up or timed out is not news; anything else gets one line."""
        exc = sys.exc_info()[1]
        if not isinstance(exc, OSError):
            print(
                f"roughdog teach: request from {client_address[0]} failed: "
                f"{type(exc).__name__}: {exc}",
                file=sys.stderr,
            )


def serve(
    session: TeachSession, *, host: str = "127.0.0.1", port: int = 0, timeout_s: float = 5.0
) -> ThreadingHTTPServer:
    """A started-but-not-serving server (call `serve_forever`); port 0 picks a free one.
    Its `token` is the secret the served page sends with each change."""
    token = secrets.token_urlsafe(32)
    try:
        server = _Server((host, port), make_handler(session, token, timeout_s))
    except OSError as exc:
        raise RoughdogError(f"cannot listen on {host}:{port} ({exc.strerror or exc})") from exc
    server.token = token
    return server


__all__ = ["MAX_BODY_BYTES", "TOKEN_HEADER", "Refused", "make_handler", "parse_body", "serve"]
