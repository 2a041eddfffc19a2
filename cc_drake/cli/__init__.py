"""The ``cc-drake`` command line.

Each subcommand lives in its own module of this package with a function
``add_parser(subparsers)`` that registers it and sets ``func`` on its parser;
``func(args)`` returns the exit code. Heavy imports happen inside ``func``.
"""

from __future__ import annotations

import argparse
import importlib
import sys

_COMMANDS = ("experiment", "bench", "dag", "diagram", "replay", "fidelity", "estimate", "report",
             "paper")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="cc-drake",
        description="Causal Curiosity on Drake: experiments, benchmarks, DAGs and diagrams.",
    )
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    subparsers.required = True
    for name in _COMMANDS:
        try:
            module = importlib.import_module(f"cc_drake.cli.{name}")
        except ModuleNotFoundError as error:
            if error.name != f"cc_drake.cli.{name}":
                raise
            continue
        module.add_parser(subparsers)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except (ValueError, FileNotFoundError, PermissionError) as error:
        print(f"cc-drake {args.command}: error: {error}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
