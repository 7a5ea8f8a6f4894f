"""Shared pieces of the fuzz suite: deterministic settings, hostile values, and the check that
bad input is refused with a RoughdogError and nothing else (issue 22).

Bugs the fuzzing found and their owners have not fixed yet are listed in `KNOWN_BUGS`, each
with a minimal strict-xfail test beside the property that found it: the property tolerates
exactly that exception at exactly that place, so it keeps running over everything else. When a
bug is fixed its xfail test passes (and fails, being strict): delete both it and its entry.
"""

from __future__ import annotations

import math
import traceback
from pathlib import Path

from hypothesis import HealthCheck, settings
from hypothesis import strategies as st

from roughdog import RoughdogError

SRC = Path(__file__).resolve().parents[2] / "src" / "roughdog"


def fuzz_settings(max_examples: int) -> settings:
    """Deterministic (derandomized, no example database) and small enough for CI."""
    return settings(
        derandomize=True,
        database=None,
        deadline=None,
        max_examples=max_examples,
        suppress_health_check=[
            HealthCheck.too_slow,
            HealthCheck.filter_too_much,
            HealthCheck.data_too_large,
        ],
    )


# ----------------------------------------------------------------------------- values
HUGE_INTS = st.sampled_from(
    [
        2**31,
        2**32 - 1,
        2**32,
        2**53 + 1,
        2**63 - 1,
        2**63,
        2**64,
        -(2**63),
        -(2**64),
        10**20,
        10**309,
        -(10**309),
    ]
)
SMALL_INTS = st.integers(min_value=-3, max_value=12)
INTS = st.one_of(SMALL_INTS, HUGE_INTS, st.sampled_from([10_001, 100_000_000]))
FLOATS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from(
        [
            math.nan,
            math.inf,
            -math.inf,
            -0.0,
            1e-300,
            5e-324,
            1e308,
            0.005,
            0.2,
            0.2000001,
            30.0,
            30.0000001,
        ]
    ),
)
TEXT = st.one_of(
    st.text(max_size=12),
    st.sampled_from(
        [
            "",
            " ",
            "flat",
            "rocks",
            "stand",
            "walk",
            "hw",
            "ideal",
            "A",
            "B",
            "FL",
            "x.npz",
            "../x.npz",
            "/proc/x.npz",
            "\n",
            "nan",
            "inf",
            "1e309",
            "roughdog-demos/1",
        ]
    ),
)


def json_values(max_leaves: int = 10):
    """Any JSON document Python's json reads: None, booleans, ints (huge ones too), floats
    (NaN and infinities too, which Python writes and reads), strings, lists, objects."""
    leaf = st.one_of(st.none(), st.booleans(), INTS, FLOATS, TEXT)
    return st.recursive(
        leaf,
        lambda inner: st.one_of(
            st.lists(inner, max_size=4), st.dictionaries(TEXT, inner, max_size=4)
        ),
        max_leaves=max_leaves,
    )


# ----------------------------------------------------------------------------- the check
KNOWN_BUGS: dict[str, tuple[str, str, str, str]] = {
    # name: (exception type name, file under src/roughdog, function, text in the message)
}


def _deepest_roughdog_frame(exc: BaseException) -> tuple[str, str]:
    where = ("", "")
    for frame in traceback.extract_tb(exc.__traceback__):
        path = Path(frame.filename).resolve()
        if SRC in path.parents:
            where = (path.relative_to(SRC).as_posix(), frame.name)
    return where


def known_bug(exc: BaseException) -> str | None:
    """The KNOWN_BUGS entry this exception is, or None."""
    where = _deepest_roughdog_frame(exc)
    for name, (kind, file, function, text) in KNOWN_BUGS.items():
        if (
            type(exc).__name__ == kind
            and file in (where[0], "*")
            and function in (where[1], "*")
            and text in str(exc)
        ):
            return name
    return None


def refused_or_ok(fn, *args, **kwargs):
    """Call `fn`; a RoughdogError is a refusal (returned), any other exception a bug (raised)
    unless it is a known one (returned as its name). A result is returned as it is."""
    try:
        return fn(*args, **kwargs)
    except RoughdogError as exc:
        assert str(exc) and "\n" not in str(exc), f"not a one-line reason: {exc!r}"
        return exc
    except Exception as exc:  # anything else is what the suite looks for
        if known_bug(exc):
            return known_bug(exc)
        raise
