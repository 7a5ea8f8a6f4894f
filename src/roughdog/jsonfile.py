"""Reading a JSON file with a one-line reason when it cannot be read or parsed."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from roughdog import RoughdogError


def read_json(path: str | Path) -> Any:
    p = Path(path)
    try:
        return json.loads(p.read_text())
    except OSError as exc:
        raise RoughdogError(f"{p}: cannot read ({exc.strerror or exc})") from exc
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise RoughdogError(f"{p}: not valid JSON ({exc})") from exc


__all__ = ["read_json"]
