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
import json
import multiprocessing as mp
import os
import tomllib
from pathlib import Path
from typing import Iterable

from roughdog import RoughdogError
from roughdog.experiments.courses import CourseSpec, load_course
from roughdog.experiments.trial import TrialConfig, TrialResult, run_trial

TRIALS_FILE = "trials.jsonl"


@dataclasses.dataclass(frozen=True)
class CampaignSpec:
    name: str
    courses: tuple[CourseSpec, ...]
    seeds: tuple[int, ...]
    configs: tuple[TrialConfig, ...]

    def trials(self) -> list[tuple[CourseSpec, int, TrialConfig]]:
        """Seed-major, so a campaign stopped part way leaves every (course, config) cell with
        about the same number of seeds."""
        return [(c, s, k) for s in self.seeds for c in self.courses for k in self.configs]


def _need(table: dict, key: str, where: str):
    if key not in table:
        raise RoughdogError(f"campaign spec: {where} is missing {key!r}")
    return table[key]


def _seed_list(raw, what: str) -> tuple[int, ...]:
    """n -> 0..n-1, {first = a, count = n} -> a..a+n-1, or a non-empty list of integers as
    given."""
    def integer(v) -> bool:
        return isinstance(v, int) and not isinstance(v, bool)

    if integer(raw) and raw > 0:
        return tuple(range(raw))
    if (isinstance(raw, dict) and set(raw) == {"first", "count"} and integer(raw["first"])
            and integer(raw["count"]) and raw["first"] >= 0 and raw["count"] > 0):
        return tuple(range(raw["first"], raw["first"] + raw["count"]))
    if isinstance(raw, list) and raw and all(integer(s) for s in raw):
        return tuple(raw)
    raise RoughdogError(f"{what} must be a positive integer, {{first, count}} or a list of "
                        f"integers")


def parse_spec(text: str, *, source: str = "spec", base_dir: Path | None = None) -> CampaignSpec:
    """Parse and validate a campaign spec; every problem is a one-line RoughdogError."""
    try:
        raw = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise RoughdogError(f"{source}: not valid TOML ({exc})") from None
    seeds = _seed_list(_need(raw, "seeds", source), f"{source}: 'seeds'")
    courses = []
    for i, table in enumerate(_need(raw, "courses", source)):
        where = f"{source} courses[{i}]"
        unknown = set(table) - {"terrain", "height_cm", "board_seed", "board_seeds", "family"}
        if unknown:
            raise RoughdogError(f"{where}: unknown key(s) {', '.join(sorted(unknown))}")
        if "board_seed" in table and "board_seeds" in table:
            raise RoughdogError(f"{where}: give 'board_seed' or 'board_seeds', not both")
        boards = (_seed_list(table["board_seeds"], f"{where}: 'board_seeds'")
                  if "board_seeds" in table else (int(table.get("board_seed", 0)),))
        terrain = str(_need(table, "terrain", where))
        if terrain.endswith(".npz") and base_dir is not None and not Path(terrain).is_absolute():
            terrain = str(base_dir / terrain)
        for board in boards:
            spec = CourseSpec(terrain, float(table.get("height_cm", 6.4)), board,
                              str(table.get("family", "A")))
            load_course(spec)  # fail now, not in a worker
            courses.append(spec)
    configs_raw = _need(raw, "configs", source)
    if not isinstance(configs_raw, dict) or not configs_raw:
        raise RoughdogError(f"{source}: 'configs' must hold at least one [configs.NAME] table")
    configs = tuple(TrialConfig.from_dict(n, t) for n, t in configs_raw.items())
    if not courses:
        raise RoughdogError(f"{source}: 'courses' is empty")
    return CampaignSpec(str(raw.get("name", "campaign")), tuple(courses), seeds, configs)


def load_spec(path: str | Path) -> CampaignSpec:
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise RoughdogError(f"cannot read campaign spec {path}: {exc.strerror}") from None
    return parse_spec(text, source=str(path), base_dir=path.parent)


def trial_key(terrain: str, seed: int, config: str) -> tuple[str, int, str]:
    return (terrain, int(seed), config)


def read_results(path: Path) -> list[TrialResult]:
    """Finished trials in a jsonl file; a torn last line (from a kill) is cut off the file."""
    if not path.exists():
        return []
    raw = path.read_bytes()
    if raw and not raw.endswith(b"\n"):
        keep = raw.rfind(b"\n") + 1
        with open(path, "r+b") as f:
            f.truncate(keep)
        raw = raw[:keep]
    results = []
    for n, line in enumerate(raw.decode().splitlines(), 1):
        if not line.strip():
            continue
        try:
            results.append(TrialResult.from_dict(json.loads(line)))
        except (json.JSONDecodeError, KeyError, TypeError):
            raise RoughdogError(f"{path}: line {n} is not a trial result") from None
    return results


def _append_line(fd: int, line: str) -> None:
    os.write(fd, (line + "\n").encode())
    os.fsync(fd)


def _run_one(job: tuple[CourseSpec, int, TrialConfig]) -> str:
    course_spec, seed, config = job
    result, _, _ = run_trial(load_course(course_spec), seed=seed, config=config,
                          terrain_label=course_spec.label)
    return result.to_json()


def run_campaign(spec: CampaignSpec, out_dir: str | Path, *, workers: int = 1,
                 progress: bool = True) -> list[TrialResult]:
    """Run every trial not already in `out_dir/trials.jsonl`; return all results."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    path = out / TRIALS_FILE
    done = read_results(path)
    have = {trial_key(r.terrain, r.seed, r.config) for r in done}
    todo = [j for j in spec.trials() if trial_key(j[0].label, j[1], j[2].name) not in have]
    fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
    try:
        for line in _map(todo, workers, progress, total=len(spec.trials()), initial=len(have)):
            _append_line(fd, line)
    finally:
        os.close(fd)
    return read_results(path)


def _map(jobs: list, workers: int, progress: bool, *, total: int, initial: int) -> Iterable[str]:
    from tqdm import tqdm

    bar = tqdm(total=total, initial=initial, disable=not progress, unit="trial",
               desc="campaign", dynamic_ncols=True)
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
