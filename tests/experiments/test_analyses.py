"""Per-trial analyses named in a campaign spec: kept in each trial's line, reported in a
section of their own, and refused by name when unknown."""

import json

import pytest

from roughdog import RoughdogError
from roughdog.experiments.analyses import analysis_names
from roughdog.experiments.campaign import TRIALS_FILE, parse_spec, run_campaign
from roughdog.experiments.report import analysis_section

SPEC = """
name = "a"
seeds = [0]
analyses = {analyses}
[[courses]]
terrain = "rocks"
height_cm = 6.4
[configs.walk]
behaviour = "walk"
time_limit_s = 6.0
"""


def test_each_trial_keeps_its_analyses_and_the_report_sums_them(tmp_path):
    spec = parse_spec(SPEC.format(analyses='["time_budget", "slides", "falls"]'))
    (result,) = run_campaign(spec, tmp_path, progress=False)
    line = json.loads((tmp_path / TRIALS_FILE).read_text())
    assert set(line["analyses"]) == {"time_budget", "slides", "falls"}
    # time by phase: the run's whole time; a timed-out run's seconds counted back from its end
    assert sum(result.analyses["time_budget"].values()) == pytest.approx(6.0, abs=0.011)
    assert len(result.analyses["falls"]["seconds"]) == 6
    assert result.analyses["falls"]["onset_to_end_s"] is None  # no fall, no onset
    stances = result.analyses["slides"]
    assert stances and all(len(s) == 3 and isinstance(s[0], bool) for s in stances)
    text = analysis_section("slides", [result], {})
    assert text.startswith("\n## Which footholds slide\n") and f"{len(stances)} stances" in text


def test_a_trial_run_before_the_spec_named_an_analysis_is_counted_apart(tmp_path):
    run_campaign(parse_spec(SPEC.format(analyses="[]")), tmp_path, progress=False)
    results = run_campaign(
        parse_spec(SPEC.format(analyses='["time_budget"]')), tmp_path, progress=False
    )
    assert results[0].analyses == {}
    assert "(0 of 1 trials)" in analysis_section("time_budget", results, {})


@pytest.mark.parametrize(
    "analyses, message",
    [
        ('["wobble"]', "unknown analysis 'wobble'"),
        ('"falls"', "must be a list"),
        ('["falls", "falls"]', "distinct"),
    ],
)
def test_bad_analyses_are_refused(analyses, message):
    with pytest.raises(RoughdogError, match=message):
        parse_spec(SPEC.format(analyses=analyses))


def test_the_registry_names_the_three_diagnostics():
    assert set(analysis_names()) == {"falls", "slides", "time_budget"}
