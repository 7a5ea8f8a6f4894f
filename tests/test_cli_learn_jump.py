"""`roughdog learn-jump` as a user runs it: a policy file and a learning curve out, and bad
input refused before any trial runs."""

import json

from roughdog.control.maneuvers.front_jump import load_policy
from tests.test_cli import roughdog


def test_learn_jump_writes_a_policy_the_jump_reads_and_a_curve(tmp_path):
    out, report = tmp_path / "policy.json", tmp_path / "curve"
    r = roughdog("learn-jump", "-o", out, "--trials", 3, "--eval", 1, "--report", report)
    assert r.returncode == 0, r.stderr
    assert "3 trials: first success" in r.stdout
    doc = json.loads(out.read_text())
    assert doc["trials"] == 3 and doc["command"].startswith("roughdog learn-jump")
    assert load_policy(out).shape == (5,)
    table = (report / "curve.md").read_text()
    assert table.count("\n| 3 |") == 1 and "28" in table  # three trials, the paper beside
    assert (report / "curve.png").stat().st_size > 1000


def test_bad_input_is_refused_before_anything_runs(tmp_path):
    keep = tmp_path / "policy.json"
    keep.write_text("{}")
    for args, word in (
        (("-o", tmp_path / "policy.txt"), "must end in .json"),
        (("-o", keep, "--trials", "0"), "--trials"),
        (("-o", keep, "--alpha", "-1"), "--alpha"),
        (("-o", keep, "--report", keep), "is not a folder"),
    ):
        r = roughdog("learn-jump", *args)
        assert r.returncode == 2, (args, r.stderr)
        assert word in r.stderr and "Traceback" not in r.stderr
        assert len(r.stderr.strip().splitlines()) == 1
    assert keep.read_text() == "{}"
