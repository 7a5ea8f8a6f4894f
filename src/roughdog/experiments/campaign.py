"""Campaigns: a spec's trials (`experiments.spec`) run in parallel processes, resumably.

Each finished trial is appended to `trials.jsonl` as one line with a single write, so a kill
loses at most the trials still running; a torn last line is dropped on resume. Each line
carries its trial's identity; a folder takes one campaign at a time, and trials whose course
or configuration changed under the same name are refused, naming the change.
"""

from __future__ import annotations

import dataclasses
import fcntl
import json
import multiprocessing as mp
import os
from collections.abc import Iterable
from pathlib import Path

from roughdog import RoughdogError, show_value
from roughdog.experiments.analyses import get_analysis
from roughdog.experiments.spec import CampaignSpec, load_spec, parse_spec
from roughdog.experiments.trial import (
    TrialConfig,
    TrialResult,
    course_identity,
    run_trial,
    trial_identity,
)
from roughdog.files import write_text_atomic
from roughdog.terrain.courses import CourseSpec, load_course

TRIALS_FILE = "trials.jsonl"
IDENTITIES_FILE = "identities.json"  # each configuration and course as its trials ran
LOCK_FILE = ".campaign.lock"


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
    seeds = set(spec.seeds)
    stale = [
        r
        for r in done
        if (r.terrain, r.config) in hashes
        and r.seed in seeds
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


__all__ = ["CampaignSpec", "load_spec", "parse_spec", "read_results", "run_campaign"]
