"""The faults campaign's two curves: the walk's success against push size and against the
share of slippery patches, one line per course height, with Wilson 95 % intervals.

Run: python experiments/faults_plot.py   (after `roughdog campaign experiments/faults.toml
--out experiments/reports/faults`; writes faults.png and curves.md there)
"""

from __future__ import annotations

import json
import tomllib
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from scipy import stats  # noqa: E402

from roughdog.conventions import GRAVITY_M_S2  # noqa: E402
from roughdog.robot.params import LITTLEDOG  # noqa: E402

HERE = Path(__file__).resolve().parent
SPEC = HERE / "faults.toml"
OUT = HERE / "reports" / "faults"
# (key in the profile table, axis label, scale from the key's unit to the axis's)
CURVES = (
    ("push_force_n", "push force (N), 0.1 s every 5 s on average", 1.0),
    ("slip_fraction", "slippery patches (% of the 10 cm patches, friction 0.3)", 100.0),
)


def fault_levels(spec: dict) -> dict[str, dict[str, float]]:
    """Each configuration's level of each fault (0 where its profile leaves it off)."""
    levels = {}
    for name, table in spec["configs"].items():
        profile = table.get("profile", "ideal")
        profile = profile if isinstance(profile, dict) else {"base": profile}
        if profile.get("base") != "hw":
            raise SystemExit(f"faults_plot: config {name!r} is not a variant of hw")
        levels[name] = {key: float(profile.get(key, 0.0)) for key, _, _ in CURVES}
    return levels


def wilson_pct(k: int, n: int) -> tuple[float, float]:
    ci = stats.binomtest(k, n).proportion_ci(confidence_level=0.95, method="wilson")
    return 100.0 * ci.low, 100.0 * ci.high


def tally(trials: list[dict], levels: dict[str, dict[str, float]]):
    """{curve key: {height_cm: {level: (successes, trials)}}}; a configuration joins a curve
    when every other fault is off (so hw, with none, is the 0 of both). A trial that ended in
    a simulation error is not a result and is left out."""
    out: dict[str, dict[float, dict[float, list[int]]]] = {key: {} for key, _, _ in CURVES}
    for t in trials:
        if t.get("error"):
            continue
        lv = levels[t["config"]]
        for key, _, _ in CURVES:
            if any(v for k, v in lv.items() if k != key):
                continue
            cell = out[key].setdefault(t["max_height_cm"], {}).setdefault(lv[key], [0, 0])
            cell[0] += bool(t["success"])
            cell[1] += 1
    return {
        key: {h: dict(sorted(c.items())) for h, c in sorted(by_h.items())}
        for key, by_h in out.items()
    }


def plot(curves, path: Path) -> None:
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
    for ax, (key, label, scale) in zip(axes, CURVES):
        for i, (height, cells) in enumerate(curves[key].items()):
            x = [scale * level for level in cells]
            pct = [100.0 * k / n for k, n in cells.values()]
            lo, hi = zip(*(wilson_pct(k, n) for k, n in cells.values()))
            shift = (i - 0.5) * 0.012 * (max(x) - min(x) or 1.0)  # keep the bars apart
            ax.errorbar(
                [v + shift for v in x],
                pct,
                yerr=[[p - a for p, a in zip(pct, lo)], [b - p for p, b in zip(pct, hi)]],
                marker="o",
                capsize=3,
                label=f"rocks {height:g} cm (B0)",
            )
        ax.set_xlabel(label)
        ax.set_ylim(-3, 103)
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("success (%), Wilson 95 % interval")
    n = next(iter(next(iter(curves[CURVES[0][0]].values())).values()))[1]
    axes[0].legend(loc="lower left")
    fig.suptitle(f"The walk under hw with faults added ({n} seeds a point)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def table(curves) -> str:
    lines = [
        "# Faults survived: the walk's success under hw with faults added",
        "",
        "From `experiments/faults.toml` (trials in `trials.jsonl`); regenerate with "
        "`python experiments/faults_plot.py`.",
        "Success: crossings / trials, percent, "
        "Wilson 95 % interval. One board a height (B0), 10 seeds; `hw` (the 0 of both "
        "curves) is Table 2's hw, run for run.",
        "",
        f"For scale: a push of F newtons for 0.1 s would change the "
        f"{LITTLEDOG.total_mass_kg:.2f} kg robot's velocity by F x 0.1 / "
        f"{LITTLEDOG.total_mass_kg:.2f} m/s if nothing held it; its weight is "
        f"{LITTLEDOG.total_mass_kg * GRAVITY_M_S2:.1f} N.",
        "",
    ]
    for key, label, scale in CURVES:
        heights = list(curves[key])
        lines += [
            f"## Success against {label}",
            "",
            "| level | " + " | ".join(f"rocks {h:g} cm" for h in heights) + " |",
            "|---|" + "---|" * len(heights),
        ]
        levels = sorted({lv for cells in curves[key].values() for lv in cells})
        for level in levels:
            row = []
            for h in heights:
                if level not in curves[key][h]:
                    row.append("")
                    continue
                k, n = curves[key][h][level]
                lo, hi = wilson_pct(k, n)
                row.append(f"{k}/{n} = {100.0 * k / n:.0f} % ({lo:.0f}-{hi:.0f})")
            lines.append(f"| {scale * level:g} | " + " | ".join(row) + " |")
        lines.append("")
    return "\n".join(lines)


def main() -> None:
    spec = tomllib.loads(SPEC.read_text())
    trials = [
        json.loads(line) for line in (OUT / "trials.jsonl").read_text().splitlines() if line.strip()
    ]
    curves = tally(trials, fault_levels(spec))
    plot(curves, OUT / "faults.png")
    (OUT / "curves.md").write_text(table(curves))
    print(
        f"wrote {(OUT / 'faults.png').relative_to(HERE.parent)}, "
        f"{(OUT / 'curves.md').relative_to(HERE.parent)}"
    )


if __name__ == "__main__":
    main()
