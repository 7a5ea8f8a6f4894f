"""Fuzzing course files: `load_npz` on archives built from mutated valid fields, on damaged
archives and on files that are no archive at all, and `HeightMap` on hostile values, either
load or raise RoughdogError, never anything else."""

import io
import struct
import tempfile
import tokenize
import zipfile
import zlib
from pathlib import Path

import numpy as np
import pytest
from fuzzvalues import FLOATS, fuzz_settings, json_values, refused_or_ok
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from roughdog import RoughdogError
from roughdog.terrain import HeightMap, load_npz

KEYS = ("heights", "resolution", "origin", "start", "goal", "terrain_id", "name")


def valid_fields() -> dict:
    rng = np.random.default_rng(0)
    return dict(
        heights=rng.uniform(0.0, 0.05, (20, 30)),
        resolution=np.float64(0.05),
        origin=np.array([0.0, 0.0]),
        start=np.array([0.3, 0.5, 0.0]),
        goal=np.array([1.2, 0.5]),
        terrain_id=np.str_("rocks"),
        name=np.str_("fuzz"),
    )


DTYPES = st.sampled_from(
    [
        np.float64,
        np.float32,
        np.float16,
        np.int8,
        np.int64,
        np.uint64,
        np.bool_,
        np.complex128,
        "U3",
        "S3",
        "M8[s]",
        "m8[s]",
    ]
)
SHAPES = hnp.array_shapes(min_dims=0, max_dims=3, min_side=0, max_side=4)


def odd_arrays():
    """Arrays of any dtype (object and structured ones too) and small shape, 0-d included."""
    return st.one_of(
        hnp.arrays(DTYPES, SHAPES),
        hnp.arrays(np.float64, SHAPES, elements=FLOATS),
        FLOATS.map(np.float64),
        FLOATS.map(lambda x: np.array([x])),
        st.sampled_from(
            [
                np.array([None, 1.0], dtype=object),
                np.array("0.005"),
                np.zeros(3, dtype=[("x", "f8"), ("y", "i4")]),
                np.array(b"\xff\xfe"),
                np.array([1e9, 1e9]),
                np.array([-1e9, 0.0, 0.0]),
                np.array([0.3, 0.5, 100.0]),
                np.array([0.3, 0.5, np.nan]),
                np.array(-0.05),
                np.array(1e300),
                np.array(0.0),
                np.array([0.05]),
                np.zeros((2, 2)),
                np.zeros((1, 100)),
                np.full((20, 30), np.inf),
                np.full((20, 30), 1e6),
                np.zeros((20, 30, 1)),
            ]
        ),
    )


@st.composite
def mutated_fields(draw) -> dict:
    fields = valid_fields()
    for _ in range(draw(st.integers(1, 3))):
        key = draw(st.sampled_from(KEYS + ("extra",)))
        action = draw(st.sampled_from(["replace", "replace", "drop"]))
        if action == "drop":
            fields.pop(key, None)
        else:
            fields[key] = draw(odd_arrays())
    return fields


def archive_bytes(fields: dict, compressed: bool) -> bytes:
    buf = io.BytesIO()
    (np.savez_compressed if compressed else np.savez)(buf, **fields)
    return buf.getvalue()


def load(data: bytes, name: str = "course.npz"):
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / name
        path.write_bytes(data)
        result = refused_or_ok(load_npz, path)
    assert isinstance(result, (HeightMap, RoughdogError, str)), result
    return result


@fuzz_settings(200)
@given(mutated_fields(), st.booleans())
def test_mutated_fields_load_or_are_refused(fields, compressed):
    result = load(archive_bytes(fields, compressed))
    if isinstance(result, HeightMap):  # a map that loads is a usable one
        assert np.isfinite(result.heights).all() and result.contains(*result.goal)


@fuzz_settings(150)
@given(st.booleans(), st.data())
def test_damaged_archives_are_refused_not_crashes(compressed, data):
    raw = bytearray(archive_bytes(valid_fields(), compressed))
    how = data.draw(st.sampled_from(["truncate", "flip", "splice", "zeros"]), label="damage")
    if how == "truncate":
        raw = raw[: data.draw(st.integers(0, len(raw) - 1), label="keep")]
    elif how == "flip":
        for _ in range(data.draw(st.integers(1, 8), label="n")):
            i = data.draw(st.integers(0, len(raw) - 1), label="at")
            raw[i] ^= data.draw(st.integers(1, 255), label="xor")
    elif how == "splice":
        i = data.draw(st.integers(0, len(raw)), label="at")
        raw[i:i] = data.draw(st.binary(min_size=1, max_size=64), label="bytes")
    else:
        i = data.draw(st.integers(0, len(raw) - 1), label="at")
        raw[i : i + 64] = bytes(min(64, len(raw) - i))
    load(bytes(raw))


@fuzz_settings(60)
@given(
    st.binary(max_size=512),
    st.sampled_from([b"", b"PK\x03\x04", b"\x93NUMPY", b"PK\x05\x06" + bytes(18)]),
)
def test_random_bytes_are_refused(noise, prefix):
    assert isinstance(load(prefix + noise), RoughdogError)


@fuzz_settings(40)
@given(odd_arrays())
def test_a_single_npy_is_refused(array):
    buf = io.BytesIO()
    np.save(buf, array, allow_pickle=True)
    assert isinstance(load(buf.getvalue()), RoughdogError)


def test_members_that_are_not_npy_arrays_are_refused(tmp_path):
    path = tmp_path / "course.npz"
    with zipfile.ZipFile(path, "w") as z:
        for key in KEYS:
            z.writestr(f"{key}.npy", b"not an array")
    with pytest.raises(RoughdogError, match="heights"):
        load_npz(path)


# ----------------------------------------------------------------------------- HeightMap
PYTHON_VALUES = st.one_of(
    json_values(6),
    st.just([[0.0, 0.0], [0.0]]),
    st.just({1, 2}),
    st.just(b"\x00"),
    st.just(object()),
)


@fuzz_settings(200)
@given(st.data())
def test_heightmap_takes_good_values_and_refuses_bad_ones(data):
    fields = {k: v for k, v in valid_fields().items()}
    fields["terrain_id"], fields["name"] = "rocks", "fuzz"
    for _ in range(data.draw(st.integers(1, 3), label="n")):
        key = data.draw(st.sampled_from(KEYS), label="key")
        fields[key] = data.draw(st.one_of(odd_arrays(), PYTHON_VALUES), label=key)
    result = refused_or_ok(HeightMap, **fields)
    if isinstance(result, HeightMap):
        assert result.heights.dtype == np.float64 and not result.heights.flags.writeable


# ----------------------------------------------------------------------------- found bugs
# Minimal cases of what the properties above found (see fuzzvalues.KNOWN_BUGS): each is bad
# input that escapes `load_npz` as something other than a RoughdogError.
def npy_bytes(array) -> bytes:
    buf = io.BytesIO()
    np.save(buf, array)
    return buf.getvalue()


def write_archive(path, members, compression=zipfile.ZIP_STORED):
    with zipfile.ZipFile(path, "w", compression) as z:
        for key, data in members.items():
            z.writestr(f"{key}.npy", data)
    return path


def patch_heights_member(path, *, local_at, central_at, value):
    """Overwrite a 2-byte field of heights.npy's zip headers (local and central directory)."""
    raw = bytearray(path.read_bytes())
    with zipfile.ZipFile(path) as z:
        info = z.getinfo("heights.npy")
    struct.pack_into(
        "<H",
        raw,
        info.header_offset + local_at,
        value(struct.unpack_from("<H", raw, info.header_offset + local_at)[0]),
    )
    at = raw.find(b"PK\x01\x02")
    while at != -1:
        n = struct.unpack_from("<H", raw, at + 28)[0]
        if raw[at + 46 : at + 46 + n] == b"heights.npy":
            struct.pack_into(
                "<H", raw, at + central_at, value(struct.unpack_from("<H", raw, at + central_at)[0])
            )
        at = raw.find(b"PK\x01\x02", at + 4)
    path.write_bytes(bytes(raw))


def members():
    return {k: npy_bytes(v) for k, v in valid_fields().items() if k in KEYS[:5]}


def corrupt_deflate(path):
    write_archive(path, members(), zipfile.ZIP_DEFLATED)
    raw = bytearray(path.read_bytes())
    with zipfile.ZipFile(path) as z:
        info = z.getinfo("heights.npy")
    raw[info.header_offset + 30 + len(info.filename) + len(info.extra)] = 0xFF  # block type 3
    path.write_bytes(bytes(raw))


def unbalanced_header(path):
    header = b"{'descr': '<f8', 'fortran_order': False, 'shape': (20, 30, }"
    header += b" " * (117 - len(header)) + b"\n"
    npy = b"\x93NUMPY\x01\x00" + struct.pack("<H", len(header)) + header + bytes(4800)
    write_archive(path, {**members(), "heights": npy})


def newer_zip_version(path):
    write_archive(path, members())
    patch_heights_member(path, local_at=4, central_at=6, value=lambda v: 90)


def encrypted_member(path):
    write_archive(path, members())
    patch_heights_member(path, local_at=6, central_at=8, value=lambda v: v | 1)


def unknown_compression(path):
    write_archive(path, members())
    patch_heights_member(path, local_at=8, central_at=10, value=lambda v: 99)


def bug(damage, escapes, where):
    return pytest.param(damage, id=damage.__name__)


@pytest.mark.parametrize(
    "damage",
    [
        bug(corrupt_deflate, zlib.error, "terrain/io.py:90, _declared_size"),
        bug(unbalanced_header, tokenize.TokenError, "from numpy's header parser, io.py:93"),
        bug(newer_zip_version, NotImplementedError, "from zipfile, terrain/io.py:72, np.load"),
        bug(encrypted_member, RuntimeError, "from zipfile, terrain/io.py:89, zip.open"),
        bug(unknown_compression, NotImplementedError, "from zipfile, terrain/io.py:89, zip.open"),
    ],
)
def test_damaged_zip_members_are_refused(tmp_path, damage):
    path = tmp_path / "course.npz"
    damage(path)
    with pytest.raises(RoughdogError):
        load_npz(path)


def test_ragged_heights_are_refused():
    fields = valid_fields()
    fields["heights"] = [[0.0, 0.0], [0.0]]
    with pytest.raises(RoughdogError, match="heights"):
        HeightMap(**fields)
