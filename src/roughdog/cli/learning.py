"""`roughdog learn-costs` and `roughdog teach`: costs learned from demonstrations, and the
page that takes them."""

from __future__ import annotations

import os
from pathlib import Path

from roughdog import RoughdogError
from roughdog.cli.common import add_course_args, course_of, integer_type, number_type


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
    spec, _ = course_of(args)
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


def cmd_learn_gait(args) -> int:
    from roughdog.control.gait import GaitRules
    from roughdog.experiments.gait_data import learn
    from roughdog.files import check_output
    from roughdog.terrain.generators import TERRAIN_CLASSES, UNCLASSED

    out = check_output(args.out, what="-o", suffixes=(".json",))
    classes = [c for c in TERRAIN_CLASSES if c not in UNCLASSED]
    heights = [h / 100.0 for h in args.heights_cm]
    fit, on_a, on_b = learn(
        classes,
        heights,
        args.boards,
        workers=args.workers,
        max_risk=GaitRules.max_trot_risk if args.max_risk is None else args.max_risk,
    )
    print(
        f"fitted on {on_a.n} patches ({on_a.failed} failed) in {fit.iterations} Newton "
        f"step(s){'' if fit.converged else ' (not converged)'}"
    )
    for name, ev in (("family A (fitted)", on_a), ("family B (unseen)", on_b)):
        print(
            f"  {name}: {ev.n} patches, {ev.failed} failed; called right "
            f"{100 * ev.accuracy:.1f} %, trots over {100 * ev.trot_share:.1f} %, "
            f"{ev.failed_trotted} failed ones trotted"
        )
    fit.model.save(out)
    print(f"wrote {out}")
    return 0


def cmd_learn_jump(args) -> int:
    from roughdog.experiments.jump_learning import curve_markdown, learn_jump, policy_json
    from roughdog.experiments.paper import PGSD_PAPER
    from roughdog.experiments.plots import plot_learning_curve
    from roughdog.files import check_output, write_text_atomic

    out = check_output(args.out, what="-o", suffixes=(".json",))
    report = (
        None if args.report is None else check_output(args.report, what="--report", directory=True)
    )

    def progress(k, episode, theta):
        if args.verbose:
            print(f"  trial {k + 1}: {'landed' if episode.success else 'failed'}")

    run = learn_jump(
        trials=args.trials,
        alpha=args.alpha,
        seed=args.seed,
        eval_trials=args.eval,
        on_trial=progress,
    )
    curve = run.curve
    first, conv = curve.failures_before_first_success, curve.failures_until_converged()
    print(
        f"{args.trials} trials: first success after {first if first is not None else '-'} "
        f"failures, converged after {conv if conv is not None else '-'}; learned policy "
        f"{sum(t.success for t in run.evaluation)} of {len(run.evaluation)} on fresh starts"
    )
    command = (
        f"roughdog learn-jump -o {out} --trials {args.trials} --alpha {args.alpha:g} "
        f"--seed {args.seed} --eval {args.eval}"
    )
    out.parent.mkdir(parents=True, exist_ok=True)
    write_text_atomic(out, policy_json(run, command))
    print(f"wrote {out}")
    if report is not None:
        report.mkdir(parents=True, exist_ok=True)
        write_text_atomic(report / "curve.md", curve_markdown(run, PGSD_PAPER))
        plot_learning_curve(
            [t.shift_m for t in run.trials],
            [t.outcome for t in run.trials],
            report / "curve.png",
            title=f"PGSD, front-leg jump (alpha {args.alpha:g}, seed {args.seed})",
        )
        print(f"wrote {report / 'curve.md'} and {report / 'curve.png'}")
    return 0


def add_parsers(sub) -> None:
    """The `learn-costs`, `learn-gait`, `learn-jump` and `teach` subcommands."""
    learn = sub.add_parser("learn-costs", help="learn footstep and route cost weights (HAL)")
    learn.add_argument("demos", help="DEMOS.json: route and footstep advice")
    learn.add_argument("-o", "--out", required=True, help="weights file to write (JSON)")
    learn.add_argument(
        "--only",
        choices=("footstep", "route"),
        help="use one kind of advice only (the Table 6 ablations)",
    )
    learn.set_defaults(func=cmd_learn_costs)

    gait = sub.add_parser(
        "learn-gait",
        help="learn where the trot fails from trot runs (the selector for unclassed ground)",
    )
    gait.add_argument("-o", "--out", required=True, help="model file to write (JSON)")
    gait.add_argument(
        "--boards", type=integer_type(1, 100), default=3, help="boards per class and height"
    )
    gait.add_argument(
        "--heights-cm",
        type=number_type(0.5, 30.0),
        nargs="+",
        default=[1.5, 2.5, 4.0, 7.8, 10.8],
        help="board heights to run (cm)",
    )
    gait.add_argument(
        "--max-risk",
        type=number_type(0.0, 1.0),
        default=None,
        help="report how the model calls the patches, trotting where its risk is at most this "
        "(default: the selector's max_trot_risk)",
    )
    gait.add_argument(
        "--workers",
        type=integer_type(1, 256),
        default=max(1, os.cpu_count() or 2),
        help="parallel worker processes",
    )
    gait.set_defaults(func=cmd_learn_gait)

    jump = sub.add_parser(
        "learn-jump", help="learn the front-leg jump's shift back by PGSD (simulated trials)"
    )
    jump.add_argument("-o", "--out", required=True, help="policy file to write (JSON)")
    jump.add_argument("--trials", type=integer_type(1, 10000), default=60, help="learning trials")
    jump.add_argument(
        "--alpha", type=number_type(0.0, 1.0, lo_open=True), default=0.005, help="learning rate"
    )
    jump.add_argument("--seed", type=integer_type(0, 2**31 - 1), default=0, help="random seed")
    jump.add_argument(
        "--eval", type=integer_type(0, 10000), default=20, help="fresh starts to test it on"
    )
    jump.add_argument("--report", help="folder for the learning curve (curve.md, curve.png)")
    jump.add_argument("-v", "--verbose", action="store_true", help="print every trial")
    jump.set_defaults(func=cmd_learn_jump)

    teach = sub.add_parser("teach", help="a local web page to demonstrate routes and footsteps")
    add_course_args(teach, optional=True)
    teach.add_argument(
        "-o",
        "--out",
        required=True,
        help="DEMOS.json to write (advice is added to it if it exists)",
    )
    teach.add_argument("--costs", help="start from these weights (JSON) instead of the defaults")
    teach.add_argument(
        "--port", type=integer_type(0, 65535), default=0, help="local port (default: a free one)"
    )
    teach.add_argument("--no-browser", action="store_true", help="do not open a browser")
    teach.set_defaults(func=cmd_teach)
