"""Terrain `.npz` files, the project's interchange format (DESIGN section 3).

Keys: heights (ny, nx), resolution, origin (2,), start (3,), goal (2,), and optional
terrain_id, name (strings). Files written by other tools load (float32, 0-d or 1-element
scalars, numpy string arrays, missing optional keys); malformed ones are refused with a
RoughdogError naming the file, the key and the problem. Saving is atomic.
"""

from __future__ import annotations

import os
import tempfile
import tokenize
import zipfile
import zlib
from pathlib import Path

import numpy as np

from roughdog import RoughdogError
from roughdog.terrain.heightmap import MAX_CELLS, HeightMap

REQUIRED_KEYS = ("heights", "resolution", "origin", "start", "goal")
# What a damaged or hostile archive raises from zipfile, zlib and numpy's header parser
# (an unsupported compression or zip version, an encrypted member, a garbled header).
_UNREADABLE = (
    ValueError,
    OSError,
    EOFError,
    KeyError,
    zipfile.BadZipFile,
    zlib.error,
    NotImplementedError,
    RuntimeError,
    SyntaxError,
    tokenize.TokenError,
)
OPTIONAL_KEYS = ("terrain_id", "name")


def save_npz(hm: HeightMap, path: str | os.PathLike) -> Path:
    """Write `hm` to exactly `path` (no suffix added), atomically: a temp file in the same
    directory is renamed over the target, so a failure leaves any existing file intact."""
    path = Path(path)
    if not path.parent.is_dir():
        raise RoughdogError(f"{path}: directory {path.parent} does not exist")
    fd, tmp_name = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as f:  # a file object: np.savez appends no ".npz"
            np.savez(
                f,
                heights=np.asarray(hm.heights, dtype=np.float64),
                resolution=np.float64(hm.resolution),
                origin=np.asarray(hm.origin, dtype=np.float64),
                start=np.asarray(hm.start, dtype=np.float64),
                goal=np.asarray(hm.goal, dtype=np.float64),
                terrain_id=np.str_(hm.terrain_id),
                name=np.str_(hm.name),
            )
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp_name, path)
    except BaseException:
        try:
            os.unlink(tmp_name)
        except FileNotFoundError:
            pass
        raise
    return path


def _string(value: np.ndarray, key: str) -> str:
    """A str from a 0-d / 1-element numpy str or bytes array."""
    if value.size != 1 or value.dtype.kind not in "US":
        raise RoughdogError(
            f"{key}: expected a string, got dtype {value.dtype} shape {value.shape}"
        )
    item = value.reshape(()).item()
    return item.decode("utf-8", errors="replace") if isinstance(item, bytes) else str(item)


def load_npz(path: str | os.PathLike) -> HeightMap:
    """Read a terrain file into a validated HeightMap; refuses anything malformed."""
    path = Path(path)
    if not path.is_file():
        raise RoughdogError(f"{path}: no such terrain file")
    try:
        archive = np.load(path, allow_pickle=False)
    except _UNREADABLE as exc:
        raise RoughdogError(f"{path}: not a readable .npz archive ({exc})") from None
    if not isinstance(archive, np.lib.npyio.NpzFile):
        raise RoughdogError(f"{path}: a single .npy array, not an .npz archive")
    try:
        with archive:
            fields = _fields(archive)
        return HeightMap(**fields)
    except RoughdogError as exc:
        raise RoughdogError(f"{path}: {exc}") from None


def _declared_size(archive: np.lib.npyio.NpzFile, key: str) -> int:
    """The number of elements an archive member's .npy header declares, read before the
    array itself, so that a small file cannot make us allocate a huge one."""
    try:
        with archive.zip.open(f"{key}.npy") as f:
            version = np.lib.format.read_magic(f)
            read = (
                np.lib.format.read_array_header_1_0
                if version == (1, 0)
                else np.lib.format.read_array_header_2_0
            )
            shape, _, dtype = read(f)
    except _UNREADABLE as exc:
        raise RoughdogError(f"{key}: unreadable ({exc})") from None
    return int(np.prod(shape, dtype=object)) * max(1, dtype.itemsize // 8)


def _fields(archive: np.lib.npyio.NpzFile) -> dict[str, object]:
    """HeightMap keyword arguments from an open archive; string keys decoded."""
    fields: dict[str, object] = {}
    for key in REQUIRED_KEYS + OPTIONAL_KEYS:
        if key not in archive.files:
            if key in REQUIRED_KEYS:
                raise RoughdogError(f"missing required key '{key}'")
            continue
        limit = MAX_CELLS if key == "heights" else 1024
        if _declared_size(archive, key) > limit:
            raise RoughdogError(f"{key}: declares more than {limit} elements")
        try:
            value = archive[key]
        except _UNREADABLE as exc:
            raise RoughdogError(f"{key}: unreadable ({exc})") from None
        fields[key] = _string(value, key) if key in OPTIONAL_KEYS else value
    return fields
