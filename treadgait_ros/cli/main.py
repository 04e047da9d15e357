"""`treadgait` command line: one subcommand a module in treadgait_ros.cli.

Each subcommand module defines `add_parser(subparsers)` (registers its parser and sets
`func`) and lets `treadgait_ros.errors.TreadgaitError` propagate for bad input; main() turns those into a one-line error and
exit code 2, never a traceback.
"""
from __future__ import annotations

import argparse
import importlib
import sys

from treadgait_ros.errors import TreadgaitError

# Module names under treadgait_ros.cli, in the order `treadgait --help` lists them.
SUBCOMMANDS = [
    "block",
    "predict",
    "transition",
    "study",
    "validate",
    "sweep",
    "replay",
    "live",
    "bag_validate",
    "bag_repair",
    "model_check",
    "compile",
]


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """The argparse tree of all subcommands, or of the one whose module is `only` (a command
    imports only its own module: the others' imports, matplotlib and bag libraries among them,
    took 1.9 s of every `treadgait` process)."""
    parser = argparse.ArgumentParser(
        prog="treadgait",
        description="Predictive treadmill gait by direct collocation.",
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name in SUBCOMMANDS if only is None else [only]:
        importlib.import_module(f"treadgait_ros.cli.{name}").add_parser(sub)
    return parser


def command_module(argv: list[str]) -> str | None:
    """The subcommand module that argv's first word names (`bag-validate` -> bag_validate), or
    None when it names none (no command, an option first, a typo: all parsers then answer)."""
    first = argv[0].replace("-", "_") if argv else ""
    return first if first in SUBCOMMANDS else None


def main(argv: list[str] | None = None) -> int:
    """Entry point of the `treadgait` console script; returns the process exit code."""
    argv = sys.argv[1:] if argv is None else list(argv)
    args = build_parser(command_module(argv)).parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except TreadgaitError as err:
        print(f"treadgait {args.command}: error: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"treadgait {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
