"""Terrain .npz files: exact round trip, foreign writers, refusal of malformed files, atomicity."""

import numpy as np
import pytest

from roughdog import RoughdogError
from roughdog.terrain import HeightMap, load_npz, make_course, save_npz


def good_fields():
    rng = np.random.default_rng(0)
    return dict(
        heights=rng.uniform(0, 0.1, (12, 30)),
        resolution=np.float64(0.005),
        origin=np.array([0.0025, -0.03]),
        start=np.array([0.02, 0.0, 0.1]),
        goal=np.array([0.12, 0.0]),
    )


def test_round_trip_is_exact(tmp_path):
    hm = make_course("rocks", height_m=0.08, seed=3)
    path = save_npz(hm, tmp_path / "rocks.npz")
    assert path == tmp_path / "rocks.npz" and sorted(p.name for p in tmp_path.iterdir()) == [
        "rocks.npz"
    ]
    back = load_npz(path)
    np.testing.assert_array_equal(back.heights, hm.heights)
    for field in ("origin", "start", "goal"):
        np.testing.assert_array_equal(getattr(back, field), getattr(hm, field))
    assert (back.resolution, back.terrain_id, back.name) == (hm.resolution, "rocks", hm.name)


def test_no_second_suffix_and_any_name(tmp_path):
    hm = HeightMap(**good_fields())
    save_npz(hm, tmp_path / "board")
    save_npz(hm, tmp_path / "board.npz")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["board", "board.npz"]
    assert load_npz(tmp_path / "board").terrain_id == ""


def test_files_from_plain_np_savez_load(tmp_path):
    f = good_fields()
    path = tmp_path / "foreign.npz"
    np.savez(
        path,
        heights=f["heights"].astype(np.float32),
        resolution=np.array([0.005], np.float32),
        origin=f["origin"].astype(np.float32),
        start=f["start"],
        goal=f["goal"].tolist(),
        terrain_id=np.array("steps"),
        name=np.array([b"held-out 3"]),
    )
    hm = load_npz(path)
    assert hm.heights.dtype == np.float64 and hm.resolution == pytest.approx(0.005)
    np.testing.assert_allclose(hm.heights, f["heights"], atol=1e-7)
    assert (hm.terrain_id, hm.name) == ("steps", "held-out 3")
    path2 = tmp_path / "minimal.npz"
    np.savez(path2, **{k: f[k] for k in ("heights", "origin", "start", "goal")}, resolution=0.005)
    assert load_npz(path2).name == ""


@pytest.mark.parametrize(
    "key, change, problem",
    [
        ("heights", None, "missing"),
        ("goal", None, "missing"),
        ("heights", np.full((12, 30), np.nan), "NaN"),
        ("heights", np.zeros((12, 30, 2)), "shape"),
        ("origin", np.zeros((2, 1)), "shape"),
        ("start", np.array([9.0, 0.0, 0.0]), "off the map"),
        ("goal", np.array([0.12, 4.0]), "off the map"),
        ("resolution", np.float64(3.0), "outside"),
        ("resolution", np.float64(1e-6), "outside"),
        ("terrain_id", np.arange(3), "string"),
        ("name", np.array(["a", "b"]), "string"),
    ],
)
def test_malformed_files_are_refused_naming_file_and_key(tmp_path, key, change, problem):
    fields = good_fields()
    if change is None:
        del fields[key]
    else:
        fields[key] = change
    path = tmp_path / "bad.npz"
    np.savez(path, **fields)
    with pytest.raises(RoughdogError) as info:
        load_npz(path)
    message = str(info.value)
    assert "bad.npz" in message and key in message and problem in message and "\n" not in message


def test_object_arrays_are_refused(tmp_path):
    fields = good_fields() | {"name": np.array([{"x": 1}], dtype=object)}
    path = tmp_path / "pickled.npz"
    np.savez(path, **fields)
    with pytest.raises(RoughdogError, match="name"):
        load_npz(path)


@pytest.mark.parametrize(
    "content, problem",
    [
        (None, "no such"),
        (b"this is not a zip archive at all", "not a readable"),
        ("npy", "single .npy"),
    ],
)
def test_not_an_npz_or_missing_file(tmp_path, content, problem):
    path = tmp_path / "thing.npz"
    if content == "npy":
        with open(path, "wb") as f:
            np.save(f, np.zeros(3))
    elif content is not None:
        path.write_bytes(content)
    with pytest.raises(RoughdogError, match=problem) as info:
        load_npz(path)
    assert "thing.npz" in str(info.value)


def test_failed_save_leaves_existing_file_intact(tmp_path, monkeypatch):
    path = tmp_path / "course.npz"
    original = make_course("steps", height_m=0.05, seed=0)
    save_npz(original, path)
    before = path.read_bytes()

    def broken_savez(file, **arrays):
        file.write(b"half a file")
        raise OSError("disk full")

    monkeypatch.setattr(np, "savez", broken_savez)
    with pytest.raises(OSError, match="disk full"):
        save_npz(make_course("barrier", height_m=0.05, seed=0), path)
    assert path.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["course.npz"]  # no temp file left behind


def test_save_into_missing_directory_is_refused(tmp_path):
    with pytest.raises(RoughdogError, match="does not exist"):
        save_npz(HeightMap(**good_fields()), tmp_path / "nowhere" / "x.npz")


def _write_npz(path, heights, **over):
    keys = dict(
        heights=heights, resolution=0.005, origin=[0.0, 0.0], start=[0.5, 0.5, 0.0], goal=[1.0, 0.5]
    )
    keys.update(over)
    np.savez_compressed(path, **keys)


def test_a_small_file_declaring_a_huge_grid_is_refused_before_it_is_read(tmp_path):
    """20000 x 2000 zeros compress to a few hundred kB; the header is read, not the array."""
    path = tmp_path / "big.npz"
    _write_npz(path, np.zeros((20000, 2000)))
    assert path.stat().st_size < 1_000_000
    with pytest.raises(RoughdogError, match="heights: declares more than"):
        load_npz(path)


def test_a_lying_header_cannot_make_us_allocate(tmp_path):
    """A (100000, 100000) header over a few bytes of data: refused from the header."""
    import io
    import zipfile

    buf = io.BytesIO()
    np.lib.format.write_array_header_1_0(
        buf, {"descr": "<f8", "fortran_order": False, "shape": (100000, 100000)}
    )
    path = tmp_path / "lie.npz"
    with zipfile.ZipFile(path, "w") as z:
        z.writestr("heights.npy", buf.getvalue() + b"\0" * 64)
        for key, value in (
            ("resolution", 0.005),
            ("origin", [0.0, 0.0]),
            ("start", [0.5, 0.5, 0.0]),
            ("goal", [1.0, 0.5]),
        ):
            b = io.BytesIO()
            np.save(b, np.asarray(value))
            z.writestr(f"{key}.npy", b.getvalue())
    with pytest.raises(RoughdogError, match="declares more than"):
        load_npz(path)


@pytest.mark.parametrize(
    "heights, over, message",
    [
        (np.full((200, 300), 1e6), {}, "heights: 1e\\+06 m from zero"),
        (np.zeros((200, 300)), {"start": [0.5, 0.5, 1e300]}, "start: yaw"),
    ],
)
def test_absurd_heights_and_yaws_are_refused(tmp_path, heights, over, message):
    _write_npz(tmp_path / "x.npz", heights, **over)
    with pytest.raises(RoughdogError, match=message):
        load_npz(tmp_path / "x.npz")
