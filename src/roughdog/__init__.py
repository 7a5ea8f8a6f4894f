"""roughdog: the Stanford LittleDog rough-terrain locomotion system on a MuJoCo LittleDog."""

import math

__version__ = "0.1.0"


class RoughdogError(ValueError):
    """Bad input to the library: the message names what is wrong, in one line."""


def show_value(value) -> str:
    """A bad value as an error message shows it: short and on one line, whatever it is (repr
    refuses integers past 4300 digits, and a 10^6-item list is no message)."""
    if isinstance(value, (dict, list, tuple)):
        kind, items = ("object", "keys") if isinstance(value, dict) else ("list", "items")
        return f"an empty {kind}" if not value else f"a {kind} of {len(value)} {items}"
    if isinstance(value, int) and not isinstance(value, bool) and value.bit_length() > 64:
        return f"a {value.bit_length()}-bit integer"
    text = (
        repr(value)
        if isinstance(value, (str, int, float)) or value is None
        else type(value).__name__
    )
    return text if len(text) <= 40 else text[:37] + "..."


def is_finite_number(value) -> bool:
    """A real number (not a bool) that is finite; huge integers are finite, and compare
    exactly with floats, so range checks on them need no float conversion."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return False
    return isinstance(value, int) or math.isfinite(value)
