"""Pictures of courses and runs (matplotlib, headless)."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from roughdog.control.telemetry import Telemetry
from roughdog.terrain import HeightMap


def _figure(course: HeightMap):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    x0, x1, y0, y1 = course.extent_m
    h = 0.5 * course.resolution
    aspect = (y1 - y0) / (x1 - x0)
    fig, ax = plt.subplots(figsize=(10, max(2.5, 10 * aspect + 1.0)), dpi=110)
    im = ax.imshow(
        100.0 * np.asarray(course.heights),
        origin="lower",
        cmap="terrain",
        extent=(x0 - h, x1 + h, y0 - h, y1 + h),
        interpolation="nearest",
    )
    fig.colorbar(im, ax=ax, label="height (cm)", fraction=0.025, pad=0.01)
    sx, sy, yaw = course.start
    ax.plot(sx, sy, "o", color="tab:green", ms=8, label="start")
    ax.arrow(sx, sy, 0.12 * np.cos(yaw), 0.12 * np.sin(yaw), width=0.008, color="tab:green")
    d = course.direction
    n = np.array([-d[1], d[0]])
    g = np.asarray(course.goal)
    half = 0.5 * (y1 - y0)
    ax.plot(*np.stack([g - half * n, g + half * n]).T, "--", color="tab:red", label="goal line")
    ax.plot(*g, "x", color="tab:red", ms=9)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_xlim(x0 - h, x1 + h)
    ax.set_ylim(y0 - h, y1 + h)
    title = course.name or course.terrain_id or "course"
    ax.set_title(f"{title}: max obstacle {100 * course.max_height_m:.1f} cm")
    return fig, ax


def save_figure(fig, path: str | Path) -> None:
    """Write atomically: a failure leaves any existing file untouched."""
    import matplotlib.pyplot as plt

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.stem + ".part" + path.suffix)
    fig.savefig(tmp, bbox_inches="tight")
    plt.close(fig)
    os.replace(tmp, path)


def plot_course(
    course: HeightMap,
    path: str | Path,
    *,
    body_path_xy: np.ndarray | None = None,
    footholds_xy: np.ndarray | None = None,
) -> None:
    """Height map with start, goal line and optional executed body path / footholds."""
    fig, ax = _figure(course)
    if body_path_xy is not None and len(body_path_xy):
        ax.plot(body_path_xy[:, 0], body_path_xy[:, 1], "-", color="k", lw=1.5, label="body")
    if footholds_xy is not None and len(footholds_xy):
        ax.plot(
            footholds_xy[:, 0], footholds_xy[:, 1], ".", color="tab:blue", ms=5, label="footholds"
        )
    ax.legend(loc="upper right", fontsize=8)
    save_figure(fig, path)


def plot_crossing(course: HeightMap, rollout, telemetry: Telemetry, path: str | Path) -> None:
    """Paper Fig. 14: height map with the route, planned and executed footholds and the
    body path."""
    fig, ax = _figure(course)
    if telemetry.route_xy is not None:
        ax.plot(*telemetry.route_xy.T, "--", color="white", lw=1.2, label="route (last)")
    planned, executed = telemetry.footholds_planned_W, telemetry.footholds_executed_W
    if len(planned):
        ax.plot(
            planned[:, 0],
            planned[:, 1],
            "o",
            mfc="none",
            mec="tab:blue",
            ms=6,
            label="planned footholds",
        )
    if len(executed):
        ax.plot(
            executed[:, 0],
            executed[:, 1],
            "+",
            color="tab:orange",
            ms=6,
            label="executed footholds",
        )
    _body_path(ax, rollout, telemetry)
    ax.legend(loc="upper right", fontsize=8)
    save_figure(fig, path)


LEG_COLOURS = ("tab:red", "tab:blue", "tab:green", "tab:purple")  # FL, FR, BL, BR
GAIT_COLOURS = {"walk": "k", "trot": "tab:red"}


def _body_path(ax, rollout, telemetry: Telemetry) -> None:
    """The body's path: black, or coloured by gait where a gait selector ran."""
    xy = rollout.p_WB[:, :2]
    if not telemetry.gaits:
        ax.plot(xy[:, 0], xy[:, 1], "-", color="k", lw=1.5, label="body")
        return
    gait = telemetry.gait_at(rollout.t_s)
    cuts = np.flatnonzero(gait[1:] != gait[:-1]) + 1
    labelled = set()
    for a, b in zip(np.r_[0, cuts], np.r_[cuts, len(xy)]):
        name = str(gait[a])
        seg = xy[a : min(b + 1, len(xy))]  # joined to the next segment's first point
        label = None if name in labelled else f"body ({name})"
        labelled.add(name)
        ax.plot(
            seg[:, 0], seg[:, 1], "-", color=GAIT_COLOURS.get(name, "tab:gray"), lw=1.5, label=label
        )


def plot_previews(
    panels: dict[tuple[str, str], tuple[HeightMap, object]], path: str | Path
) -> None:
    """A grid of planned crossings (paper Fig. 14): rows are variants, columns courses; each
    panel the height map, the route and the previewed footsteps (`planning.preview`)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = list(dict.fromkeys(r for r, _ in panels))
    cols = list(dict.fromkeys(c for _, c in panels))
    fig, axes = plt.subplots(
        len(rows), len(cols), figsize=(6.5 * len(cols), 2.6 * len(rows)), dpi=100, squeeze=False
    )
    for (r, c), (course, preview) in panels.items():
        ax = axes[rows.index(r), cols.index(c)]
        x0, x1, y0, y1 = course.extent_m
        ax.imshow(
            100.0 * np.asarray(course.heights),
            origin="lower",
            cmap="terrain",
            extent=(x0, x1, y0, y1),
            interpolation="nearest",
        )
        ax.plot(*preview.route.waypoints_xy.T, "-", color="white", lw=1.6)
        for leg, colour in enumerate(LEG_COLOURS):
            xy = np.array([s.target_W[:2] for s in preview.steps if s.leg == leg]).reshape(-1, 2)
            ax.plot(*xy.T, ".", color=colour, ms=3.5)
        ax.axvline(course.goal[0], color="tab:red", ls="--", lw=1)
        ax.set_title(
            f"{r} on {c}" + ("" if preview.reached_goal else " (plan stops short)"), fontsize=9
        )
        ax.set_xticks([])
        ax.set_yticks([])
    save_figure(fig, path)


def plot_learning_curve(shifts_m, outcomes, path: str | Path, *, title: str = "") -> None:
    """A PGSD learning curve: each trial's shift back, marked by how the jump went."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    marks = {
        "landed": ("o", "tab:green"),
        "short": ("v", "tab:orange"),
        "flipped": ("^", "tab:red"),
        "fell": ("x", "tab:purple"),
        "error": ("s", "k"),
    }
    fig, ax = plt.subplots(figsize=(6.4, 3.2))
    t = np.arange(1, len(shifts_m) + 1)
    ax.plot(t, 100 * np.asarray(shifts_m), color="0.7", lw=1, zorder=1)
    for name, (m, col) in marks.items():
        on = np.array([o == name for o in outcomes], dtype=bool)
        if on.any():
            ax.scatter(t[on], 100 * np.asarray(shifts_m)[on], marker=m, color=col, label=name)
    ax.set_xlabel("trial")
    ax.set_ylabel("shift back (cm)")
    ax.set_title(title)
    ax.legend(loc="best", fontsize=8)
    save_figure(fig, path)
