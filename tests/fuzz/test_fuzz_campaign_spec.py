"""Fuzzing campaign specs and trial files: TOML built from a valid spec with values replaced
by random TOML values (huge and negative integers, NaN and infinite floats, booleans,
strings, arrays, inline tables) and random key names parses or raises RoughdogError; so does
`read_results` on a trials.jsonl of random lines and bytes. Courses stay flat or cheap boards
(and a few of them), so parsing stays fast."""

import atexit
import copy
import json
import math
import re
import shutil
import tempfile
from pathlib import Path

import pytest
from fuzzvalues import FLOATS, HUGE_INTS, SMALL_INTS, TEXT, fuzz_settings, refused_or_ok
from hypothesis import event, given
from hypothesis import strategies as st

from roughdog import RoughdogError
from roughdog.experiments.campaign import CampaignSpec, parse_spec, read_results
from roughdog.experiments.trial import TrialResult
from roughdog.terrain import make_course, save_npz

COURSE_FILE = Path(tempfile.mkdtemp(prefix="roughdog-fuzz-")) / "flat-course.npz"
atexit.register(shutil.rmtree, COURSE_FILE.parent, True)
save_npz(make_course("flat", height_m=0.05, seed=0, family="A"), COURSE_FILE)

VALID = {
    "name": "fuzz",
    "seeds": [0, 1],
    "courses": [
        {"terrain": "flat", "height_cm": 5},
        {"terrain": "steps", "height_cm": 4.0, "board_seeds": {"first": 2, "count": 2}},
        {"terrain": str(COURSE_FILE)},
    ],
    "configs": {
        "quick": {
            "behaviour": "stand",
            "profile": "ideal",
            "time_limit_s": 8.0,
            "hold_s": 0.2,
            "shift_s": 0.6,
        },
        "walk": {
            "behaviour": "walk",
            "profile": {"base": "hw", "latency_cycles": 0},
            "route": "straight",
            "motion_planner": "box",
            "recovery": False,
        },
    },
}

# ----------------------------------------------------------------------------- TOML text
BARE = re.compile(r"[A-Za-z0-9_-]+")


def toml_key(key: str) -> str:
    return key if BARE.fullmatch(key) else toml_string(key)


def toml_string(s: str) -> str:
    out = []
    for ch in s:
        code = ord(ch)
        if ch in '"\\':
            out.append("\\" + ch)
        elif code < 0x20 or code == 0x7F or 0xD800 <= code <= 0xDFFF:
            out.append(f"\\u{code:04x}")  # a lone surrogate is invalid TOML: refused as such
        else:
            out.append(ch)
    return '"' + "".join(out) + '"'


class Hex:
    """An integer too long for Python to print in decimal (4300 digits), written in hex,
    which tomllib reads at any length; kept as text so that nothing here has to print it."""

    def __init__(self, digits: int):
        self.digits = digits

    def __repr__(self) -> str:
        return f"Hex({self.digits})"


def toml_value(v) -> str:
    if isinstance(v, Hex):
        return "0x" + "f" * v.digits
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        # tomllib reads decimal integers up to Python's 4300-digit limit and hexadecimal ones
        # of any size: bigger positive ones are written in hex.
        return hex(v) if v > 10**300 else str(v)
    if isinstance(v, float):
        return (
            "nan" if math.isnan(v) else ("inf" if v > 0 else "-inf") if math.isinf(v) else repr(v)
        )
    if isinstance(v, str):
        return toml_string(v)
    if isinstance(v, list):
        return "[" + ", ".join(map(toml_value, v)) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{toml_key(k)} = {toml_value(x)}" for k, x in v.items()) + "}"
    raise TypeError(v)


def toml_text(spec: dict) -> str:
    """The spec as a TOML file written as people write them ([[courses]], [configs.NAME])."""
    lines, tables = [], []
    for key, value in spec.items():
        if (
            key == "courses"
            and isinstance(value, list)
            and value
            and all(isinstance(c, dict) for c in value)
        ):
            for course in value:
                tables += ["", "[[courses]]"] + [
                    f"{toml_key(k)} = {toml_value(v)}" for k, v in course.items()
                ]
        elif (
            key == "configs"
            and isinstance(value, dict)
            and all(isinstance(c, dict) for c in value.values())
        ):
            for name, table in value.items():
                tables += ["", f"[configs.{toml_key(name)}]"] + [
                    f"{toml_key(k)} = {toml_value(v)}" for k, v in table.items()
                ]
        else:
            lines.append(f"{toml_key(key)} = {toml_value(value)}")
    return "\n".join(lines + tables) + "\n"


def test_the_valid_spec_parses():
    spec = parse_spec(toml_text(VALID))
    assert len(spec.courses) == 4 and [c.name for c in spec.configs] == ["quick", "walk"]


# ----------------------------------------------------------------------------- mutations
KEYS = st.one_of(
    TEXT,
    st.sampled_from(
        [
            "name",
            "seeds",
            "courses",
            "configs",
            "terrain",
            "height_cm",
            "board_seed",
            "board_seeds",
            "family",
            "behaviour",
            "profile",
            "time_limit_s",
            "base",
            "latency_cycles",
            "friction_range",
            "first",
            "count",
            "costs",
            "hold_s",
            "alpha",
            "horizon",
        ]
    ),
)
JSON_LEAVES = st.one_of(
    SMALL_INTS, HUGE_INTS, st.integers(-(10**6), 10**6), FLOATS, st.booleans(), TEXT
)
TOML_LEAVES = st.one_of(JSON_LEAVES, st.just(Hex(4000)))


def toml_values(leaves=TOML_LEAVES):
    return st.recursive(
        leaves,
        lambda inner: st.one_of(
            st.lists(inner, max_size=4), st.dictionaries(KEYS, inner, max_size=3)
        ),
        max_leaves=8,
    )


def places(doc, at=()):
    yield at
    if isinstance(doc, dict):
        for k, v in doc.items():
            yield from places(v, at + (k,))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            yield from places(v, at + (i,))


PLACES = [p for p in places(VALID) if p]


def too_many_boards(spec) -> bool:
    """Would the spec generate more boards than a fast test should? (Past MAX_SEEDS it is
    refused before any board is made, so only the middle counts are slow.)"""

    def count(b):
        if isinstance(b, bool):
            return 1
        if isinstance(b, int):
            return b
        if isinstance(b, dict):
            return b.get("count") if isinstance(b.get("count"), int) else 1
        return len(b) if isinstance(b, list) else 1

    courses = spec.get("courses")
    if not isinstance(courses, list):
        return False
    boards = sum(count(c.get("board_seeds", 1)) for c in courses if isinstance(c, dict))
    return 16 < boards <= 10_000 or len(courses) > 16


@st.composite
def mutated_specs(draw):
    spec = copy.deepcopy(VALID)
    for _ in range(draw(st.integers(1, 3))):
        at = draw(st.sampled_from(PLACES))
        node = spec
        try:
            for k in at[:-1]:
                node = node[k]
            node[at[-1]]
        except (KeyError, IndexError, TypeError):
            continue
        action = draw(st.sampled_from(["replace"] * 4 + ["drop", "add", "rename"]))
        if action == "replace":
            node[at[-1]] = draw(toml_values())
        elif action == "drop":
            del node[at[-1]]
        elif action == "add" and isinstance(node, dict):
            node[draw(KEYS)] = draw(toml_values())
        elif action == "rename" and isinstance(node, dict):
            node[draw(KEYS)] = node.pop(at[-1])
    return spec


def parse(text: str):
    result = refused_or_ok(parse_spec, text, source="fuzz.toml")
    assert isinstance(result, (CampaignSpec, RoughdogError, str)), result
    return result


@fuzz_settings(300)
@given(mutated_specs())
def test_mutated_specs_parse_or_are_refused(spec):
    if too_many_boards(spec):
        return
    result = parse(toml_text(spec))
    event(type(result).__name__)
    if isinstance(result, CampaignSpec):
        assert result.seeds and result.courses and result.configs


@fuzz_settings(100)
@given(st.data())
def test_damaged_spec_text_parses_or_is_refused(data):
    text = list(toml_text(VALID))
    for _ in range(data.draw(st.integers(1, 4), label="n")):
        i = data.draw(st.integers(0, len(text) - 1), label="at")
        text[i:i] = data.draw(
            st.sampled_from(
                [
                    '"',
                    "[",
                    "]",
                    "=",
                    "\n",
                    "#",
                    "{",
                    "}",
                    "\x00",
                    "\\",
                    "nan",
                    "1" * 400,
                    "\n[[courses]]\n",
                    "\n[configs.x]\n",
                    ".5",
                    "inf",
                ]
            ),
            label="s",
        )
    parse("".join(text))


# ----------------------------------------------------------------------------- found bugs
BIG = "1" + "0" * 400  # past the largest float
SPEC = (
    'name = "t"\nseeds = [0]\n[[courses]]\nterrain = "flat"\n{course}\n'
    '[configs.a]\nbehaviour = "stand"\n{config}\n'
)


def overflow(course, config, where, id):
    return pytest.param(course, config, id=id)


@pytest.mark.parametrize(
    "course, config",
    [
        overflow(f"height_cm = {BIG}", "", "experiments/campaign.py:105, _height_cm", "height_cm"),
        overflow(
            "",
            f"time_limit_s = {BIG}",
            "experiments/trial.py:51, TrialConfig.from_dict",
            "time_limit_s",
        ),
        overflow(
            "",
            f"hold_s = {BIG}",
            "control/registry.py:66, make_behaviour_config",
            "behaviour-option",
        ),
    ],
)
def test_an_integer_past_the_largest_float_is_refused(course, config):
    with pytest.raises(RoughdogError):
        parse_spec(SPEC.format(course=course, config=config))


HEX = "0x" + "f" * 4000  # tomllib reads hex integers of any length


def too_long(spec, where):
    return pytest.param(spec, id=where)


@pytest.mark.parametrize(
    "text",
    [
        too_long("seeds = " + "1" * 5000, "campaign.py:150 (tomllib.loads, decimal literal)"),
        too_long(
            SPEC.format(course="", config="").replace("[0]", HEX), "campaign.py:97 (seeds message)"
        ),
        too_long(
            SPEC.format(course=f"height_cm = [{HEX}]", config=""),
            "campaign.py:106 (height_cm message)",
        ),
        too_long(
            SPEC.format(course="", config=f"hold_s = [{HEX}]"), "registry.py:63 (option message)"
        ),
        too_long(
            SPEC.format(course="", config=f"profile = {HEX}"), "trial.py:48 (profile message)"
        ),
    ],
)
def test_an_integer_too_long_to_print_is_refused(text):
    with pytest.raises(RoughdogError):
        parse_spec(text)


# ----------------------------------------------------------------------------- trials.jsonl
GOOD_LINE = TrialResult(
    "flat-A0", "flat", 0.0, 0, "quick", True, False, False, 1.5, 0.0, 0.0, 0, None, 0, 0.1, 15.0
).to_json()
GOOD = json.loads(GOOD_LINE)


@st.composite
def trial_lines(draw):
    kind = draw(st.sampled_from(["good", "field", "missing", "json", "bytes"]))
    if kind == "good":
        return GOOD_LINE.encode()
    if kind in ("field", "missing"):
        doc = dict(GOOD)
        key = draw(st.sampled_from(sorted(doc)))
        if kind == "missing":
            del doc[key]
        else:
            doc[key] = draw(toml_values(JSON_LEAVES))
        return json.dumps(doc).encode()
    if kind == "json":
        return json.dumps(draw(toml_values(JSON_LEAVES))).encode()
    return draw(st.binary(max_size=80)).replace(b"\n", b" ")


@fuzz_settings(150)
@given(
    st.lists(trial_lines(), max_size=6),
    st.sampled_from([b"\n", b"", b"\n\n", b"\r\n"]),
    st.binary(max_size=16),
)
def test_trial_files_read_or_are_refused(lines, end, tail):
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "trials.jsonl"
        path.write_bytes(b"\n".join(lines) + end + tail)
        result = refused_or_ok(read_results, path)
    assert isinstance(result, (list, RoughdogError, str)), result
    if isinstance(result, list):
        assert all(isinstance(r, TrialResult) for r in result)


def test_the_good_line_reads():
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "trials.jsonl"
        path.write_text(GOOD_LINE + "\n")
        assert read_results(path)[0].config == "quick"
