"""What every subcommand shares: argument types, the course arguments, output checks."""

from __future__ import annotations

import argparse
import math
import os
import sys
from pathlib import Path

from roughdog import RoughdogError

DEFAULT_COURSE = ("rocks", 6.4)
MAX_HEIGHT_CM = 30.0  # taller than the robot: no generated board is meant to be higher
MAX_TIME_LIMIT_S = 3600.0
MAX_SEED = 2**32 - 1


class OneLineParser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, exit 2
        sys.stderr.write(f"{self.prog}: error: {message}\n")
        sys.exit(2)


def number_type(lo: float, hi: float, *, lo_open: bool = False):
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


def integer_type(lo: int, hi: int):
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


def check_outputs(args, *names: str) -> None:
    """Refuse unwritable output paths before any work (see `files.check_output`)."""
    from roughdog.files import check_output

    kinds = {"json": ((".json",), False), "video": ((".mp4",), False), "plot": ((".png",), False)}
    for name in names:
        value = getattr(args, name, None)
        if value:
            suffixes, directory = kinds[name]
            check_output(value, what=f"--{name}", suffixes=suffixes, directory=directory)


def write_atomic(path: str | Path, text: str) -> None:
    from roughdog.files import write_text_atomic

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    write_text_atomic(path, text)


def add_course_args(p: argparse.ArgumentParser, *, optional: bool) -> None:
    nargs = "?" if optional else None
    p.add_argument(
        "terrain",
        nargs=nargs,
        default=DEFAULT_COURSE[0] if optional else None,
        help="a terrain class (see `roughdog terrain list`) or a .npz course file",
    )
    p.add_argument(
        "--height-cm",
        type=number_type(0.0, MAX_HEIGHT_CM, lo_open=True),
        default=DEFAULT_COURSE[1],
        help="max obstacle height of a generated course (cm)",
    )
    p.add_argument(
        "--seed",
        type=integer_type(0, MAX_SEED),
        default=0,
        help="board seed (generated) / trial seed",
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
    p.add_argument(
        "--no-class",
        dest="classed",
        action="store_false",
        help="load the course with no terrain class (as a file without one): the gait "
        "selector then judges it by its ground alone",
    )


def course_of(args):
    from roughdog.terrain.courses import CourseSpec, load_course

    if not args.terrain.endswith(".npz") and os.path.exists(args.terrain):
        raise RoughdogError(f"{args.terrain}: course files must end in .npz")
    if args.shape is not None and args.terrain.endswith(".npz"):
        raise RoughdogError("--shape: a course file has no generator to choose")
    spec = CourseSpec(
        args.terrain, args.height_cm, args.seed, args.family, args.shape, args.classed
    )
    return spec, load_course(spec)
