"""A small local web server for the teaching page: the page, the map image, a JSON API."""

from __future__ import annotations

import json
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from importlib import resources
from typing import Any

from roughdog import RoughdogError
from roughdog.teach.session import TeachSession


def _page() -> bytes:
    return resources.files("roughdog.teach").joinpath("page.html").read_bytes()


def make_handler(session: TeachSession) -> type[BaseHTTPRequestHandler]:
    png = session.map_png()

    class Handler(BaseHTTPRequestHandler):
        def log_message(self, *args: Any) -> None:  # keep the terminal for the user
            pass

        def _send(self, code: int, body: bytes, kind: str) -> None:
            self.send_response(code)
            self.send_header("Content-Type", kind)
            self.send_header("Content-Length", str(len(body)))
            self.send_header("Cache-Control", "no-store")
            self.end_headers()
            self.wfile.write(body)

        def _json(self, code: int, doc: dict) -> None:
            self._send(code, json.dumps(doc).encode(), "application/json")

        def do_GET(self) -> None:
            if self.path in ("/", "/index.html"):
                self._send(200, _page(), "text/html; charset=utf-8")
            elif self.path == "/map.png":
                self._send(200, png, "image/png")
            elif self.path == "/api/state":
                with session.lock:
                    self._json(200, session.state())
            else:
                self._json(404, {"error": f"no such page {self.path}"})

        def do_POST(self) -> None:
            try:
                n = int(self.headers.get("Content-Length", "0"))
                body = json.loads(self.rfile.read(n) or b"{}")
                if not isinstance(body, dict):
                    raise RoughdogError("expected a JSON object")
                with session.lock:
                    if self.path == "/api/route":
                        session.message = session.add_route(body.get("path_xy_m"))
                    elif self.path == "/api/footstep":
                        session.message = session.add_footstep(
                            int(body.get("index", -1)), body.get("foothold_xy_m"))
                    elif self.path == "/api/retrain":
                        session.message = session.retrain()
                    else:
                        self._json(404, {"error": f"no such action {self.path}"})
                        return
                    self._json(200, session.state())
            except (RoughdogError, ValueError, TypeError) as exc:
                self._json(400, {"error": str(exc)})

    return Handler


def serve(session: TeachSession, *, host: str = "127.0.0.1", port: int = 0) -> ThreadingHTTPServer:
    """A started-but-not-serving server (call `serve_forever`); port 0 picks a free one."""
    try:
        return ThreadingHTTPServer((host, port), make_handler(session))
    except OSError as exc:
        raise RoughdogError(f"cannot listen on {host}:{port} ({exc.strerror or exc})") from exc


__all__ = ["make_handler", "serve"]
