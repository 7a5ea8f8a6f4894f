"""`roughdog`: a thin command line over the library, one module per group of subcommands.

Exit codes: 0 ok (crossed / behaviour finished), 1 behaviour failed, 2 bad input.
"""

from __future__ import annotations

import argparse
import os
import sys

from roughdog import RoughdogError
from roughdog.cli import behaviours, campaigns, learning, terrain
from roughdog.cli.common import MAX_TIME_LIMIT_S, OneLineParser


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(
        prog="roughdog", description="LittleDog rough-terrain locomotion on MuJoCo."
    )
    sub = parser.add_subparsers(dest="cmd", required=True, parser_class=OneLineParser)
    for group in (terrain, behaviours, learning, campaigns):
        group.add_parsers(sub)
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


__all__ = ["MAX_TIME_LIMIT_S", "build_parser", "main"]
