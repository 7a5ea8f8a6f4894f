"""`roughdog campaign` and `roughdog demo`: many trials from a spec, and the main job on the
default course."""

from __future__ import annotations

import os
import sys
from pathlib import Path

from roughdog import RoughdogError
from roughdog.cli.common import DEFAULT_COURSE, integer_type, write_atomic


def cmd_campaign(args) -> int:
    from roughdog.experiments.campaign import load_spec, run_campaign, trial_key
    from roughdog.experiments.report import campaign_report, summarize, text_table
    from roughdog.files import check_output
    from roughdog.terrain.courses import pool_labels

    spec = load_spec(args.spec)
    out = check_output(
        args.out or Path("out") / "campaigns" / spec.name, what="--out", directory=True
    )
    results = run_campaign(spec, out, workers=args.workers, progress=not args.quiet)
    rank = {trial_key(c.label, s, k.name): i for i, (c, s, k) in enumerate(spec.trials())}
    mine = sorted(
        (r for r in results if trial_key(r.terrain, r.seed, r.config) in rank),
        key=lambda r: rank[trial_key(r.terrain, r.seed, r.config)],
    )
    pool = pool_labels(spec.courses)
    order: dict = {}
    for c in spec.courses:
        for k in spec.configs:
            order.setdefault((pool[c.label], k.name), len(order))
    rows = sorted(summarize(mine, pool), key=lambda row: order[(row.terrain, row.config)])
    print(text_table(rows))
    write_atomic(
        out / "report.md",
        campaign_report(
            spec.name,
            rows,
            command=f"roughdog campaign {args.spec} --out {out}",
            results=mine,
            pool=pool,
            analyses=spec.analyses,
        ),
    )
    print(f"wrote {out / 'report.md'}")
    return 0


def cmd_demo(args) -> int:
    from roughdog.experiments.plots import plot_course, plot_crossing
    from roughdog.experiments.report import markdown_table, summarize
    from roughdog.experiments.trial import TrialConfig, run_trial
    from roughdog.files import check_output
    from roughdog.sim.video import RenderUnavailable, render_rollout
    from roughdog.terrain.courses import CourseSpec, load_course

    out = check_output(args.out, what="--out", directory=True)
    spec = CourseSpec(*DEFAULT_COURSE)
    course = load_course(spec)
    plot_course(course, out / "course.png")
    print(f"wrote {out / 'course.png'}")
    results = []
    for name, behaviour in (("stand", "stand"), ("walk", "walk")):
        run = run_trial(
            course, seed=0, config=TrialConfig(name, behaviour, "hw"), terrain_label=spec.label
        )
        r = run.result
        if r.error:
            raise RoughdogError(f"the simulation blew up ({r.error}); that is not a result")
        state = "ok" if r.success else ("fell" if r.fell else "timed out")
        print(
            f"{name} on {spec.label} (hw profile): {state} in {r.time_s:.1f} s, "
            f"{r.speed_cm_s:.2f} cm/s, {r.recoveries} recoveries, "
            f"realtime x{r.realtime_factor:.1f}"
        )
        write_atomic(out / f"{name}.json", r.to_json() + "\n")
        results.append(r)
        if behaviour == "walk":
            plot_crossing(course, run.rollout, run.telemetry, out / "walk.png")
            print(f"wrote {out / 'walk.png'}")
        try:
            n = render_rollout(course, run.rollout.qpos, out / f"{name}.mp4")
            print(f"wrote {out / f'{name}.mp4'} ({n} frames)")
        except RenderUnavailable as exc:
            print(f"no video: {exc}", file=sys.stderr)
    write_atomic(
        out / "report.md",
        "# roughdog demo\n\n`stand` and the static walk on the "
        f"default course `{spec.label}`, `hw` profile, seed 0.\n\n"
        + markdown_table(summarize(results))
        + "\n",
    )
    print(f"wrote {out / 'report.md'}")
    return 0 if all(r.success for r in results) else 1


def add_parsers(sub) -> None:
    """The `campaign` and `demo` subcommands."""
    camp = sub.add_parser("campaign", help="run a TOML campaign of trials, resumably")
    camp.add_argument("spec", help="SPEC.toml")
    camp.add_argument(
        "--workers",
        type=integer_type(1, 256),
        default=max(1, (os.cpu_count() or 2)),
        help="parallel worker processes",
    )
    camp.add_argument("--out", help="output folder (default out/campaigns/NAME)")
    camp.add_argument("--quiet", action="store_true", help="no progress bar")
    camp.set_defaults(func=cmd_campaign)

    demo = sub.add_parser("demo", help="the main job on the default course, into out/demo/")
    demo.add_argument("--out", default="out/demo", help="output folder")
    demo.set_defaults(func=cmd_demo)
