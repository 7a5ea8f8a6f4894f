"""Campaigns: a TOML spec of courses x seeds x configurations, run in parallel, resumable.

Each finished trial is appended to `trials.jsonl` as one line with a single write, so a kill
loses at most the trials still running; a torn last line is dropped on resume. The spec:

    name = "stand-smoke"
    seeds = [0, 1, 2]          # or an integer n for seeds 0..n-1
    [[courses]]
    terrain = "rocks"          # a terrain class, or a path to a .npz course
    height_cm = 6.4
    board_seed = 0             # optional, default 0; or board_seeds = n (boards 0..n-1),
                               # {first = a, count = n} (boards a..a+n-1) or a list: one
                               # course per board, e.g. for development statistics
    family = "A"               # optional, "A" (development) or "B" (evaluation)
    [configs.ideal]
    behaviour = "stand"
    profile = "ideal"          # or a variant, e.g. {base = "hw", latency_cycles = 0}; any
                               # other key is an option of the behaviour's config
"""

from __future__ import annotations

import dataclasses
import fcntl
import json
import multiprocessing as mp
import os
import re
import tomllib
from collections.abc import Iterable
from pathlib import Path

from roughdog import RoughdogError, is_finite_number, show_value
from roughdog.experiments.analyses import get_analysis
from roughdog.experiments.trial import (
    TrialConfig,
    TrialResult,
    course_identity,
    run_trial,
    trial_identity,
)
from roughdog.files import write_text_atomic
from roughdog.sim.start import check_start
from roughdog.terrain.courses import CourseSpec, load_course

TRIALS_FILE = "trials.jsonl"
IDENTITIES_FILE = "identities.json"  # each configuration and course as its trials ran
LOCK_FILE = ".campaign.lock"
MAX_SEEDS = 10_000  # seeds (or boards) of one list or range
MAX_TRIALS = 100_000
MAX_SEED = 2**32 - 1
MAX_HEIGHT_CM = 30.0
MAX_SPEC_BYTES = 1 << 20
NAME_PATTERN = re.compile(r"[A-Za-z0-9][A-Za-z0-9._-]{0,99}")


@dataclasses.dataclass(frozen=True)
class CampaignSpec:
    name: str
    courses: tuple[CourseSpec, ...]
    seeds: tuple[int, ...]
    configs: tuple[TrialConfig, ...]
    analyses: tuple[str, ...] = ()  # per-trial analyses kept in each line and reported

    def trials(self) -> list[tuple[CourseSpec, int, TrialConfig]]:
        """Seed-major, so a campaign stopped part way leaves every (course, config) cell with
        about the same number of seeds."""
        return [(c, s, k) for s in self.seeds for c in self.courses for k in self.configs]


def _need(table: dict, key: str, where: str):
    if key not in table:
        raise RoughdogError(f"campaign spec: {where} is missing {key!r}")
    return table[key]


def _keys(keys) -> str:
    """Unknown keys as a message lists them: quoted, at most five."""
    keys = sorted(keys)
    return ", ".join(map(show_value, keys[:5])) + (" ..." if len(keys) > 5 else "")


def _integer(v) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


def _seed_list(raw, what: str) -> tuple[int, ...]:
    """n -> 0..n-1, {first = a, count = n} -> a..a+n-1, or a non-empty list of distinct
    integers as given; at most MAX_SEEDS of them, each in [0, MAX_SEED]."""
    if _integer(raw) and raw > 0:
        first, count = 0, raw
    elif (
        isinstance(raw, dict)
        and set(raw) == {"first", "count"}
        and _integer(raw["first"])
        and _integer(raw["count"])
        and raw["first"] >= 0
        and raw["count"] > 0
    ):
        first, count = raw["first"], raw["count"]
    elif isinstance(raw, list) and raw and all(_integer(s) and s >= 0 for s in raw):
        if len(raw) > MAX_SEEDS:
            raise RoughdogError(f"{what}: {len(raw)} entries, at most {MAX_SEEDS}")
        if max(raw) > MAX_SEED:
            raise RoughdogError(f"{what}: {show_value(max(raw))} is above {MAX_SEED}")
        repeated = sorted({s for s in raw if raw.count(s) > 1})
        if repeated:
            raise RoughdogError(
                f"{what}: {', '.join(map(str, repeated))} listed twice (the "
                "same trial would run twice)"
            )
        return tuple(raw)
    else:
        raise RoughdogError(
            f"{what} must be a positive integer, {{first, count}} or a list of "
            "distinct integers >= 0"
        )
    if count > MAX_SEEDS:
        raise RoughdogError(f"{what}: {show_value(count)} of them, at most {MAX_SEEDS}")
    if first + count - 1 > MAX_SEED:
        raise RoughdogError(f"{what}: {show_value(first + count - 1)} is above {MAX_SEED}")
    return tuple(range(first, first + count))


def _height_cm(value, where: str) -> float:
    if not (is_finite_number(value) and 0.0 < value <= MAX_HEIGHT_CM):
        raise RoughdogError(
            f"{where}: 'height_cm' must be a number in (0, {MAX_HEIGHT_CM:g}], "
            f"got {show_value(value)}"
        )
    return float(value)


def _courses(table, where: str, base_dir: Path | None) -> list[CourseSpec]:
    """The courses one [[courses]] table names, each checked by loading it."""
    if not isinstance(table, dict):
        raise RoughdogError(f"{where}: expected a table, got {type(table).__name__}")
    unknown = set(table) - {"terrain", "height_cm", "board_seed", "board_seeds", "family"}
    if unknown:
        raise RoughdogError(f"{where}: unknown key(s) {_keys(unknown)}")
    if "board_seed" in table and "board_seeds" in table:
        raise RoughdogError(f"{where}: give 'board_seed' or 'board_seeds', not both")
    if "board_seeds" in table:
        boards = _seed_list(table["board_seeds"], f"{where}: 'board_seeds'")
    else:
        board = table.get("board_seed", 0)
        if not (_integer(board) and 0 <= board <= MAX_SEED):
            raise RoughdogError(
                f"{where}: 'board_seed' must be an integer in [0, {MAX_SEED}], "
                f"got {show_value(board)}"
            )
        boards = (board,)
    terrain = _need(table, "terrain", where)
    if not isinstance(terrain, str) or not terrain:
        raise RoughdogError(
            f"{where}: 'terrain' must be a class name or a .npz path, got {show_value(terrain)}"
        )
    if terrain.endswith(".npz") and base_dir is not None and not Path(terrain).is_absolute():
        terrain = str(base_dir / terrain)
    height = _height_cm(table.get("height_cm", 6.4), where)
    family = table.get("family", "A")
    if family not in ("A", "B"):
        raise RoughdogError(f'{where}: \'family\' must be "A" or "B", got {show_value(family)}')
    specs = [CourseSpec(terrain, height, board, family) for board in boards]
    for spec in specs:
        try:
            check_start(load_course(spec))  # fail now, not in a worker
        except RoughdogError as exc:
            raise RoughdogError(f"{where}: {exc}") from None
    return specs


def parse_spec(text: str, *, source: str = "spec", base_dir: Path | None = None) -> CampaignSpec:
    """Parse and validate a campaign spec; every problem is a one-line RoughdogError."""
    try:
        raw = tomllib.loads(text)
    except (tomllib.TOMLDecodeError, ValueError) as exc:  # ValueError: an integer past
        # Python's digit limit
        raise RoughdogError(
            f"{source}: not valid TOML ({str(exc).splitlines()[0][:200]})"
        ) from None
    unknown = set(raw) - {"name", "seeds", "courses", "configs", "analyses"}
    if unknown:
        raise RoughdogError(f"{source}: unknown key(s) {_keys(unknown)}")
    name = raw.get("name", "campaign")
    if not isinstance(name, str) or not NAME_PATTERN.fullmatch(name):
        raise RoughdogError(
            f"{source}: 'name' must be letters, digits, '.', '_' or '-' (at most "
            f"100, not starting with '.' or '-'), got {show_value(name)}"
        )
    seeds = _seed_list(_need(raw, "seeds", source), f"{source}: 'seeds'")
    tables = _need(raw, "courses", source)
    if not isinstance(tables, list) or not tables:
        raise RoughdogError(f"{source}: 'courses' must be a non-empty list of [[courses]] tables")
    courses: list[CourseSpec] = []
    for i, table in enumerate(tables):
        courses += _courses(table, f"{source} courses[{i}]", base_dir)
        if len(courses) > MAX_TRIALS:
            raise RoughdogError(f"{source}: more than {MAX_TRIALS} courses")
    labels = [c.label for c in courses]
    repeated = sorted({x for x in labels if labels.count(x) > 1})
    if repeated:
        raise RoughdogError(
            f"{source}: course {repeated[0]} is listed twice (the same trials would run twice)"
        )
    configs_raw = _need(raw, "configs", source)
    if not isinstance(configs_raw, dict) or not configs_raw:
        raise RoughdogError(f"{source}: 'configs' must hold at least one [configs.NAME] table")
    for config_name, table in configs_raw.items():
        if not isinstance(table, dict):
            raise RoughdogError(
                f"{source}: configs.{config_name} must be a table, got {type(table).__name__}"
            )
    n_trials = len(seeds) * len(courses) * len(configs_raw)
    if n_trials > MAX_TRIALS:
        raise RoughdogError(f"{source}: {n_trials} trials, at most {MAX_TRIALS}")
    configs = tuple(
        TrialConfig.from_dict(n, t, where=f"{source} configs.{n}") for n, t in configs_raw.items()
    )
    analyses = raw.get("analyses", [])
    if not isinstance(analyses, list) or len(set(map(show_value, analyses))) < len(analyses):
        raise RoughdogError(f"{source}: 'analyses' must be a list of distinct names")
    for a in analyses:
        try:
            get_analysis(a)
        except RoughdogError as exc:
            raise RoughdogError(f"{source}: 'analyses': {exc}") from None
    return CampaignSpec(name, tuple(courses), seeds, configs, tuple(analyses))


def load_spec(path: str | Path) -> CampaignSpec:
    path = Path(path)
    try:
        with path.open("rb") as f:  # read no further than the cap: /dev/zero is endless
            data = f.read(MAX_SPEC_BYTES + 1)
        if len(data) > MAX_SPEC_BYTES:
            raise RoughdogError(f"{path}: larger than {MAX_SPEC_BYTES >> 10} KiB; not a spec")
        text = data.decode("utf-8")
    except OSError as exc:
        raise RoughdogError(f"cannot read campaign spec {path}: {exc.strerror or exc}") from None
    except UnicodeDecodeError as exc:
        raise RoughdogError(f"{path}: not UTF-8 text (byte {exc.start})") from None
    return parse_spec(text, source=str(path), base_dir=path.parent)


def trial_key(terrain: str, seed: int, config: str) -> tuple[str, int, str]:
    return (terrain, int(seed), config)


def read_results(path: Path) -> list[TrialResult]:
    """Finished trials in a jsonl file; a torn last line (from a kill) is cut off the file."""
    if not path.exists():
        return []
    if not path.is_file():
        raise RoughdogError(f"{path}: not a file")
    raw = path.read_bytes()
    torn = bool(raw) and not raw.endswith(b"\n")
    keep = raw.rfind(b"\n") + 1
    raw = raw[:keep]
    results = []
    for n, line in enumerate(raw.split(b"\n"), 1):
        if not line.strip():
            continue
        try:
            doc = json.loads(line.decode("utf-8"))
            if not isinstance(doc, dict):
                raise TypeError
            results.append(TrialResult.from_dict(doc))
        except (ValueError, KeyError, TypeError, RecursionError):
            raise RoughdogError(f"{path}: line {n} is not a trial result") from None
    if torn:  # only once the rest has been read as results: a refused file is left as it is
        with open(path, "r+b") as f:
            f.truncate(keep)
    return results


def _identities(spec: CampaignSpec) -> tuple[dict, dict, dict]:
    """Each course's and configuration's identity documents, and each trial's hash."""
    courses = {c.label: course_identity(c) for c in spec.courses}
    configs = {k.name: k.resolved() for k in spec.configs}
    hashes = {
        (c.label, k.name): trial_identity(courses[c.label], configs[k.name])
        for c in spec.courses
        for k in spec.configs
    }
    return courses, configs, hashes


def _changes(old: dict, new: dict, prefix: str = "") -> list[str]:
    """The leaves that differ between two identity documents, as 'key: old -> new'."""
    out = []
    for key in sorted(set(old) | set(new), key=str):
        a, b = old.get(key, "(absent)"), new.get(key, "(absent)")
        if isinstance(a, dict) and isinstance(b, dict):
            out += _changes(a, b, f"{prefix}{key}.")
        elif a != b:
            out.append(f"{prefix}{key}: {show_value(a)} -> {show_value(b)}")
    return out


def _check_resume(
    out: Path,
    done: list[TrialResult],
    spec: CampaignSpec,
    hashes: dict,
    courses: dict,
    configs: dict,
) -> None:
    """Refuse to resume into trials run under another course or configuration of the same
    name (naming what changed), or into lines written before trials had identities."""
    stale = [
        r
        for r in done
        if (r.terrain, r.config) in hashes
        and r.seed in set(spec.seeds)
        and r.identity != hashes[(r.terrain, r.config)]
    ]
    if not stale:
        return
    r = stale[0]
    if not r.identity:
        raise RoughdogError(
            f"{out / TRIALS_FILE}: {len(stale)} trial(s) of this spec have no "
            "identity (written by an older version); use a fresh --out"
        )
    try:
        before = json.loads((out / IDENTITIES_FILE).read_text())
        what = _changes(before["configs"][r.config], configs[r.config]) + _changes(
            before["courses"][r.terrain], courses[r.terrain]
        )
    except (OSError, ValueError, KeyError, TypeError):
        what = []
    detail = (
        "; ".join(what[:3]) + (" ..." if len(what) > 3 else "")
        if what
        else "its course, configuration or profile differs"
    )
    raise RoughdogError(
        f"{out / TRIALS_FILE}: configuration {r.config!r} on {r.terrain} no "
        f"longer matches the trials run under that name ({detail}); use a "
        "fresh --out or restore the spec"
    )


def _lock(out: Path) -> int:
    """An exclusive lock on the folder for this process's life: one campaign writes it."""
    fd = os.open(out / LOCK_FILE, os.O_WRONLY | os.O_CREAT, 0o644)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        os.close(fd)
        raise RoughdogError(f"{out}: another campaign is running into this folder") from None
    return fd


def _append_line(fd: int, line: str) -> None:
    os.write(fd, (line + "\n").encode())
    os.fsync(fd)


def _run_one(job: tuple[CourseSpec, int, TrialConfig, str, tuple[str, ...]]) -> str:
    course_spec, seed, config, identity, analyses = job
    course = load_course(course_spec)
    run = run_trial(course, seed=seed, config=config, terrain_label=course_spec.label)
    docs = {} if run.result.error else {a: get_analysis(a).per_trial(course, run) for a in analyses}
    return dataclasses.replace(run.result, identity=identity, analyses=docs).to_json()


def run_campaign(
    spec: CampaignSpec, out_dir: str | Path, *, workers: int = 1, progress: bool = True
) -> list[TrialResult]:
    """Run every trial not already in `out_dir/trials.jsonl`; return all results. Refuses a
    folder another campaign is writing, and trials whose course or configuration changed."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    lock = _lock(out)
    try:
        path = out / TRIALS_FILE
        courses, configs, hashes = _identities(spec)
        done = read_results(path)
        _check_resume(out, done, spec, hashes, courses, configs)
        have = {trial_key(r.terrain, r.seed, r.config) for r in done}
        todo = [
            (c, s, k, hashes[(c.label, k.name)], spec.analyses)
            for c, s, k in spec.trials()
            if trial_key(c.label, s, k.name) not in have
        ]
        _record_identities(out, courses, configs)
        fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
        try:
            for line in _map(
                todo,
                workers,
                progress,
                total=len(spec.trials()),
                initial=len(spec.trials()) - len(todo),
            ):
                _append_line(fd, line)
        finally:
            os.close(fd)
        return _unique(read_results(path))
    finally:
        os.close(lock)


def _unique(results: list[TrialResult]) -> list[TrialResult]:
    """The first line of each trial (a file written twice over by an older version)."""
    seen: dict[tuple[str, int, str], TrialResult] = {}
    for r in results:
        seen.setdefault(trial_key(r.terrain, r.seed, r.config), r)
    return list(seen.values())


def _record_identities(out: Path, courses: dict, configs: dict) -> None:
    """Keep, beside the trials, what each configuration and course was, so that a later
    change can be named; entries of earlier specs into the same folder are kept."""
    path = out / IDENTITIES_FILE
    try:
        doc = json.loads(path.read_text())
        if not isinstance(doc, dict):
            doc = {}
    except (OSError, ValueError):
        doc = {}
    doc = {
        "configs": {**doc.get("configs", {}), **configs},
        "courses": {**doc.get("courses", {}), **courses},
    }
    write_text_atomic(path, json.dumps(doc, indent=1, sort_keys=True) + "\n")


def _map(jobs: list, workers: int, progress: bool, *, total: int, initial: int) -> Iterable[str]:
    from tqdm import tqdm

    bar = tqdm(
        total=total,
        initial=initial,
        disable=not progress,
        unit="trial",
        desc="campaign",
        dynamic_ncols=True,
    )
    try:
        if workers <= 1 or len(jobs) <= 1:
            for job in jobs:
                yield _run_one(job)
                bar.update()
            return
        ctx = mp.get_context("spawn")
        with ctx.Pool(min(workers, len(jobs))) as pool:
            for line in pool.imap_unordered(_run_one, jobs):
                yield line
                bar.update()
    finally:
        bar.close()
