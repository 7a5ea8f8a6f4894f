"""Campaign specs: a TOML file of courses x seeds x configurations, every value checked for
its type and range when it is read (one-line RoughdogErrors naming the place). The format:

    name = "stand-smoke"
    seeds = [0, 1, 2]          # or an integer n for seeds 0..n-1, or {first = a, count = n}
    analyses = ["falls"]       # optional: per-trial analyses (experiments.analyses)
    [[courses]]
    terrain = "rocks"          # a terrain class, or a path to a .npz course
    height_cm = 6.4
    board_seed = 0             # optional, default 0; or board_seeds = n (boards 0..n-1),
                               # {first = a, count = n} (boards a..a+n-1) or a list: one
                               # course per board, e.g. for development statistics
    family = "A"               # optional, "A" (development) or "B" (evaluation)
    shape = "boulders"         # optional: one of the class's generators (`roughdog terrain
                               # list`), default its first; or shapes = [...] or "all"
    classed = false            # optional, default true: false loads the course with no
                               # class, so the gait selector judges it by its ground alone
    [configs.ideal]
    behaviour = "stand"
    profile = "ideal"          # or a variant, e.g. {base = "hw", latency_cycles = 0}; any
                               # other key is an option of the behaviour's config
"""

from __future__ import annotations

import dataclasses
import re
import tomllib
from pathlib import Path

from roughdog import RoughdogError, is_finite_number, show_value
from roughdog.experiments.analyses import get_analysis
from roughdog.experiments.trial import TrialConfig
from roughdog.sim.start import check_start
from roughdog.terrain.courses import CourseSpec, load_course
from roughdog.terrain.generators import SHAPES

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
    keys = {
        "terrain",
        "height_cm",
        "board_seed",
        "board_seeds",
        "family",
        "shape",
        "shapes",
        "classed",
    }
    unknown = set(table) - keys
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
    classed = table.get("classed", True)
    if not isinstance(classed, bool):
        raise RoughdogError(f"{where}: 'classed' must be true or false, got {show_value(classed)}")
    shapes = _shapes(table, terrain, where)
    specs = [
        CourseSpec(terrain, height, b, family, shape, classed) for shape in shapes for b in boards
    ]
    for spec in specs:
        try:
            check_start(load_course(spec))  # fail now, not in a worker
        except RoughdogError as exc:
            raise RoughdogError(f"{where}: {exc}") from None
    return specs


def _shapes(table, terrain: str, where: str) -> tuple[str | None, ...]:
    """The shapes a courses table names (`shape = "boulders"`, `shapes = ["mosaic",
    "stones"]` or `shapes = "all"`); None: none named, the class's first."""
    if "shape" in table and "shapes" in table:
        raise RoughdogError(f"{where}: give 'shape' or 'shapes', not both")
    if "shape" not in table and "shapes" not in table:
        return (None,)
    if terrain.endswith(".npz") or terrain not in SHAPES:
        raise RoughdogError(f"{where}: 'shape' needs a terrain class, got {show_value(terrain)}")
    known = tuple(SHAPES[terrain])
    names = [table["shape"]] if "shape" in table else table["shapes"]
    if names == "all":
        names = list(known)
    if not isinstance(names, list) or not names:
        raise RoughdogError(f"{where}: 'shapes' must be a list of names or \"all\"")
    for name in names:
        if name not in known:
            raise RoughdogError(
                f"{where}: {terrain} has no shape {show_value(name)}; known: {', '.join(known)}"
            )
    if len(set(names)) < len(names):
        raise RoughdogError(f"{where}: a shape is listed twice")
    return tuple(names)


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


__all__ = ["MAX_SEEDS", "MAX_TRIALS", "CampaignSpec", "load_spec", "parse_spec"]
