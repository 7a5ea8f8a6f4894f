"""A campaign's folder stays true to its spec: stale trials refused, one writer at a time,
bad lines refused by number, blown-up runs reported as errors, never as results."""

import dataclasses
import fcntl
import json
import os

import pytest

from roughdog import RoughdogError
from roughdog.experiments.campaign import (
    IDENTITIES_FILE,
    LOCK_FILE,
    TRIALS_FILE,
    parse_spec,
    read_results,
    run_campaign,
)
from roughdog.experiments.report import markdown_table, summarize
from roughdog.experiments.trial import TrialConfig, TrialResult, run_trial
from roughdog.sim.profiles import Profile
from roughdog.terrain import make_course

SPEC = """
name = "t"
seeds = [0]
[[courses]]
terrain = "flat"
[configs.quick]
behaviour = "stand"
time_limit_s = 8.0
hold_s = 0.2
shift_s = {shift}
"""


def test_a_changed_configuration_under_its_old_name_is_refused_naming_the_change(tmp_path):
    run_campaign(parse_spec(SPEC.format(shift=0.6)), tmp_path, progress=False)
    before = (tmp_path / TRIALS_FILE).read_bytes()
    with pytest.raises(RoughdogError, match=r"'quick'.*shift_s: 0\.6 -> 0\.5"):
        run_campaign(parse_spec(SPEC.format(shift=0.5)), tmp_path, progress=False)
    assert (tmp_path / TRIALS_FILE).read_bytes() == before
    # The same spec resumes with nothing to do, and each line carries its trial's identity.
    results = run_campaign(parse_spec(SPEC.format(shift=0.6)), tmp_path, progress=False)
    assert len(results) == 1 and len(results[0].identity) == 16
    assert "quick" in json.loads((tmp_path / IDENTITIES_FILE).read_text())["configs"]


def test_lines_without_an_identity_are_not_resumed_into(tmp_path):
    run_campaign(parse_spec(SPEC.format(shift=0.6)), tmp_path, progress=False)
    path = tmp_path / TRIALS_FILE
    doc = json.loads(path.read_text())
    doc.pop("identity")
    path.write_text(json.dumps(doc) + "\n")
    with pytest.raises(RoughdogError, match="no identity"):
        run_campaign(parse_spec(SPEC.format(shift=0.6)), tmp_path, progress=False)


def test_a_second_campaign_into_a_folder_in_use_is_refused(tmp_path):
    fd = os.open(tmp_path / LOCK_FILE, os.O_WRONLY | os.O_CREAT)
    fcntl.flock(fd, fcntl.LOCK_EX)
    try:
        with pytest.raises(RoughdogError, match="another campaign is running"):
            run_campaign(parse_spec(SPEC.format(shift=0.6)), tmp_path, progress=False)
    finally:
        os.close(fd)
    assert not (tmp_path / TRIALS_FILE).exists()


@pytest.mark.parametrize(
    "line",
    [
        b'{"seed": "zero"}',
        b"\xff\xfe not utf-8",
        b"[1, 2]",
        b"[" * 100_000,
        b"null",
    ],
)
def test_a_bad_trials_line_is_refused_by_number(tmp_path, line):
    path = tmp_path / TRIALS_FILE
    path.write_bytes(b"\n" + line + b"\n")
    with pytest.raises(RoughdogError, match="line 2 is not a trial result"):
        read_results(path)


def test_a_wrongly_typed_field_is_not_a_trial_result(tmp_path):
    good = TrialResult(
        "flat", "flat", 0.0, 0, "a", True, False, False, 1.0, 1.0, 1.0, 0, None, 0, 1.0, 1.0
    )
    path = tmp_path / TRIALS_FILE
    path.write_text(good.to_json() + "\n")
    assert read_results(path) == [good]
    for key, value in (("seed", 1.5), ("success", 1), ("time_s", "1"), ("recoveries", None)):
        path.write_text(json.dumps({**dataclasses.asdict(good), key: value}) + "\n")
        with pytest.raises(RoughdogError, match="line 1"):
            read_results(path)


def test_a_trials_file_that_is_a_folder_is_refused(tmp_path):
    (tmp_path / TRIALS_FILE).mkdir()
    with pytest.raises(RoughdogError, match="not a file"):
        run_campaign(parse_spec(SPEC.format(shift=0.6)), tmp_path, progress=False)


def test_a_simulator_blow_up_is_an_error_never_a_result():
    """Friction of 1e300 (a profile made directly, past the spec checks) makes MuJoCo reset a
    diverged state; the trial must say so, not report a success."""
    course = make_course("flat", height_m=0.05, seed=0)
    wild = Profile("wild", friction_range=(1e300, 1e300))
    result = run_trial(course, seed=0, config=TrialConfig("w", "walk", wild, 3.0)).result
    assert result.error and "MuJoCo warning" in result.error
    assert result.outcome == "error" and not result.success and not result.fell
    assert result.time_s < 3.0
    ok = dataclasses.replace(result, error="", success=True, seed=1)
    row = summarize([result, ok])[0]
    assert row.n == 1 and row.errors == 1 and row.success_pct == 100.0
    assert "errors" in markdown_table([row]).splitlines()[0]
    assert "errors" not in markdown_table(summarize([ok])).splitlines()[0]


def test_a_walk_stopped_at_a_gap_is_a_stop_not_a_fall_or_a_time_out():
    course = make_course("gap", height_m=0.078, seed=0)
    result = run_trial(course, seed=0, config=TrialConfig("w", "walk", "hw", 60.0)).result
    assert result.outcome == "stopped" and not result.success
    assert not result.fell and not result.timeout and "needs a maneuver" in result.stopped_for
    again = TrialResult.from_dict(json.loads(result.to_json()))
    assert again == result
    ok = dataclasses.replace(result, stopped_for="", success=True, seed=1)
    row = summarize([result, ok])[0]
    assert row.stopped_pct == 50.0 and row.success_pct == 50.0
    assert "stopped %" in markdown_table([row]).splitlines()[0]
    assert "stopped %" not in markdown_table(summarize([ok])).splitlines()[0]


@pytest.mark.parametrize("behaviour", ["stand", "walk"])
def test_every_number_of_a_behaviour_config_has_a_range(behaviour):
    from roughdog.control.registry import _options, get_behaviour

    options = _options(get_behaviour(behaviour).config_cls)
    for name, (default, span) in options.items():
        if type(default) in (int, float):
            assert span is not None, name
            assert span[0] <= default <= span[1], name
        else:
            assert span is None, name


def test_every_range_of_the_walk_names_an_option_of_its_part():
    from roughdog.control.walk.config import WalkConfig

    for part in dataclasses.fields(WalkConfig):
        cls = part.type if isinstance(part.type, type) else type(getattr(WalkConfig(), part.name))
        names = {f.name for f in dataclasses.fields(cls)}
        assert set(cls.RANGES) <= names, (cls.__name__, set(cls.RANGES) - names)


def test_a_line_from_before_the_later_fields_still_reads(tmp_path):
    good = TrialResult(
        "flat", "flat", 0.0, 0, "a", True, False, False, 1.0, 1.0, 1.0, 0, None, 0, 1.0, 1.0
    )
    old = {
        k: v
        for k, v in dataclasses.asdict(good).items()
        if k not in ("error", "identity", "analyses")
    }
    path = tmp_path / TRIALS_FILE
    path.write_text(json.dumps(old) + "\n")
    assert read_results(path) == [good]
