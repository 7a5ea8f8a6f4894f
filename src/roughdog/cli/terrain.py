"""`roughdog terrain list | make | show`: the terrain classes, a course to a file or a picture."""

from __future__ import annotations

from pathlib import Path

from roughdog.cli.common import OneLineParser, add_course_args, course_of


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
    _, course = course_of(args)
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
    _, course = course_of(args)
    plot_course(course, args.output)
    print(f"wrote {args.output}")
    return 0


def add_parsers(sub) -> None:
    """The `terrain` subcommands."""
    terrain = sub.add_parser("terrain", help="list, make and show terrain courses")
    tsub = terrain.add_subparsers(dest="terrain_cmd", required=True, parser_class=OneLineParser)
    tsub.add_parser("list", help="the terrain classes and their generators of shape").set_defaults(
        func=cmd_terrain_list
    )
    make = tsub.add_parser("make", help="generate a course and save it as .npz")
    add_course_args(make, optional=False)
    make.add_argument("-o", "--output", required=True, help="FILE.npz")
    make.set_defaults(func=cmd_terrain_make)
    show = tsub.add_parser("show", help="draw a course (class or .npz) to a PNG")
    add_course_args(show, optional=False)
    show.add_argument("-o", "--output", required=True, help="FILE.png")
    show.set_defaults(func=cmd_terrain_show)
