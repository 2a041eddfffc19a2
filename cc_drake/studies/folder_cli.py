"""The command line of a study that simulates a results folder's best plans again.

``experiments/turning_check.py`` and ``experiments/orientation_rescore.py`` take a results
folder (or its docs copy), optional cell names, and print a markdown table of one row per
finished cell and seed; ``--json FILE`` also writes the rows, for the docs to cite.
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Callable, Sequence
from pathlib import Path


def run_folder_study(argv: Sequence[str] | None, *, description: str,
                     study: Callable[..., list[dict]],
                     format_rows: Callable[[list[dict]], str],
                     workers: bool = False) -> int:
    """Parse ``argv``, run ``study(results, cells=..., [workers=...])``, print
    ``format_rows(rows)``, write ``--json``; bad arguments and the study's ValueError
    exit through argparse with the message (before anything is simulated)."""
    parser = argparse.ArgumentParser(description=description,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("results", help="a results folder of cc-drake experiment (or its "
                        "docs copy)")
    parser.add_argument("--cells", nargs="+", default=None,
                        help="cell folder names (default: every finished cell)")
    parser.add_argument("--json", type=Path, default=None, metavar="FILE",
                        help="also write the rows to FILE (JSON), e.g. beside the folder's "
                        "results for the docs to cite")
    if workers:
        parser.add_argument("--workers", type=int, default=2,
                            help="rollout workers (default 2)")
    args = parser.parse_args(argv)
    if args.json is not None and not args.json.parent.is_dir():
        parser.error(f"--json {args.json}: its folder does not exist")
    options = {"workers": args.workers} if workers else {}
    try:
        rows = study(args.results, cells=args.cells, **options)
    except ValueError as error:
        parser.error(str(error))
    print(format_rows(rows), end="")
    if args.json is not None:
        text = json.dumps({"results": str(args.results), "cells": args.cells, "rows": rows},
                          indent=1)
        args.json.write_text(text + "\n", encoding="utf-8")
    return 0
