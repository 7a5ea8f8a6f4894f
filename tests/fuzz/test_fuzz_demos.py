"""Fuzzing demonstrations: documents mutated from the shipped file (any leaf or subtree
replaced by random JSON, keys dropped or added) parse or raise RoughdogError, and so do
files of random or damaged bytes."""

import copy
import json
import tempfile
from pathlib import Path

from fuzzvalues import TEXT, fuzz_settings, json_values, refused_or_ok
from hypothesis import event, given
from hypothesis import strategies as st

from roughdog import RoughdogError
from roughdog.learning.demos import Demonstrations, load_demonstrations, parse_demonstrations

SHIPPED = Path(__file__).resolve().parents[2] / "experiments" / "demos" / "train-rocks-A0-8cm.json"
VALID = json.loads(SHIPPED.read_text())
VALID_TEXT = json.dumps(VALID)


def places(doc, at=()):
    """Every place in the document: the root, each subtree and each leaf."""
    yield at
    if isinstance(doc, dict):
        for k, v in doc.items():
            yield from places(v, at + (k,))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            yield from places(v, at + (i,))


PLACES = list(places(VALID))


def replace(doc, at, value):
    if not at:
        return value
    node = doc
    for k in at[:-1]:
        node = node[k]
    node[at[-1]] = value
    return doc


@st.composite
def mutated_documents(draw):
    doc = copy.deepcopy(VALID)
    for _ in range(draw(st.integers(1, 3))):
        at = draw(st.sampled_from(PLACES))
        node = doc
        try:
            for k in at[:-1]:
                node = node[k]
            if at:
                node[at[-1]]
        except (KeyError, IndexError, TypeError):  # gone with an earlier mutation
            continue
        action = draw(st.sampled_from(["replace", "replace", "replace", "drop", "add"]))
        if action == "replace":
            doc = replace(doc, at, draw(json_values()))
        elif action == "drop" and at:
            del node[at[-1]]
        elif action == "add" and isinstance(node, dict):
            node[draw(TEXT)] = draw(json_values())
    return doc


def parse(doc):
    result = refused_or_ok(parse_demonstrations, doc, source="fuzz.json")
    assert isinstance(result, (Demonstrations, RoughdogError, str)), result
    return result


def test_the_shipped_document_parses():
    demos = parse(copy.deepcopy(VALID))
    assert isinstance(demos, Demonstrations) and demos.footstep_advice


@fuzz_settings(300)
@given(mutated_documents())
def test_mutated_documents_parse_or_are_refused(doc):
    result = parse(doc)
    event(type(result).__name__)
    if isinstance(result, Demonstrations):  # what parses is what the learner can use
        for advice in result.route_advice + result.footstep_advice:
            assert advice.course in result.courses


@fuzz_settings(100)
@given(json_values(20))
def test_any_json_document_parses_or_is_refused(doc):
    parse(doc)


def load_bytes(data: bytes):
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "demos.json"
        path.write_bytes(data)
        result = refused_or_ok(load_demonstrations, path)
    assert isinstance(result, (Demonstrations, RoughdogError, str)), result
    return result


@fuzz_settings(100)
@given(
    st.one_of(
        st.binary(max_size=256),
        st.text(max_size=64).map(str.encode),
        st.sampled_from(
            [
                b"",
                b"\xff\xfe",
                b"[" * 100_000,
                b'{"a": 1, "a": 2}',
                b"NaN",
                b"1" * 5000,
                b'{"format": "roughdog-demos/1"}',
            ]
        ),
    )
)
def test_random_bytes_load_or_are_refused(data):
    load_bytes(data)


@fuzz_settings(100)
@given(st.data())
def test_damaged_files_load_or_are_refused(data):
    raw = bytearray(VALID_TEXT.encode())
    for _ in range(data.draw(st.integers(1, 4), label="n")):
        how = data.draw(st.sampled_from(["cut", "flip", "insert"]), label="how")
        i = data.draw(st.integers(0, len(raw) - 1), label="at")
        if how == "cut":
            raw = raw[:i]
        elif how == "flip":
            raw[i] = data.draw(st.integers(0, 255), label="byte")
        else:
            raw[i:i] = data.draw(
                st.sampled_from(
                    [b"NaN", b"1e999", b"-", b"[", b"}", b'"', b"\\u0000", b"\xc3", b"9" * 400]
                ),
                label="s",
            )
        if not raw:
            break
    load_bytes(bytes(raw))
