"""How falls begin. A fall's onset is where the trunk's tilt last rose past 10 degrees
(`metrics.fall_onset_index`). For the second before each onset, and every earlier second,
it keeps the share of time a lower leg (a shin capsule, not the foot) touched the terrain,
as the simulator logs it (`Rollout.shin_contact`), and whether a standing foot first sank
more than 1.5 cm below where it came down (a slide); the runs that crossed give the
baseline. Whether leaning shins and slides cause the falls is measured by
experiments/precursors.toml, in worlds without them."""

from __future__ import annotations

import collections

import numpy as np

from roughdog.conventions import Leg
from roughdog.experiments.analyses import Analysis

ONSET_DEG = 10.0
WINDOW_S = 1.0
LEANING = 0.25  # a second counts as leaning if a shin touched for at least this share of it
SLID_M = 0.015


def per_trial(course, run) -> dict:
    """The run's outcome and its one-second windows, last first (a fall's: from the second
    before its onset), each as [share of time any shin touched, each leg's share, slid]."""
    from roughdog.experiments.metrics import fall_onset_index, feet_slid_between, tilt_deg

    ro, ok = run.rollout, run.result.success
    if len(ro.t_s) < 2:
        return {"success": ok, "reason": ro.fall_reason, "onset_to_end_s": None, "seconds": []}
    n = round(WINDOW_S / float(np.median(np.diff(ro.t_s))))
    onset = None if ok else fall_onset_index(tilt_deg(ro.rpy), ONSET_DEG)
    end = len(ro.t_s) if onset is None else onset
    seconds = []
    for i in range(end, n - 1, -n):
        w = ro.shin_contact[i - n : i]
        slid = bool(feet_slid_between(ro.t_s, ro.contact, ro.p_W_feet, i - n, i, SLID_M))
        seconds.append(
            [
                round(float(w.any(axis=1).mean()), 3),
                [round(float(s), 3) for s in w.mean(axis=0)],
                slid,
            ]
        )
    return {
        "success": ok,
        "reason": ro.fall_reason or ("" if ok else "timeout"),
        "onset_to_end_s": None if onset is None else round(float(ro.t_s[-1] - ro.t_s[onset]), 3),
        "seconds": seconds,
    }


def _share(k: int, n: int) -> str:
    return f"{k} of {n} ({100 * k / n:.0f} %)" if n else "-"


def report(rows, pool) -> list[str]:
    docs = [doc for _, doc in rows]
    falls = [d for d in docs if d["onset_to_end_s"] is not None and d["seconds"]]
    crossed = [s for d in docs if d["success"] for s in d["seconds"]]
    last = [d["seconds"][0] for d in falls]
    earlier = [s for d in falls for s in d["seconds"][1:]]
    reasons = collections.Counter(d["reason"] for d in docs if not d["success"])
    legs = collections.Counter(
        Leg(k).name
        for any_, per_leg, _ in last
        if any_ >= LEANING
        for k, s in enumerate(per_leg)
        if s >= LEANING
    )
    both = collections.Counter((any_ >= LEANING, slid) for any_, _, slid in last)
    to_end = np.array([d["onset_to_end_s"] for d in falls])
    lines = [
        f"A fall's onset is where the trunk's tilt last rose past {ONSET_DEG:g} degrees; a "
        f"second is *leaning* if a shin touched the terrain for at least {100 * LEANING:g} % "
        f"of it, and a foot *slid* in it if a standing foot first sank more than "
        f"{100 * SLID_M:g} cm below where it came down.",
        "",
        f"{len(docs)} runs, {sum(d['success'] for d in docs)} crossed. Not crossed: "
        + (", ".join(f"{reason} {k}" for reason, k in reasons.most_common()) or "none")
        + ".",
        "",
    ]
    if len(to_end):
        lines += [
            f"From onset to the end of the run: median {np.median(to_end):.2f} s (quartiles "
            f"{np.percentile(to_end, 25):.2f}-{np.percentile(to_end, 75):.2f} s) over "
            f"{len(falls)} falls with an onset.",
            "",
        ]
    lines += [
        "| seconds | leaning | share of time a shin touched | a foot slid |",
        "|---|---|---|---|",
    ]
    for name, ws in (
        ("the second before a fall's onset", last),
        ("the falls' earlier seconds", earlier),
        ("every second of the runs that crossed", crossed),
    ):
        if not ws:
            lines.append(f"| {name} | - | - | - |")
            continue
        lines.append(
            f"| {name} | {_share(sum(a >= LEANING for a, _, _ in ws), len(ws))} | "
            f"{100 * float(np.mean([a for a, _, _ in ws])):.1f} % | "
            f"{_share(sum(s for _, _, s in ws), len(ws))} |"
        )
    lines += [
        "",
        "Leaning shins in the second before an onset: "
        + (", ".join(f"{leg} {k}" for leg, k in sorted(legs.items())) or "none")
        + ".",
        "",
        f"The second before an onset, of {len(last)} falls: leaning and a slide "
        f"{both[True, True]}, leaning alone {both[True, False]}, a slide alone "
        f"{both[False, True]}, neither {both[False, False]}.",
    ]
    return lines


ANALYSIS = Analysis("How falls begin", per_trial, report)
