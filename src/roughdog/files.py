"""Small text files: JSON read with a one-line reason on failure, and atomic writes."""

from __future__ import annotations

import collections
import json
import os
import tempfile
from pathlib import Path
from typing import Any

from roughdog import RoughdogError


def read_json(path: str | Path, *, max_bytes: int | None = None) -> Any:
    """The JSON document in `path`. A file over `max_bytes` is refused before it is parsed
    (read no further, so that a huge or endless file costs no memory), and so is a key given
    twice in one object (JSON would keep the last silently); anything unreadable, malformed
    or nested too deep raises RoughdogError naming the file."""
    p = Path(path)
    try:
        with p.open("rb") as f:
            data = f.read() if max_bytes is None else f.read(max_bytes + 1)
    except OSError as exc:
        raise RoughdogError(f"{p}: cannot read ({exc.strerror or exc})") from exc
    if max_bytes is not None and len(data) > max_bytes:
        raise RoughdogError(f"{p}: larger than {max_bytes} bytes, the most read")
    try:
        return json.loads(data, object_pairs_hook=_unique_keys)
    except RecursionError:
        raise RoughdogError(f"{p}: not valid JSON (nested too deep)") from None
    except ValueError as exc:  # bad JSON or UTF-8, an integer past Python's digit limit
        raise RoughdogError(f"{p}: not valid JSON ({exc})") from None


def _unique_keys(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    d = dict(pairs)
    if len(d) < len(pairs):
        twice = next(k for k, n in collections.Counter(k for k, _ in pairs).items() if n > 1)
        raise ValueError(f"key {twice[:40]!r} given twice in one object")
    return d


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_text_atomic(path: str | Path, text: str) -> Path:
    """Write `text` to a temp file beside `path`, synced, then rename it over `path`: a
    failure leaves any existing file whole and no temp file behind."""
    p = Path(path)
    if not p.parent.is_dir():
        raise RoughdogError(f"{p}: directory {p.parent} does not exist")
    fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", suffix=".tmp", dir=p.parent)
    try:
        os.fchmod(fd, 0o666 & ~_umask())  # as open() would make it, not mkstemp's 0600
        with os.fdopen(fd, "w") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, p)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return p


def check_output(
    path: str | Path, *, what: str, directory: bool = False, suffixes: tuple[str, ...] = ()
) -> Path:
    """Refuse, before any work, an output that could not be written: a file path that is a
    folder (or a folder path that is a file), a wrong suffix, or a place that takes no files
    (under a regular file, /proc, a read-only folder). The nearest existing folder is probed
    with a temporary file; missing folders are left to the writer to make."""
    p = Path(path)
    if suffixes and p.suffix.lower() not in suffixes:
        raise RoughdogError(f"{what} {p}: the name must end in {' or '.join(suffixes)}")
    if directory and p.exists() and not p.is_dir():
        raise RoughdogError(f"{what} {p}: exists and is not a folder")
    if not directory and p.is_dir():
        raise RoughdogError(f"{what} {p}: is a folder, not a file")
    folder = p if directory else p.parent
    while not folder.exists() and folder != folder.parent:
        folder = folder.parent
    if not folder.is_dir():
        raise RoughdogError(f"{what} {p}: {folder} is not a folder")
    try:
        fd, tmp = tempfile.mkstemp(prefix=".roughdog-probe.", dir=folder)
        os.close(fd)
        os.unlink(tmp)
    except OSError as exc:
        raise RoughdogError(
            f"{what} {p}: cannot write in {folder} ({exc.strerror or exc})"
        ) from None
    return p


__all__ = ["check_output", "read_json", "write_text_atomic"]
