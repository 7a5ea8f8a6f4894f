"""`roughdog`: a thin command line over the library.

Exit codes: 0 ok (crossed / behaviour finished), 1 behaviour failed, 2 bad input.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
from pathlib import Path

from roughdog import RoughdogError

DEFAULT_COURSE = ("rocks", 6.4)
WALK_ELEMENTS = ("recovery", "stabilization", "foot_feedback")
MAX_HEIGHT_CM = 30.0  # taller than the robot: no generated board is meant to be higher
MAX_TIME_LIMIT_S = 3600.0
MAX_SEED = 2**32 - 1


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, exit 2
        sys.stderr.write(f"{self.prog}: error: {message}\n")
        sys.exit(2)


def _number(lo: float, hi: float, *, lo_open: bool = False):
    """An argparse type: a finite number in [lo, hi] ((lo, hi] with lo_open)."""

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
        if not math.isfinite(value) or value > hi or value < lo or (lo_open and value == lo):
            span = f"{'(' if lo_open else '['}{lo:g}, {hi:g}]"
            raise argparse.ArgumentTypeError(f"{text!r} is outside {span}")
        return value

    return parse


def _integer(lo: int, hi: int):
    """An argparse type: an integer in [lo, hi]."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
        if not lo <= value <= hi:
            raise argparse.ArgumentTypeError(f"{value} is outside [{lo}, {hi}]")
        return value

    return parse


def _check_outputs(args, *names: str) -> None:
    """Refuse unwritable output paths before any work (see `files.check_output`)."""
    from roughdog.files import check_output

    kinds = {"json": ((".json",), False), "video": ((".mp4",), False), "plot": ((".png",), False)}
    for name in names:
        value = getattr(args, name, None)
        if value:
            suffixes, directory = kinds[name]
            check_output(value, what=f"--{name}", suffixes=suffixes, directory=directory)


def _write_atomic(path: str | Path, text: str) -> None:
    from roughdog.files import write_text_atomic

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    write_text_atomic(path, text)


def _course_args(p: argparse.ArgumentParser, *, optional: bool) -> None:
    nargs = "?" if optional else None
    p.add_argument(
        "terrain",
        nargs=nargs,
        default=DEFAULT_COURSE[0] if optional else None,
        help="a terrain class (see `roughdog terrain list`) or a .npz course file",
    )
    p.add_argument(
        "--height-cm",
        type=_number(0.0, MAX_HEIGHT_CM, lo_open=True),
        default=DEFAULT_COURSE[1],
        help="max obstacle height of a generated course (cm)",
    )
    p.add_argument(
        "--seed", type=_integer(0, MAX_SEED), default=0, help="board seed (generated) / trial seed"
    )
    p.add_argument(
        "--family",
        default="A",
        choices=("A", "B"),
        help="board family: A for development, B for evaluation",
    )
    p.add_argument(
        "--shape",
        default=None,
        help="the generator of a class's ground shape (see `roughdog terrain list`); "
        "default the class's first",
    )


def _course(args):
    from roughdog.terrain.courses import CourseSpec, load_course

    if not args.terrain.endswith(".npz") and os.path.exists(args.terrain):
        raise RoughdogError(f"{args.terrain}: course files must end in .npz")
    if args.shape is not None and args.terrain.endswith(".npz"):
        raise RoughdogError("--shape: a course file has no generator to choose")
    spec = CourseSpec(args.terrain, args.height_cm, args.seed, args.family, args.shape)
    return spec, load_course(spec)


# ----- terrain -----
def cmd_terrain_list(args) -> int:
    from roughdog.terrain.generators import describe_shapes

    for terrain_class, shapes in describe_shapes().items():
        print(terrain_class)
        for k, (shape, summary) in enumerate(shapes.items()):
            print(f"  {shape:<10s} {summary}{'  (default)' if k == 0 and len(shapes) > 1 else ''}")
    return 0


def cmd_terrain_make(args) -> int:
    from roughdog.files import check_output
    from roughdog.terrain import save_npz

    check_output(args.output, what="-o", suffixes=(".npz",))
    _, course = _course(args)
    Path(args.output).parent.mkdir(parents=True, exist_ok=True)
    save_npz(course, args.output)
    print(
        f"wrote {args.output}: {course.name}, {course.nx}x{course.ny} cells at "
        f"{100 * course.resolution:g} cm, max obstacle {100 * course.max_height_m:.1f} cm"
    )
    return 0


def cmd_terrain_show(args) -> int:
    from roughdog.experiments.plots import plot_course
    from roughdog.files import check_output

    check_output(args.output, what="-o", suffixes=(".png",))
    _, course = _course(args)
    plot_course(course, args.output)
    print(f"wrote {args.output}")
    return 0


# ----- behaviours -----
def _finish_trial(args, result, rollout, course) -> int:
    from roughdog.sim.video import RenderUnavailable, render_rollout

    if result.error:
        raise RoughdogError(f"the simulation blew up ({result.error}); that is not a result")
    if result.success:
        state = "done" if args.cmd == "stand" else "crossed"
    elif result.stopped_for:
        state = f"stopped ({result.stopped_for})"
    else:
        state = "fell" if result.fell else "timeout"
    print(
        f"{state}: {result.time_s:.1f} s, {result.speed_cm_s:.2f} cm/s, "
        f"{result.recoveries} recoveries, realtime x{result.realtime_factor:.1f}"
        + (f" ({rollout.fall_reason})" if rollout.fall_reason else "")
    )
    if args.json:
        _write_atomic(args.json, result.to_json() + "\n")
    if args.video:
        try:
            n = render_rollout(course, rollout.qpos, args.video)
            print(f"wrote {args.video} ({n} frames)")
        except RenderUnavailable as exc:
            print(f"no video: {exc}", file=sys.stderr)
    return 0 if result.success else 1


def cmd_stand(args) -> int:
    from roughdog.experiments.trial import TrialConfig, run_trial

    _check_outputs(args, "json", "video")
    spec, course = _course(args)
    config = TrialConfig(name="stand", behaviour="stand", profile=args.profile)
    config.validate()
    run = run_trial(course, seed=args.seed, config=config, terrain_label=spec.label)
    result, rollout = run.result, run.rollout
    return _finish_trial(args, result, rollout, course)


def cmd_cross(args) -> int:
    from roughdog.experiments.plots import plot_crossing
    from roughdog.experiments.trial import TrialConfig, run_trial

    _check_outputs(args, "json", "video", "plot")
    spec, course = _course(args)
    options = {"motion_planner": args.motion_planner, "route": args.route}
    for name in filter(None, (w.strip() for w in (args.without or "").split(","))):
        if name not in WALK_ELEMENTS:
            raise RoughdogError(
                f"--without {name!r}: known elements are {', '.join(WALK_ELEMENTS)}"
            )
        options[name] = False
    if args.costs:
        options["costs"] = args.costs
    config = TrialConfig(
        name="walk",
        behaviour="walk",
        profile=args.profile,
        time_limit_s=args.time_limit,
        options=tuple(sorted(options.items())),
    )
    config.validate()
    run = run_trial(course, seed=args.seed, config=config, terrain_label=spec.label)
    if args.plot:
        plot_crossing(course, run.rollout, run.telemetry, args.plot)
        print(f"wrote {args.plot}")
    return _finish_trial(args, run.result, run.rollout, course)


# ----- learning -----
def cmd_learn_costs(args) -> int:
    import dataclasses

    from roughdog.control.walk.config import WalkConfig
    from roughdog.files import check_output
    from roughdog.learning.demos import load_demonstrations
    from roughdog.learning.hal import learn_costs
    from roughdog.planning.footstep_cost import save_weights

    check_output(args.out, what="-o", suffixes=(".json",))
    demos = load_demonstrations(args.demos)
    if args.only == "footstep":
        demos = dataclasses.replace(demos, route_advice=())
    elif args.only == "route":
        demos = dataclasses.replace(demos, footstep_advice=())
    result = learn_costs(demos, footsteps=WalkConfig().footstep_config())
    if not result.ok:
        raise RoughdogError(f"the HAL problem was not solved (status {result.status})")
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    save_weights(result.weights, out)
    n_steps, n_routes = len(demos.footstep_advice), len(demos.route_advice)
    print(
        f"learned from {n_steps} footstep and {n_routes} route advice: {result.status}, "
        f"{result.rounds} round(s) of constraint generation"
        f"{'' if result.converged else ' (not converged)'}"
    )
    print(
        f"  constraints: {sum(result.footstep_constraints)} footstep, "
        f"{sum(result.route_constraints)} route paths; slack > 0 on "
        f"{int((result.footstep_slack > 1e-6).sum())}/{n_steps} footstep and "
        f"{int((result.route_slack > 1e-6).sum())}/{n_routes} route advice"
    )
    print(f"wrote {out}")
    return 0


def cmd_teach(args) -> int:
    from roughdog.control.walk.config import WalkConfig
    from roughdog.files import check_output
    from roughdog.planning.footstep_cost import CostWeights, load_weights
    from roughdog.teach.server import serve
    from roughdog.teach.session import TeachSession

    check_output(args.out, what="-o", suffixes=(".json",))
    spec, _ = _course(args)
    weights = load_weights(args.costs) if args.costs else CostWeights()
    session = TeachSession(spec, args.out, weights, footsteps=WalkConfig().footstep_config())
    server = serve(session, port=args.port)
    url = f"http://127.0.0.1:{server.server_address[1]}/"
    print(
        f"teaching page for {spec.label} at {url} (advice saved to {args.out}; Ctrl-C stops)",
        flush=True,
    )
    if not args.no_browser:
        import webbrowser

        webbrowser.open(url)
    try:
        server.serve_forever()
    except KeyboardInterrupt:
        pass
    finally:
        server.server_close()
    return 0


# ----- campaigns -----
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
    _write_atomic(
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


# ----- demo -----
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
        _write_atomic(out / f"{name}.json", r.to_json() + "\n")
        results.append(r)
        if behaviour == "walk":
            plot_crossing(course, run.rollout, run.telemetry, out / "walk.png")
            print(f"wrote {out / 'walk.png'}")
        try:
            n = render_rollout(course, run.rollout.qpos, out / f"{name}.mp4")
            print(f"wrote {out / f'{name}.mp4'} ({n} frames)")
        except RenderUnavailable as exc:
            print(f"no video: {exc}", file=sys.stderr)
    _write_atomic(
        out / "report.md",
        "# roughdog demo\n\n`stand` and the static walk on the "
        f"default course `{spec.label}`, `hw` profile, seed 0.\n\n"
        + markdown_table(summarize(results))
        + "\n",
    )
    print(f"wrote {out / 'report.md'}")
    return 0 if all(r.success for r in results) else 1


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="roughdog", description="LittleDog rough-terrain locomotion on MuJoCo.")
    sub = parser.add_subparsers(dest="cmd", required=True, parser_class=_Parser)

    terrain = sub.add_parser("terrain", help="list, make and show terrain courses")
    tsub = terrain.add_subparsers(dest="terrain_cmd", required=True, parser_class=_Parser)
    tsub.add_parser("list", help="the terrain classes and their generators of shape").set_defaults(
        func=cmd_terrain_list
    )
    make = tsub.add_parser("make", help="generate a course and save it as .npz")
    _course_args(make, optional=False)
    make.add_argument("-o", "--output", required=True, help="FILE.npz")
    make.set_defaults(func=cmd_terrain_make)
    show = tsub.add_parser("show", help="draw a course (class or .npz) to a PNG")
    _course_args(show, optional=False)
    show.add_argument("-o", "--output", required=True, help="FILE.png")
    show.set_defaults(func=cmd_terrain_show)

    stand = sub.add_parser("stand", help="hold the home pose, shift the COG, lift each foot")
    _course_args(stand, optional=True)
    stand.add_argument("--profile", default="ideal", help="disturbance profile: ideal or hw")
    stand.add_argument("--video", help="write an MP4 of the run")
    stand.add_argument("--json", help="write the TrialResult as JSON")
    stand.set_defaults(func=cmd_stand)

    cross = sub.add_parser("cross", help="walk across a course with the static walk")
    _course_args(cross, optional=True)
    cross.add_argument("--profile", default="ideal", help="disturbance profile: ideal or hw")
    cross.add_argument(
        "--motion-planner",
        default="cso",
        choices=("cso", "box"),
        help="cubic spline optimisation (cso) or the older box steps",
    )
    cross.add_argument(
        "--route",
        default="value",
        choices=("value", "straight"),
        help="the value-iteration route over the body cost map, or the straight line to the goal",
    )
    cross.add_argument(
        "--without",
        default="",
        help="comma-separated elements to switch off: " + ",".join(WALK_ELEMENTS),
    )
    cross.add_argument("--costs", help="footstep cost weights (JSON) instead of the defaults")
    cross.add_argument(
        "--time-limit",
        type=_number(0.01, MAX_TIME_LIMIT_S),
        default=120.0,
        help="seconds of simulated time",
    )
    cross.add_argument("--video", help="write an MP4 of the run")
    cross.add_argument("--json", help="write the TrialResult as JSON")
    cross.add_argument("--plot", help="write a PNG: height map, footsteps, body path")
    cross.set_defaults(func=cmd_cross)

    learn = sub.add_parser("learn-costs", help="learn footstep and route cost weights (HAL)")
    learn.add_argument("demos", help="DEMOS.json: route and footstep advice")
    learn.add_argument("-o", "--out", required=True, help="weights file to write (JSON)")
    learn.add_argument(
        "--only",
        choices=("footstep", "route"),
        help="use one kind of advice only (the Table 6 ablations)",
    )
    learn.set_defaults(func=cmd_learn_costs)

    teach = sub.add_parser("teach", help="a local web page to demonstrate routes and footsteps")
    _course_args(teach, optional=True)
    teach.add_argument(
        "-o",
        "--out",
        required=True,
        help="DEMOS.json to write (advice is added to it if it exists)",
    )
    teach.add_argument("--costs", help="start from these weights (JSON) instead of the defaults")
    teach.add_argument(
        "--port", type=_integer(0, 65535), default=0, help="local port (default: a free one)"
    )
    teach.add_argument("--no-browser", action="store_true", help="do not open a browser")
    teach.set_defaults(func=cmd_teach)

    camp = sub.add_parser("campaign", help="run a TOML campaign of trials, resumably")
    camp.add_argument("spec", help="SPEC.toml")
    camp.add_argument(
        "--workers",
        type=_integer(1, 256),
        default=max(1, (os.cpu_count() or 2)),
        help="parallel worker processes",
    )
    camp.add_argument("--out", help="output folder (default out/campaigns/NAME)")
    camp.add_argument("--quiet", action="store_true", help="no progress bar")
    camp.set_defaults(func=cmd_campaign)

    demo = sub.add_parser("demo", help="the main job on the default course, into out/demo/")
    demo.add_argument("--out", default="out/demo", help="output folder")
    demo.set_defaults(func=cmd_demo)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except RoughdogError as exc:
        print(f"roughdog: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("roughdog: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # the reader (`| head`, say) has gone: nothing left to say
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0


if __name__ == "__main__":
    sys.exit(main())
