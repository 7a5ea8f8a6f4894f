"""The worst inputs a user can hand the CLI are refused within 1 GiB (issue 22): each runs in
a fresh interpreter that calls `roughdog.cli.main` and then reports its peak resident memory.
A watchdog in the child stops it past 1.5 GiB (and an 8 GiB address-space limit backs it up),
so that a regression fails its test instead of taking the machine's memory."""

import io
import os
import struct
import subprocess
import sys
import textwrap
import zipfile
import zlib

import numpy as np
import pytest

GIB = 1 << 30
WRAPPER = textwrap.dedent("""
    import os, resource, sys, threading, time

    def watchdog():  # a regression fails the test, not the machine
        page = os.sysconf("SC_PAGE_SIZE")
        while True:
            with open("/proc/self/statm") as f:
                if int(f.read().split()[1]) * page > 3 << 29:
                    print("maxrss_kib", resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
                    print("watchdog: past 1.5 GiB, stopped", file=sys.stderr, flush=True)
                    sys.stdout.flush()
                    os._exit(3)
            time.sleep(0.005)

    threading.Thread(target=watchdog, daemon=True).start()
    resource.setrlimit(resource.RLIMIT_AS, (8 << 30, 8 << 30))
    from roughdog.cli import main
    try:
        code = main(sys.argv[1:])
    except SystemExit as exc:
        code = exc.code
    print("maxrss_kib", resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
    sys.exit(code)
""")


def run(*args, cwd):
    env = {**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}
    r = subprocess.run(
        [sys.executable, "-c", WRAPPER, *map(str, args)],
        capture_output=True,
        text=True,
        cwd=cwd,
        env=env,
        timeout=300,
    )
    lines = [ln for ln in r.stdout.splitlines() if ln.startswith("maxrss_kib ")]
    rss = int(lines[-1].split()[1]) * 1024 if lines else None
    return r, rss


def refused_in_1_gib(r, rss, needle):
    assert r.returncode == 2, (r.returncode, r.stderr[-2000:])
    assert "Traceback" not in r.stderr and len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert needle in r.stderr, r.stderr
    assert rss is not None and rss < GIB, f"peak RSS {rss / GIB:.2f} GiB"


# ----------------------------------------------------------------------------- course files
def _npy_header(shape, descr="<f8") -> bytes:
    header = repr({"descr": descr, "fortran_order": False, "shape": shape}).encode()
    header += b" " * (-(len(header) + 11) % 64) + b"\n"
    return b"\x93NUMPY\x01\x00" + struct.pack("<H", len(header)) + header


def _write_zip(path, members: dict) -> None:
    """A deflated zip of members given as (compressed bytes, crc32, size) each."""
    out, central = bytearray(), bytearray()
    for name, (data, crc, size) in members.items():
        name = name.encode()
        fields = struct.pack("<HHHHHIII", 20, 0, 8, 0, 0x21, crc, len(data), size)
        central += (
            struct.pack("<IH", 0x02014B50, 20)
            + fields
            + struct.pack("<HHHHHII", len(name), 0, 0, 0, 0, 0, len(out))
            + name
        )
        out += struct.pack("<I", 0x04034B50) + fields + struct.pack("<HH", len(name), 0)
        out += name + data
    end = struct.pack(
        "<IHHHHIIH", 0x06054B50, 0, 0, len(members), len(members), len(central), len(out), 0
    )
    path.write_bytes(bytes(out + central + end))


def _deflated(data: bytes):
    c = zlib.compressobj(6, zlib.DEFLATED, -15)
    return c.compress(data) + c.flush(), zlib.crc32(data), len(data)


def _small_members(nx: int, ny: int, res: float) -> dict:
    fields = dict(
        resolution=np.float64(res),
        origin=np.zeros(2),
        start=np.array([0.25, ny * res / 2, 0.0]),
        goal=np.array([nx * res / 2, ny * res / 2]),
    )
    members = {}
    for key, value in fields.items():
        buf = io.BytesIO()
        np.save(buf, value)
        members[f"{key}.npy"] = _deflated(buf.getvalue())
    return members


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    d = tmp_path_factory.mktemp("worst")
    # 20000 x 20000 float64 zeros: 3.2 GB of heights in a 3 MB file. Rows are deflated 100
    # at a time with a full flush after each block, so one block's bytes serve for all.
    ny = nx = 20_000
    header = _npy_header((ny, nx))
    c = zlib.compressobj(6, zlib.DEFLATED, -15)
    block = bytes(100 * nx * 8)
    head = c.compress(header) + c.flush(zlib.Z_FULL_FLUSH)
    body = c.compress(block) + c.flush(zlib.Z_FULL_FLUSH)
    crc = zlib.crc32(header)
    for _ in range(ny // 100):
        crc = zlib.crc32(block, crc)
    heights = head + body * (ny // 100) + c.flush(zlib.Z_FINISH)
    _write_zip(
        d / "zeros.npz",
        {"heights.npy": (heights, crc, len(header) + ny * nx * 8), **_small_members(nx, ny, 0.005)},
    )
    # 38 KB whose heights header declares 100000 x 100000 float64 (80 GB).
    with zipfile.ZipFile(d / "liar.npz", "w") as z:
        z.writestr("heights.npy", _npy_header((100_000, 100_000)) + bytes(38_000))
        for name, (data, _, _) in _small_members(400, 160, 0.005).items():
            z.writestr(name, zlib.decompress(data, -15))
    # 10^6 route points (12 MB, under the 16 MB the reader takes).
    route = "[" + ",".join(["[0.25,0.0]"] * 1_000_000) + "]"
    (d / "demos.json").write_text(
        '{"format": "roughdog-demos/1", "courses": {"c": {"terrain": "flat"}}, '
        '"route_advice": [{"course": "c", "path_xy_m": ' + route + "}]}"
    )
    spec = (
        'name = "worst"\nseeds = {seeds}\n[[courses]]\nterrain = "flat"\n{boards}\n'
        '[configs.quick]\nbehaviour = "stand"\n'
    )
    (d / "seeds.toml").write_text(spec.format(seeds="100000000", boards=""))
    (d / "boards.toml").write_text(
        spec.format(seeds="[0]", boards="board_seeds = {first = 0, count = 100000000}")
    )
    # 700 x 700 cells at 5 mm (within MAX_CELLS) whose goal is too near the far edge to be
    # reached, refused only by the route planner; and 1000 x 1000, refused by its size.
    for name, n, res in (("wide.npz", 700, 0.005), ("huge.npz", 1000, 0.005)):
        np.savez(
            d / name,
            heights=np.zeros((n, n)),
            resolution=res,
            origin=np.array([0.0, -(n - 1) * res / 2]),
            start=np.array([0.25, 0.0, 0.0]),
            goal=np.array([(n - 1) * res - 0.05, 0.0]),
        )
    return d


def test_the_big_files_are_small_on_disk(files):
    assert (files / "zeros.npz").stat().st_size < 4_000_000
    assert (files / "liar.npz").stat().st_size < 40_000
    with zipfile.ZipFile(files / "zeros.npz") as z:  # a well-formed archive, CRC included
        assert z.getinfo("heights.npy").file_size == 128 + 20_000 * 20_000 * 8
        with z.open("heights.npy") as f:
            assert np.lib.format.read_magic(f) == (1, 0)
            assert np.lib.format.read_array_header_1_0(f)[0] == (20_000, 20_000)
            assert f.read(1 << 20) == bytes(1 << 20)
    with np.load(files / "zeros.npz") as archive:
        assert float(archive["resolution"]) == 0.005


@pytest.mark.parametrize(
    "args, needle",
    [
        pytest.param(["terrain", "show", "zeros.npz", "-o", "out.png"], "heights", id="zeros-show"),
        pytest.param(["cross", "zeros.npz", "--time-limit", "0.05"], "heights", id="zeros-cross"),
        pytest.param(["cross", "liar.npz", "--time-limit", "0.05"], "heights", id="liar-cross"),
        pytest.param(["stand", "liar.npz"], "heights", id="liar-stand"),
        pytest.param(
            ["learn-costs", "demos.json", "-o", "out.json"], "path_xy_m", id="million-point-route"
        ),
        pytest.param(["campaign", "seeds.toml", "--out", "camp"], "seeds", id="seeds-1e8"),
        pytest.param(["campaign", "boards.toml", "--out", "camp"], "board_seeds", id="boards-1e8"),
    ],
)
def test_the_worst_inputs_are_refused_in_under_1_gib(files, args, needle):
    r, rss = run(*args, cwd=files)
    refused_in_1_gib(r, rss, needle)
    assert not (files / "out.png").exists() and not (files / "camp").exists()


# ----------------------------------------------------------------------------- found bugs
def test_a_big_map_whose_goal_cannot_be_reached_is_refused_in_under_1_gib(files):
    r, rss = run("cross", "wide.npz", "--time-limit", "0.05", cwd=files)
    refused_in_1_gib(r, rss, "route")
    r, rss = run("cross", "huge.npz", "--time-limit", "0.05", cwd=files)
    refused_in_1_gib(r, rss, "heights")


@pytest.mark.parametrize(
    "args",
    [
        pytest.param(["campaign", "/dev/zero", "--out", "camp"], id="campaign-spec"),
        pytest.param(
            ["cross", "flat", "--costs", "/dev/zero", "--time-limit", "0.05"], id="cross-costs"
        ),
        pytest.param(
            ["teach", "flat", "--costs", "/dev/zero", "-o", "d.json", "--no-browser"],
            id="teach-costs",
        ),
    ],
)
def test_an_endless_input_is_refused_in_under_1_gib(files, args):
    r, rss = run(*args, cwd=files)
    refused_in_1_gib(r, rss, "/dev/zero")
