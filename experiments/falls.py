"""How falls begin: a diagnostic of the walk on the development boards.

Runs the default walk (`hw`) once on each of the first `dev_walks.BOARDS` family A boards
at 10.5 and 11.7 cm. A fall's onset is where the trunk's tilt last rose past 10 degrees
(`experiments.metrics.fall_onset_index`). For the second before each onset it counts the
time a lower leg (a shin capsule, not the foot) touched the terrain, as the simulator logs
it (`Rollout.shin_contact`), and whether a standing foot first sank more than 1.5 cm below
where it came down (a slide, as in slides.py), and sets both against every whole second of
the runs that crossed. The footstep planner keeps the shins a centimetre off the terrain at
each planned stance (unless no spot of a search box allows it), so a leg leaning on a rock
is mostly a departure from plan. Whether leaning and slides cause the falls is measured by
experiments/precursors.toml, in worlds without them.

Run: python experiments/falls.py   (about 5 min on 2 cores; writes
experiments/reports/falls/report.md)
"""

from __future__ import annotations

import collections

import numpy as np
from dev_walks import over_boards, setting, walk, write_report

ONSET_DEG = 10.0
WINDOW_S = 1.0
LEANING = 0.25  # a second counts as leaning if a shin touched for at least this share of it
SLID_M = 0.015
LEG_NAMES = ("FL", "FR", "BL", "BR")


def one_board(args: tuple[float, int]) -> dict:
    """One run: outcome, and its one-second windows (a fall's: the second before its onset,
    then the earlier ones) as (shin contacts (n, 4), whether a foot slid)."""
    from roughdog.experiments.metrics import fall_onset_index, feet_slid_between, tilt_deg

    _, run = walk(*args)
    ro = run.rollout
    n = round(WINDOW_S / float(np.median(np.diff(ro.t_s))))
    onset = None if run.result.success else fall_onset_index(tilt_deg(ro.rpy), ONSET_DEG)
    end = len(ro.t_s) if onset is None else onset
    ends = range(end, n - 1, -n)  # last second first
    seconds = [
        (
            ro.shin_contact[i - n : i],
            bool(feet_slid_between(ro.t_s, ro.contact, ro.p_W_feet, i - n, i, SLID_M)),
        )
        for i in ends
    ]
    return {
        "success": run.result.success,
        "reason": ro.fall_reason or ("timeout" if not run.result.success else ""),
        "onset_to_end_s": None if onset is None else float(ro.t_s[-1] - ro.t_s[onset]),
        "seconds": seconds,
    }


def leaning(window: np.ndarray) -> bool:
    return bool(window.any(axis=1).mean() >= LEANING)


def share(k: int, n: int) -> str:
    return f"{k} of {n} ({100 * k / n:.0f} %)" if n else "-"


def main() -> None:
    runs = over_boards(one_board)
    falls = [r for r in runs if r["onset_to_end_s"] is not None and r["seconds"]]
    crossed = [sec for r in runs if r["success"] for sec in r["seconds"]]
    last = [r["seconds"][0] for r in falls]
    earlier = [sec for r in falls for sec in r["seconds"][1:]]
    reasons = collections.Counter(r["reason"] for r in runs if not r["success"])
    legs = collections.Counter(
        LEG_NAMES[k]
        for w, _ in last
        if leaning(w)
        for k in np.flatnonzero(w.mean(axis=0) >= LEANING)
    )
    both = collections.Counter((leaning(w), slid) for w, slid in last)
    to_end = np.array([r["onset_to_end_s"] for r in falls])
    rows = [
        ("the second before a fall's onset", last),
        ("the falls' earlier seconds", earlier),
        ("every second of the runs that crossed", crossed),
    ]
    text = [
        "# How falls begin",
        "",
        f"Regenerate with `python experiments/falls.py`. {setting()} A fall's onset is where "
        f"the trunk's tilt last rose past {ONSET_DEG:g} degrees; a second is *leaning* if a "
        f"shin touched the terrain for at least {100 * LEANING:g} % of it, and a foot *slid* "
        f"in it if a standing foot first sank more than {100 * SLID_M:g} cm below where it came "
        "down.",
        "",
        f"{len(runs)} runs, {sum(r['success'] for r in runs)} crossed. Not crossed: "
        + ", ".join(f"{reason} {k}" for reason, k in reasons.most_common())
        + ".",
        "",
        f"From onset to the end of the run: median {np.median(to_end):.2f} s "
        f"(quartiles {np.percentile(to_end, 25):.2f}-{np.percentile(to_end, 75):.2f} s) "
        f"over {len(falls)} falls with an onset.",
        "",
        "| seconds | leaning | share of time a shin touched | a foot slid |",
        "|---|---|---|---|",
        *(
            f"| {name} | {share(sum(leaning(w) for w, _ in ws), len(ws))} | "
            f"{100 * float(np.mean([w.any(axis=1).mean() for w, _ in ws])):.1f} % | "
            f"{share(sum(s for _, s in ws), len(ws))} |"
            if ws
            else f"| {name} | - | - | - |"
            for name, ws in rows
        ),
        "",
        "Leaning shins in the second before an onset: "
        + (", ".join(f"{leg} {k}" for leg, k in sorted(legs.items())) or "none")
        + ".",
        "",
        f"The second before an onset, of {len(last)} falls: leaning and a slide "
        f"{both[True, True]}, leaning alone {both[True, False]}, a slide alone "
        f"{both[False, True]}, neither {both[False, False]}.",
        "",
    ]
    write_report("falls", text)


if __name__ == "__main__":
    main()
