"""The teaching page's HTTP surface, in process: the page, the map, the state, and errors
as JSON with a reason (never a traceback or a dropped connection)."""

import json
import threading
import urllib.error
import urllib.request

import pytest

from roughdog.experiments.courses import CourseSpec
from roughdog.teach.server import serve
from roughdog.teach.session import TeachSession


@pytest.fixture(scope="module")
def base_url(tmp_path_factory):
    session = TeachSession(CourseSpec("flat", 5.0), tmp_path_factory.mktemp("s") / "d.json")
    server = serve(session)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{server.server_address[1]}"
    server.shutdown()
    server.server_close()


def fetch(url, body=None):
    data = None if body is None else (body if isinstance(body, bytes) else json.dumps(body).encode())
    req = urllib.request.Request(url, data=data, method="GET" if data is None else "POST")
    try:
        with urllib.request.urlopen(req, timeout=60) as r:
            return r.status, r.headers.get("Content-Type"), r.read()
    except urllib.error.HTTPError as e:
        return e.code, e.headers.get("Content-Type"), e.read()


def test_page_map_and_state(base_url):
    code, kind, body = fetch(base_url + "/")
    assert code == 200 and kind.startswith("text/html") and b"<canvas" in body
    code, kind, body = fetch(base_url + "/map.png")
    assert code == 200 and body[:4] == b"\x89PNG"
    code, _, body = fetch(base_url + "/api/state")
    state = json.loads(body)
    assert code == 200 and state["map"]["nx"] > 0 and state["steps"]


@pytest.mark.parametrize("path, body, code, reason", [
    ("/api/nothing", None, 404, "no such page"),
    ("/api/nothing", {}, 404, "no such action"),
    ("/api/route", b"{not json", 400, "Expecting"),
    ("/api/route", [1, 2], 400, "JSON object"),
    ("/api/route", {"path_xy_m": [[0, 0]]}, 400, "at least two points"),
    ("/api/footstep", {"index": "x"}, 400, "invalid literal"),
    ("/api/footstep", {"index": 5, "foothold_xy_m": [9.0, 9.0]}, 400, "outside"),
])
def test_errors_are_json_with_a_reason(base_url, path, body, code, reason):
    got, kind, payload = fetch(base_url + path, body)
    assert got == code and kind == "application/json"
    assert reason in json.loads(payload)["error"]
