"""Fuzzing the command line in-process: argv drawn from a grammar of the subcommands and their
flags with hostile values (numbers such as nan, 1e309 and huge integers; paths to missing
files, folders, regular files, /proc; wrong suffixes). Every case returns or exits with 0, 1
or 2 and raises nothing else; an exit 2 has a one-line reason on stderr and leaves every file
that existed before (outputs made beforehand with known bytes, a campaign folder with its
trials.jsonl) byte for byte as it was.

Work that would take long is cut off where it would start, after every check of the input:
the teaching session's first plan (and its server), a campaign's trials, HAL's solve, the
demo's first picture and `stand`'s simulation each raise `Accepted` there. `cross` runs for
real, always with a time limit of at most 0.05 s."""

import atexit
import contextlib
import io
import itertools
import os
import shutil
import tempfile
from pathlib import Path

import pytest
from fuzzvalues import fuzz_settings, known_bug
from hypothesis import event, given
from hypothesis import strategies as st

from roughdog import cli
from roughdog.experiments import campaign as campaign_module
from roughdog.experiments.trial import TrialResult
from roughdog.terrain import make_course, save_npz

ROOT = Path(__file__).resolve().parents[2]
FIXTURES = Path(tempfile.mkdtemp(prefix="roughdog-cli-fuzz-"))
atexit.register(shutil.rmtree, FIXTURES, True)
save_npz(make_course("flat", height_m=0.05, seed=0, family="A"), FIXTURES / "course.npz")
COURSE_BYTES = (FIXTURES / "course.npz").read_bytes()
SPEC = (
    b'name = "fuzz"\nseeds = [0]\n[[courses]]\nterrain = "flat"\n[configs.quick]\n'
    b'behaviour = "stand"\ntime_limit_s = 1.0\n'
)
REAL_MAP = campaign_module._map  # before `cut_off_long_work` replaces it
GOOD_LINE = (
    TrialResult(
        "flat-A0", "flat", 0.0, 0, "other", True, False, False, 1.5, 0.0, 0.0, 0, None, 0, 0.1, 15.0
    )
    .to_json()
    .encode()
)
TRIALS = {
    "empty": b"",
    "another config": GOOD_LINE + b"\n",
    "this trial, stale": GOOD_LINE.replace(b'"other"', b'"quick"') + b"\n",
    "garbage": b"garbage\n",
    "torn": GOOD_LINE + b"\n" + GOOD_LINE[:20],
    "garbage and torn": b"garbage\n" + GOOD_LINE[:20],
}


def make_inputs(tmp: Path) -> None:
    (tmp / "plain.txt").write_bytes(b"keep me")
    (tmp / "dir").mkdir()
    (tmp / "course.npz").write_bytes(COURSE_BYTES)
    (tmp / "broken.npz").write_bytes(b"PK\x03\x04 not really")
    (tmp / "single.npz").write_bytes(b"\x93NUMPY\x01\x00" + b"v\x00" + b" " * 118)
    (tmp / "spec.toml").write_bytes(SPEC)
    (tmp / "bad.toml").write_bytes(b"seeds = [\n")
    shutil.copy(ROOT / "experiments" / "demos" / "train-rocks-A0-8cm.json", tmp / "demos.json")
    shutil.copy(ROOT / "experiments" / "costs" / "hal.json", tmp / "costs.json")
    (tmp / "badcosts.json").write_bytes(b'{"weights": {"nope": 1}}')


# ----------------------------------------------------------------------------- the grammar
NUMBERS = st.sampled_from(
    [
        "nan",
        "inf",
        "-inf",
        "-1",
        "0",
        "-0",
        "1e309",
        "1e-300",
        "99999999999999999999999",
        "4294967295",
        "4294967296",
        "0x10",
        "",
        " ",
        "1_000",
        "\u0661",
        "1e3",
        "6.4",
        "20",
        "30",
        "30.0001",
        "0.05",
        "0.02",
        "3600",
        "65535",
        "65536",
        "256",
        "257",
        "1" * 5000,
        "--",
        "1,5",
        "2",
        "0.5",
    ]
)
TERRAINS = st.sampled_from(
    [
        "flat",
        "rocks",
        "steps",
        "gap",
        "nonsense",
        "",
        "Flat",
        "course.npz",
        "broken.npz",
        "single.npz",
        "missing.npz",
        "dir",
        "plain.txt",
        "/proc/self/status",
        "/dev/null",
        "plain.txt/x.npz",
        "dir/",
        "COURSE.NPZ",
        "/",
    ]
)
INPUTS = st.sampled_from(
    [
        "demos.json",
        "costs.json",
        "badcosts.json",
        "spec.toml",
        "bad.toml",
        "missing.json",
        "missing.toml",
        "dir",
        "plain.txt",
        "/proc/self/status",
        "/dev/null",
        "course.npz",
        "plain.txt/x.json",
        "",
    ]
)


def outputs(suffix: str):
    return st.sampled_from(
        [
            f"out{suffix}",
            f"new{suffix}",
            f"OUT{suffix.upper()}",
            "out.txt",
            "out",
            "dir",
            "plain.txt",
            f"plain.txt/x{suffix}",
            f"/proc/x{suffix}",
            "/proc",
            f"a/b/c{suffix}",
            f"dir/in{suffix}",
            "",
            "/",
            f"dir/../out{suffix}",
            "course.npz",
            "demos.json",
            f"line\nbreak{suffix}",
        ]
    )


FOLDERS = st.sampled_from(
    [
        "camp",
        "camp2",
        "dir",
        "plain.txt",
        "/proc",
        "/proc/camp",
        "plain.txt/camp",
        "a/b/camp",
        "",
        "/",
    ]
)

OUTPUT_FLAGS = {"--json": ".json", "--video": ".mp4", "--plot": ".png"}


@st.composite
def flags(draw, table: dict) -> list[str]:
    """Some of the flags in `table` (flag -> value strategy or None for a switch)."""
    argv = []
    for flag in draw(st.lists(st.sampled_from(sorted(table)), unique=True, max_size=5)):
        argv.append(flag)
        if table[flag] is not None:
            argv.append(draw(table[flag]))
    return argv


COURSE_FLAGS = {
    "--height-cm": NUMBERS,
    "--seed": NUMBERS,
    "--family": st.sampled_from(["A", "B", "C", "", "a"]),
}
PROFILES = st.sampled_from(["ideal", "hw", "", "HW", "nonsense", "ideal,hw"])


@st.composite
def command_lines(draw) -> list[str]:
    cmd = draw(
        st.sampled_from(
            [
                "terrain list",
                "terrain make",
                "terrain show",
                "stand",
                "cross",
                "cross",
                "cross",
                "learn-costs",
                "teach",
                "campaign",
                "demo",
                "garbage",
            ]
        )
    )
    if cmd == "terrain list":
        return ["terrain", "list"] + draw(
            st.lists(st.sampled_from(["-o", "x", "--seed"]), max_size=1)
        )
    if cmd in ("terrain make", "terrain show"):
        suffix = ".npz" if cmd == "terrain make" else ".png"
        argv = cmd.split() + [draw(TERRAINS)] + draw(flags(COURSE_FLAGS))
        return argv + (["-o", draw(outputs(suffix))] if draw(st.integers(0, 9)) else [])
    if cmd == "stand":
        return (
            ["stand"]
            + draw(st.lists(TERRAINS, max_size=1))
            + draw(
                flags(
                    {
                        **COURSE_FLAGS,
                        "--profile": PROFILES,
                        "--video": outputs(".mp4"),
                        "--json": outputs(".json"),
                    }
                )
            )
        )
    if cmd == "cross":
        argv = (
            ["cross"]
            + draw(st.lists(TERRAINS, max_size=1))
            + draw(
                flags(
                    {
                        **COURSE_FLAGS,
                        "--profile": PROFILES,
                        "--motion-planner": st.sampled_from(["cso", "box", "CSO", ""]),
                        "--route": st.sampled_from(["value", "straight", "curvy"]),
                        "--without": st.sampled_from(
                            [
                                "",
                                "recovery",
                                "recovery,stabilization",
                                "wings",
                                ",,",
                                "foot_feedback, recovery",
                                "recovery,recovery",
                            ]
                        ),
                        "--costs": INPUTS,
                        "--video": outputs(".mp4"),
                        "--json": outputs(".json"),
                        "--plot": outputs(".png"),
                    }
                )
            )
        )
        limit = draw(
            st.one_of(
                st.sampled_from(["0.05", "0.02", "1e-3"]),
                NUMBERS.filter(lambda s: not _short_enough(s)),
            )
        )
        return argv + ["--time-limit", limit]
    if cmd == "learn-costs":
        return (
            ["learn-costs"]
            + draw(st.lists(INPUTS, min_size=0, max_size=1))
            + ["-o", draw(outputs(".json"))]
            + draw(flags({"--only": st.sampled_from(["footstep", "route", "both"])}))
        )
    if cmd == "teach":
        terrain = draw(st.lists(st.one_of(st.just("flat"), TERRAINS), max_size=1))
        return (
            ["teach"]
            + terrain
            + draw(flags({**COURSE_FLAGS, "--costs": INPUTS, "--port": NUMBERS}))
            + ["-o", draw(outputs(".json")), "--no-browser"]
        )
    if cmd == "campaign":
        spec = draw(st.lists(st.one_of(st.just("spec.toml"), INPUTS), max_size=1))
        return (
            ["campaign"]
            + spec
            + draw(
                flags(
                    {
                        "--workers": NUMBERS,
                        "--out": st.one_of(st.just("camp"), FOLDERS),
                        "--quiet": None,
                    }
                )
            )
        )
    if cmd == "demo":
        return ["demo"] + draw(flags({"--out": FOLDERS}))
    return draw(
        st.lists(
            st.sampled_from(
                [
                    "--help",
                    "-h",
                    "stand.",
                    "terrain",
                    "x",
                    "--seed",
                    "-o",
                    "",
                    "--",
                    "campaign",
                    "--version",
                ]
            ),
            max_size=3,
        )
    )


def _short_enough(text: str) -> bool:
    """Would argparse take this --time-limit as a number of seconds over 0.05?"""
    try:
        value = float(text)
    except ValueError:
        return False
    return 0.05 < value <= cli.MAX_TIME_LIMIT_S  # these would run a long simulation


# ----------------------------------------------------------------------------- the harness
class Accepted(BaseException):
    """The input passed every check and the long work was about to start."""


CURRENT = {"cmd": None}


@pytest.fixture(scope="module", autouse=True)
def cut_off_long_work():
    from roughdog.experiments import campaign, plots, trial
    from roughdog.learning import hal
    from roughdog.sim.start import check_start
    from roughdog.teach import server, session

    real_plot_course, real_run_trial = plots.plot_course, trial.run_trial

    def accepted(*args, **kwargs):
        raise Accepted

    def plot_course(*args, **kwargs):
        if CURRENT["cmd"] == "demo":
            raise Accepted
        return real_plot_course(*args, **kwargs)

    def run_trial(course, **kwargs):
        if CURRENT["cmd"] == "cross":
            assert kwargs["config"].time_limit_s <= 0.05
            return real_run_trial(course, **kwargs)
        check_start(course)
        raise Accepted

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(session.TeachSession, "_replan", accepted)
        mp.setattr(server, "serve", accepted)
        mp.setattr(campaign, "_map", accepted)
        mp.setattr(hal, "learn_costs", accepted)
        mp.setattr(plots, "plot_course", plot_course)
        mp.setattr(trial, "run_trial", run_trial)
        yield


OUTPUT_OPTIONS = {"--json", "--video", "--plot", "-o", "--output"}


def precreate_outputs(tmp: Path, argv: list[str], trials: bytes) -> None:
    """Give each output the command names known bytes, so that a refusal can be seen to
    leave it alone; an output folder gets a campaign's trials.jsonl and report."""
    for flag, value in itertools.pairwise(argv):
        if not value.lower().startswith(("out", "dir/in", "camp")):
            continue  # the others are left absent, or are inputs, or lie outside
        path = tmp / value
        if path.exists() or not path.parent.is_dir():
            continue
        if flag == "--out":
            path.mkdir()
            (path / "trials.jsonl").write_bytes(trials)
            (path / "report.md").write_bytes(b"# an earlier report\n")
        elif flag in OUTPUT_OPTIONS:
            path.write_bytes(b"earlier bytes of " + value.encode())


def snapshot(tmp: Path) -> dict[Path, bytes]:
    return {p: p.read_bytes() for p in tmp.rglob("*") if p.is_file() and not p.is_symlink()}


@contextlib.contextmanager
def workspace():
    tmp = Path(tempfile.mkdtemp(prefix="roughdog-cli-case-"))
    cwd = os.getcwd()
    os.chdir(tmp)
    try:
        yield tmp
    finally:
        os.chdir(cwd)
        shutil.rmtree(tmp, ignore_errors=True)


def run_cli(argv: list[str]) -> tuple[int | str, str, str]:
    out, err = io.StringIO(), io.StringIO()
    CURRENT["cmd"] = argv[0] if argv else None
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                code = cli.main(argv)
            except SystemExit as exc:
                code = exc.code
            except Accepted:
                code = "accepted"
    finally:
        CURRENT["cmd"] = None
    return code, out.getvalue(), err.getvalue()


def known_change(argv: list[str], path: Path, before: bytes, after: bytes | None) -> bool:
    """A refused campaign cut a torn last line off an earlier trials.jsonl (reported: read
    before refusing, campaign.py read_results)."""
    return (
        argv[:1] == ["campaign"]
        and path.name == "trials.jsonl"
        and after is not None
        and not before.endswith(b"\n")
        and after == before[: before.rfind(b"\n") + 1]
    )


def check(tmp: Path, argv: list[str]) -> None:
    """Run one command line in `tmp` and hold it to the contract."""
    before = snapshot(tmp)
    try:
        code, _, stderr = run_cli(argv)
    except Exception as exc:  # a traceback from the CLI
        if not known_bug(exc):
            raise
        event(f"known bug: {known_bug(exc)}")
        return
    event(f"{argv[0] if argv else '-'}: {code}")
    assert code in (0, 1, 2, "accepted"), (argv, code, stderr)
    assert "Traceback" not in stderr, (argv, stderr)
    if code != 2:
        return
    lines = stderr.strip().splitlines()
    assert len(lines) == 1, (argv, stderr)
    for path, data in before.items():
        after = path.read_bytes() if path.is_file() else None
        if after != data and known_change(argv, path, data, after):
            event("known bug: refused campaign truncated trials.jsonl")
            continue
        assert after == data, (argv, path.relative_to(tmp), data[:60], after and after[:60])


@fuzz_settings(250)
@given(command_lines(), st.sampled_from(sorted(TRIALS)))
def test_any_command_line_exits_0_1_or_2_and_a_refusal_touches_nothing(argv, trials):
    with workspace() as tmp:
        make_inputs(tmp)
        precreate_outputs(tmp, argv, TRIALS[trials])
        check(tmp, argv)


# ----------------------------------------------------------------------------- outputs kept
# The commands that read what they will write to (a campaign its folder, a teaching session
# its demonstrations), each given an output that exists, with inputs more often good.
SPECS = {
    "good": SPEC,
    "too many seeds": SPEC.replace(b"seeds = [0]", b"seeds = 100000000"),
    "missing course": SPEC.replace(b'terrain = "flat"', b'terrain = "missing.npz"'),
    "renamed config": SPEC.replace(b"[configs.quick]", b"[configs.other]"),
    "longer trials": SPEC.replace(b"time_limit_s = 1.0", b"time_limit_s = 2.0"),
    "not toml": b"seeds = [\n",
}
DEMOS = {
    "garbage": b"earlier bytes",
    "empty": b"",
    "a list": b"[]",
    "shipped": (ROOT / "experiments" / "demos" / "train-rocks-A0-8cm.json").read_bytes(),
    "full of courses": (
        '{"format": "roughdog-demos/1", "courses": {'
        + ", ".join(f'"c{i}": {{"terrain": "steps", "board_seed": {i}}}' for i in range(8))
        + "}}"
    ).encode(),
    "another format": b'{"format": "roughdog-demos/2"}',
}


@st.composite
def reading_writers(draw):
    """(argv, files to make beforehand: name -> bytes)."""
    cmd = draw(st.sampled_from(["campaign", "teach", "learn-costs"]))
    if cmd == "campaign":
        files = {
            "spec.toml": SPECS[draw(st.sampled_from(sorted(SPECS)))],
            "camp/trials.jsonl": TRIALS[draw(st.sampled_from(sorted(TRIALS)))],
            "camp/identities.json": b'{"configs": {}, "courses": {}}\n',
            "camp/report.md": b"# an earlier report\n",
        }
        argv = ["campaign", "spec.toml", "--out", "camp", "--quiet"] + draw(
            st.sampled_from([[], ["--workers", "1"], ["--workers", "0"], ["--workers", "nan"]])
        )
        return argv, files
    files = {"out.json": DEMOS[draw(st.sampled_from(sorted(DEMOS)))]}
    if cmd == "teach":
        argv = [
            "teach",
            draw(st.sampled_from(["flat", "steps", "course.npz", "missing.npz"])),
            "-o",
            "out.json",
            "--no-browser",
        ] + draw(
            st.sampled_from(
                [
                    [],
                    ["--costs", "costs.json"],
                    ["--costs", "badcosts.json"],
                    ["--port", "-1"],
                    ["--height-cm", "nan"],
                ]
            )
        )
        return argv, files
    argv = [
        "learn-costs",
        draw(st.sampled_from(["demos.json", "out.json", "missing.json"])),
        "-o",
        "out.json",
    ] + draw(st.sampled_from([[], ["--only", "route"], ["--only", "x"]]))
    return argv, files


@fuzz_settings(120)
@given(reading_writers())
def test_a_refusal_leaves_what_the_command_would_write_alone(case):
    argv, files = case
    with workspace() as tmp:
        make_inputs(tmp)
        for name, data in files.items():
            (tmp / name).parent.mkdir(parents=True, exist_ok=True)
            (tmp / name).write_bytes(data)
        check(tmp, argv)


# ----------------------------------------------------------------------------- found bugs
# Minimal cases of what the properties above found (see fuzzvalues.KNOWN_BUGS, known_change).
def test_a_time_limit_under_one_control_cycle_is_not_a_crash():
    with workspace():
        code, _, stderr = run_cli(["cross", "flat", "--time-limit", "0.001"])
    assert code in (1, 2), stderr


def test_a_refused_campaign_leaves_a_torn_trials_file_alone():
    with workspace() as tmp:
        make_inputs(tmp)
        (tmp / "camp").mkdir()
        (tmp / "camp" / "trials.jsonl").write_bytes(b"garbage\n" + GOOD_LINE[:20])
        code, _, stderr = run_cli(["campaign", "spec.toml", "--out", "camp", "--quiet"])
        assert code == 2, stderr
        assert (tmp / "camp" / "trials.jsonl").read_bytes() == b"garbage\n" + GOOD_LINE[:20]


def test_a_campaign_refused_for_a_missing_costs_file_leaves_its_folder_alone(monkeypatch):
    monkeypatch.setattr(campaign_module, "_map", REAL_MAP)
    spec = SPEC.replace(
        b'behaviour = "stand"\ntime_limit_s = 1.0',
        b'behaviour = "walk"\ncosts = "missing.json"\ntime_limit_s = 0.05',
    )
    identities = b'{"configs": {}, "courses": {}}\n'
    with workspace() as tmp:
        make_inputs(tmp)
        (tmp / "spec.toml").write_bytes(spec)
        (tmp / "camp").mkdir()
        (tmp / "camp" / "identities.json").write_bytes(identities)
        code, _, stderr = run_cli(
            ["campaign", "spec.toml", "--out", "camp", "--workers", "1", "--quiet"]
        )
        assert code == 2 and "missing.json" in stderr, (code, stderr)
        assert (tmp / "camp" / "identities.json").read_bytes() == identities
