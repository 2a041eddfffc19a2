"""The ``cc-drake`` command line.

Each subcommand lives in its own module of this package with a function
``add_parser(subparsers)`` that registers it and sets ``func`` on its parser;
``func(args)`` returns the exit code. Heavy imports happen inside ``func``.

Errors every subcommand shares (:func:`run_command`): bad input (ValueError,
FileNotFoundError, PermissionError) and a failed read or write (any OSError: a full
disk, a file-size limit) print one line naming the file and the cause and exit 2, with
no traceback. SIGTERM is handled as SIGINT (Ctrl-C): the subcommand's "interrupted"
message, exit 130 (143 for SIGTERM).
"""

from __future__ import annotations

import argparse
import importlib
import signal
import sys
from collections.abc import Callable

_COMMANDS = ("experiment", "paper", "bench", "dag", "diagram", "replay", "fidelity", "estimate",
             "identify", "report", "verify")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="cc-drake",
        description="Causal Curiosity on Drake: experiments, benchmarks, DAGs and diagrams.",
    )
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    subparsers.required = True
    for name in _COMMANDS:
        importlib.import_module(f"cc_drake.cli.{name}").add_parser(subparsers)
    return parser


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised where SIGINT raises KeyboardInterrupt (so it is handled alike)."""


class _SigtermAsInterrupt:
    """``with _SigtermAsInterrupt() as signals:`` SIGTERM raises :class:`Terminated` in
    the main thread for the block; ``signals.received`` says whether one came."""

    def __init__(self):
        self.received = False
        self._previous = None

    def _Handle(self, signum, frame) -> None:
        self.received = True
        raise Terminated()

    def __enter__(self) -> _SigtermAsInterrupt:
        try:
            self._previous = signal.signal(signal.SIGTERM, self._Handle)
        except ValueError:  # not the main thread: leave the signals alone
            self._previous = None
        return self

    def __exit__(self, *exc) -> None:
        if self._previous is not None:
            signal.signal(signal.SIGTERM, self._previous)


def error_text(error: BaseException) -> str:
    """One line for a user: an OSError as "PATH: cause", anything else as its text."""
    if isinstance(error, OSError) and type(error).__str__ is OSError.__str__ \
            and error.strerror and error.filename:
        return f"{error.filename}: {error.strerror} (errno {error.errno})"
    return str(error)


def run_command(label: str, func: Callable[[], int]) -> int:
    """``func()``'s exit code; the shared errors and interruptions handled (module doc)."""
    with _SigtermAsInterrupt() as signals:
        try:
            code = int(func() or 0)
        except KeyboardInterrupt:
            print(f"\n{label}: interrupted{' (SIGTERM)' if signals.received else ''}",
                  file=sys.stderr)
            code = 130
        except (ValueError, OSError) as error:
            print(f"{label}: error: {error_text(error)}", file=sys.stderr)
            return 2
    return 143 if code == 130 and signals.received else code


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    return run_command(f"cc-drake {args.command}", lambda: args.func(args))


if __name__ == "__main__":
    sys.exit(main())
