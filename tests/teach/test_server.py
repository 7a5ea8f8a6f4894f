"""The teaching page's HTTP surface, through the real server in a thread: the page, the map,
the state; errors as JSON with a reason; and hostile input (other origins, DNS rebinding,
no token, NaN, deep nesting, huge or short bodies) refused without touching the
demonstrations file, a traceback, or a thread held past the timeout."""

import json
import os
import re
import signal
import socket
import subprocess
import sys
import threading
import time
import urllib.error
import urllib.request

import numpy as np
import pytest

from roughdog.control.walk.config import WalkConfig
from roughdog.teach.server import MAX_BODY_BYTES, TOKEN_HEADER, serve
from roughdog.teach.session import TeachSession
from roughdog.terrain.courses import CourseSpec

TIMEOUT_S = 1.0  # the handler's socket timeout in these tests (the CLI's is 5 s)


class Served:
    def __init__(self, session, server):
        self.session, self.server, self.token = session, server, server.token
        self.port = server.server_address[1]
        self.url = f"http://127.0.0.1:{self.port}"


@pytest.fixture(scope="module")
def served(tmp_path_factory):
    session = TeachSession(
        CourseSpec("flat", 5.0),
        tmp_path_factory.mktemp("s") / "d.json",
        footsteps=WalkConfig().footstep_config(),
    )
    server = serve(session, timeout_s=TIMEOUT_S)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    yield Served(session, server)
    server.shutdown()
    server.server_close()


@pytest.fixture(scope="module")
def saved(served):
    """The demonstrations file holding one footstep advice: what refusals must leave alone."""
    step = served.session.state()["steps"][5]
    spot = np.array(step["box"]).mean(axis=0).tolist()
    code, _, _ = fetch(served, "/api/footstep", {"index": 5, "foothold_xy_m": spot})
    assert code == 200
    return served.session.path.read_bytes()


def fetch(served, path, body=None, headers=None):
    """GET (no body) or POST as the page does: JSON with the session's token."""
    data = body if body is None or isinstance(body, bytes) else json.dumps(body).encode()
    sent = {} if data is None else {"Content-Type": "application/json", TOKEN_HEADER: served.token}
    sent.update(headers or {})
    req = urllib.request.Request(
        served.url + path, data=data, headers=sent, method="GET" if data is None else "POST"
    )
    try:
        with urllib.request.urlopen(req, timeout=60) as r:
            return r.status, r.headers.get("Content-Type"), r.read()
    except urllib.error.HTTPError as e:
        return e.code, e.headers.get("Content-Type"), e.read()


def raw(served, request: bytes, wait_s: float = 10.0) -> tuple[bytes, float]:
    """Send bytes as they are; (whatever came back before the server closed, seconds taken)."""
    t0 = time.monotonic()
    got = []
    with socket.create_connection(("127.0.0.1", served.port), timeout=wait_s) as s:
        try:
            s.sendall(request)
            while chunk := s.recv(65536):
                got.append(chunk)
        except (ConnectionResetError, BrokenPipeError):
            pass
    return b"".join(got), time.monotonic() - t0


def post_head(served, length, kind="application/json", extra=""):
    head = (
        f"POST /api/footstep HTTP/1.1\r\nHost: 127.0.0.1:{served.port}\r\n"
        f"Content-Type: {kind}\r\n{TOKEN_HEADER}: {served.token}\r\n"
    )
    if length is not None:
        head += f"Content-Length: {length}\r\n"
    return (head + extra + "\r\n").encode()


def status_and_error(reply: bytes) -> tuple[int, str]:
    head, _, body = reply.partition(b"\r\n\r\n")
    return int(head.split()[1]), json.loads(body)["error"]


def test_page_map_and_state(served):
    code, kind, body = fetch(served, "/")
    assert code == 200 and kind.startswith("text/html") and b"<canvas" in body
    assert served.token.encode() in body and b"__ROUGHDOG_TOKEN__" not in body
    code, kind, body = fetch(served, "/map.png")
    assert code == 200 and body[:4] == b"\x89PNG"
    code, _, body = fetch(served, "/api/state")
    state = json.loads(body)
    assert code == 200 and state["map"]["nx"] > 0 and state["steps"]


@pytest.mark.parametrize(
    "path, body, code, reason",
    [
        ("/api/nothing", None, 404, "no such page"),
        ("/api/nothing", {}, 404, "no such action"),
        ("/api/route", b"{not json", 400, "Expecting"),
        ("/api/route", [1, 2], 400, "JSON object"),
        ("/api/route", {"path_xy_m": [[0.3, 0]]}, 400, "at least two points"),
        ("/api/footstep", {"index": "x"}, 400, "expected an integer, got str"),
        ("/api/footstep", {"index": 5, "foothold_xy_m": [1.0, 0.3]}, 400, "outside"),
    ],
)
def test_errors_are_json_with_a_reason(served, path, body, code, reason):
    got, kind, payload = fetch(served, path, body)
    assert got == code and kind == "application/json"
    assert reason in json.loads(payload)["error"]


def test_other_origins_and_hosts_are_refused(served, saved, capsys):
    good = {"index": 5, "foothold_xy_m": [0.52, -0.07]}
    for headers, reason in [
        ({"Origin": "http://evil.example"}, "not allowed"),  # another web page's POST
        ({"Origin": "null"}, "not allowed"),  # a sandboxed frame or file
        ({"Host": f"evil.example:{served.port}"}, "Host"),  # DNS rebinding
        ({"Host": "127.0.0.1:1"}, "Host"),
        ({TOKEN_HEADER: ""}, "Token"),
        ({TOKEN_HEADER: "wrong" + served.token}, "Token"),
    ]:
        code, kind, payload = fetch(served, "/api/footstep", good, headers)
        assert (code, kind) == (403, "application/json"), headers
        assert reason in json.loads(payload)["error"]
    code, _, _ = fetch(served, "/api/footstep", good, {"Content-Type": "text/plain"})
    assert code == 415
    assert served.session.path.read_bytes() == saved

    # A rebound name cannot read the page (it holds the token) or the state either.
    for path in ("/", "/api/state"):
        code, _, payload = fetch(served, path, headers={"Host": f"evil.example:{served.port}"})
        assert code == 403 and served.token.encode() not in payload
    reply, _ = raw(served, b"GET / HTTP/1.0\r\n\r\n")  # no Host at all
    assert status_and_error(reply)[0] == 403
    code, _, _ = fetch(
        served,
        "/api/state",
        headers={"Host": f"localhost:{served.port}", "Origin": f"http://localhost:{served.port}"},
    )
    assert code == 200
    assert capsys.readouterr().err == ""


@pytest.mark.parametrize(
    "body, reason",
    [
        (b'{"index": 5, "foothold_xy_m": [NaN, NaN]}', "NaN is not JSON"),
        (b'{"index": 5, "foothold_xy_m": [Infinity, 0]}', "Infinity is not JSON"),
        (b'{"index": 5, "foothold_xy_m": [-Infinity, 0]}', "Infinity is not JSON"),
        (b'{"index": 5, "foothold_xy_m": [1e999, 0]}', "not a finite number"),
        (b"[" * 100_000 + b"]" * 100_000, "nested too deep"),
        (b'{"a": ' * 100_000 + b"1" + b"}" * 100_000, "nested too deep"),
        (b"\xff\xfe", "bad JSON"),
        (b"", "bad JSON"),
        (b'{"index": true, "foothold_xy_m": [0.52, -0.07]}', "expected an integer, got bool"),
        (b'{"index": 5.0, "foothold_xy_m": [0.52, -0.07]}', "expected an integer, got float"),
        (b'{"index": [5], "foothold_xy_m": [0.52, -0.07]}', "expected an integer, got list"),
        (b'{"foothold_xy_m": [0.52, -0.07]}', "expected an integer, got null"),
        (b'{"index": 5, "foothold_xy_m": [null, null]}', "[x, y] pairs of numbers"),
        (b'{"index": 5, "foothold_xy_m": [true, false]}', "[x, y] pairs of numbers"),
        (b'{"index": 5, "foothold_xy_m": "0.5,0"}', "[x, y] pairs of numbers"),
        (b'{"index": 5, "foothold_xy_m": [0.52, -0.07, 0]}', "[x, y] pairs of numbers"),
        (b'{"index": 5, "foothold_xy_m": [0.52, 1' + b"0" * 400 + b"]}", "finite coordinates"),
        (b'{"index": 5, "foothold_xy_m": [0.52, 40.0]}', "leaves the map"),
        (b'{"index": 5, "foothold_xy_m": [-3.0, -0.07]}', "leaves the map"),
    ],
)
def test_bad_footstep_values_are_refused(served, saved, capsys, body, reason):
    code, kind, payload = fetch(served, "/api/footstep", body)
    assert (code, kind) == (400, "application/json")
    assert reason in json.loads(payload)["error"]
    assert served.session.path.read_bytes() == saved
    assert capsys.readouterr().err == ""


@pytest.mark.parametrize(
    "path_xy_m, reason",
    [
        ([[0.25, 0.0], [1.0, 0.0], [2.1, 9.0]], "leaves the map"),  # past the goal, off the map
        ([[0.25, 0.0], [-1.0, 0.0], [2.1, 0.0]], "leaves the map"),
        ([[0.25, 0.0], [2.1, "0"]], "[x, y] pairs of numbers"),
        ([[0.25, 0.0], [2.1, 0.0, 0.0]], "[x, y] pairs of numbers"),
        ({"x": [0.25, 2.1]}, "got dict"),
        ([[0.25 + 1e-4 * k, 0.0] for k in range(1001)] + [[2.1, 0.0]], "at most 1000 points"),
    ],
)
def test_bad_routes_are_refused(served, saved, path_xy_m, reason):
    code, _, payload = fetch(served, "/api/route", {"path_xy_m": path_xy_m})
    assert code == 400 and reason in json.loads(payload)["error"]
    assert served.session.path.read_bytes() == saved


@pytest.mark.parametrize(
    "request_, code, reason",
    [
        ("huge", 413, "over"),
        ("oversized", 413, "over"),
        ("no-length", 411, "Content-Length"),
        ("bad-length", 400, "Content-Length"),
        ("negative-length", 400, "Content-Length"),
        ("short", 408, "shorter"),
    ],
)
def test_bad_bodies_are_answered_within_the_timeout(served, saved, capsys, request_, code, reason):
    message = {
        "huge": post_head(served, 1_000_000_000_000),
        "oversized": post_head(served, MAX_BODY_BYTES + 1) + b"[" * (MAX_BODY_BYTES + 1),
        "no-length": post_head(served, None) + b"{}",
        "bad-length": post_head(served, "12abc") + b"{}",
        "negative-length": post_head(served, -5) + b"{}",
        "short": post_head(served, 100) + b'{"index": 5',
    }[request_]
    reply, took_s = raw(served, message)
    assert took_s < TIMEOUT_S + 3
    if reply or request_ != "oversized":  # the oversized sender may see a reset instead
        got, error = status_and_error(reply)
        assert got == code and reason in error
    assert served.session.path.read_bytes() == saved
    assert fetch(served, "/api/state")[0] == 200  # and the server goes on serving
    time.sleep(0.1)
    assert capsys.readouterr().err == ""


@pytest.mark.parametrize(
    "request_, code",
    [
        (b"GARBAGE\r\n\r\n", 400),
        (b"GET / HTTX/1.0\r\n\r\n", 400),
        (b"GET / HTTP/9.9\r\n\r\n", 505),
        (b"PUT /api/route HTTP/1.0\r\n\r\n", 501),
        (b"GET / HTTP/1.1\r\nX: " + b"y" * 70_000 + b"\r\n\r\n", 431),
    ],
)
def test_malformed_requests_get_a_json_reason(served, request_, code):
    reply, _ = raw(served, request_)
    assert status_and_error(reply)[0] == code


def test_silent_clients_are_let_go(served):
    t0 = time.monotonic()
    with socket.create_connection(("127.0.0.1", served.port), timeout=10) as s:
        assert s.recv(100) == b""  # closed by the server after its timeout, nothing sent
    assert time.monotonic() - t0 < TIMEOUT_S + 3
    assert fetch(served, "/api/state")[0] == 200


def test_ctrl_c_stops_the_server_with_a_request_open(tmp_path):
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "roughdog.cli",
            "teach",
            "flat",
            "--height-cm",
            "5",
            "-o",
            str(tmp_path / "d.json"),
            "--no-browser",
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "PYTHONFAULTHANDLER": "1"},
        # Ctrl-C as from a terminal, even when the suite runs as a background job (which
        # starts with SIGINT ignored, and Python then never raises KeyboardInterrupt)
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    try:
        port = int(re.search(r"127\.0\.0\.1:(\d+)/", proc.stdout.readline()).group(1))
        urllib.request.urlopen(f"http://127.0.0.1:{port}/api/state", timeout=30).close()
        with socket.create_connection(("127.0.0.1", port)) as s:
            s.sendall(b"POST /api/retrain HTTP/1.1\r\nHost: 127.0.0.1:%d\r\n" % port)
            time.sleep(0.3)  # a handler thread now waits on the rest of the request
            os.kill(proc.pid, signal.SIGINT)
            try:
                code = proc.wait(timeout=10)
            except subprocess.TimeoutExpired:  # say where it hangs: every thread's stack
                proc.send_signal(signal.SIGABRT)
                proc.wait(timeout=10)
                raise AssertionError("teach did not stop:\n" + proc.stderr.read()) from None
            assert code == 0
        assert "Traceback" not in proc.stderr.read()
    finally:
        proc.kill()
        proc.wait()
