"""`roughdog stand` and `roughdog cross`: one run of a behaviour, measured."""

from __future__ import annotations

import sys

from roughdog import RoughdogError
from roughdog.cli.common import (
    MAX_TIME_LIMIT_S,
    add_course_args,
    check_outputs,
    course_of,
    number_type,
    write_atomic,
)
from roughdog.conventions import GAIT_CHOICES

WALK_ELEMENTS = ("recovery", "stabilization", "foot_feedback")


def finish_trial(args, result, rollout, course) -> int:
    from roughdog.sim.video import RenderUnavailable, render_rollout

    if result.error:
        raise RoughdogError(f"the simulation blew up ({result.error}); that is not a result")
    if result.success:
        state = "done" if args.cmd == "stand" else "crossed"
    elif result.stopped_for:
        state = f"stopped ({result.stopped_for})"
    else:
        state = "fell" if result.fell else "timeout"
    gaits = result.time_by_gait_s
    split = ", ".join(f"{g} {t:.1f} s" for g, t in gaits.items() if t > 0) if gaits else ""
    print(
        f"{state}: {result.time_s:.1f} s, {result.speed_cm_s:.2f} cm/s, "
        f"{result.recoveries} recoveries, realtime x{result.realtime_factor:.1f}"
        + (f" ({split})" if split else "")
        + (f" ({rollout.fall_reason})" if rollout.fall_reason else "")
    )
    if args.json:
        write_atomic(args.json, result.to_json() + "\n")
    if args.video:
        try:
            n = render_rollout(course, rollout.qpos, args.video)
            print(f"wrote {args.video} ({n} frames)")
        except RenderUnavailable as exc:
            print(f"no video: {exc}", file=sys.stderr)
    return 0 if result.success else 1


def cmd_stand(args) -> int:
    from roughdog.experiments.trial import TrialConfig, run_trial

    check_outputs(args, "json", "video")
    spec, course = course_of(args)
    config = TrialConfig(name="stand", behaviour="stand", profile=args.profile)
    config.validate()
    run = run_trial(course, seed=args.seed, config=config, terrain_label=spec.label)
    result, rollout = run.result, run.rollout
    return finish_trial(args, result, rollout, course)


def cmd_cross(args) -> int:
    from roughdog.experiments.plots import plot_crossing
    from roughdog.experiments.trial import TrialConfig, run_trial

    check_outputs(args, "json", "video", "plot")
    options = {"route": args.route}
    walk_options = {"motion_planner": args.motion_planner}
    for name in filter(None, (w.strip() for w in (args.without or "").split(","))):
        if name not in WALK_ELEMENTS:
            raise RoughdogError(
                f"--without {name!r}: known elements are {', '.join(WALK_ELEMENTS)}"
            )
        walk_options[name] = False
    if args.gait == "trot":
        if args.without or args.motion_planner != "cso":
            raise RoughdogError(
                "--without and --motion-planner are the walk's options: not with --gait trot"
            )
    else:
        options.update(walk_options)
    if args.costs:
        options["costs"] = args.costs
    spec, course = course_of(args)
    config = TrialConfig(
        name=args.gait,
        behaviour=args.gait,
        profile=args.profile,
        time_limit_s=args.time_limit,
        options=tuple(sorted(options.items())),
    )
    config.validate()
    run = run_trial(course, seed=args.seed, config=config, terrain_label=spec.label)
    if args.plot:
        plot_crossing(course, run.rollout, run.telemetry, args.plot)
        print(f"wrote {args.plot}")
    return finish_trial(args, run.result, run.rollout, course)


def add_parsers(sub) -> None:
    """The `stand` and `cross` subcommands."""
    stand = sub.add_parser("stand", help="hold the home pose, shift the COG, lift each foot")
    add_course_args(stand, optional=True)
    stand.add_argument("--profile", default="ideal", help="disturbance profile: ideal or hw")
    stand.add_argument("--video", help="write an MP4 of the run")
    stand.add_argument("--json", help="write the TrialResult as JSON")
    stand.set_defaults(func=cmd_stand)

    cross = sub.add_parser("cross", help="cross a course: walk, trot, or each where it fits")
    add_course_args(cross, optional=True)
    cross.add_argument(
        "--gait",
        default="auto",
        choices=GAIT_CHOICES,
        help="auto: the gait selector trots where the ground allows and walks elsewhere; "
        "walk: the static walk throughout; trot: the trot throughout",
    )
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
        type=number_type(0.01, MAX_TIME_LIMIT_S),
        default=120.0,
        help="seconds of simulated time",
    )
    cross.add_argument("--video", help="write an MP4 of the run")
    cross.add_argument("--json", help="write the TrialResult as JSON")
    cross.add_argument("--plot", help="write a PNG: height map, footsteps, body path")
    cross.set_defaults(func=cmd_cross)
