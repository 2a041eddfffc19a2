"""Score a folder's best plans again with the cube's turn beside its positions.

    python experiments/orientation_rescore.py docs/results/rq5_cem_contact --cells rq5_C6 \
        --json docs/results/rq5_cem_contact/orientation_rescore.json

Per finished seed: the best plan simulated again on its fit and test cubes (40 episodes a
seed at the default profile), scored by positions (the recorded test score, reproduced)
and by positions + the cube's rotation angle times 0.0325 m. See
cc_drake/studies/orientation.py.
"""

import argparse
import json
import sys
from pathlib import Path

from cc_drake.studies.orientation import format_orientation_rows, orientation_rescore


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("results", help="a results folder of cc-drake experiment (or its copy)")
    parser.add_argument("--cells", nargs="+", default=None,
                        help="cell folder names (default: every finished cell)")
    parser.add_argument("--json", type=Path, default=None, metavar="FILE",
                        help="also write the rows to FILE (JSON)")
    parser.add_argument("--workers", type=int, default=2, help="rollout workers (default 2)")
    args = parser.parse_args(argv)
    if args.json is not None and not args.json.parent.is_dir():
        parser.error(f"--json {args.json}: its folder does not exist")
    try:
        rows = orientation_rescore(args.results, cells=args.cells, workers=args.workers)
    except ValueError as error:
        parser.error(str(error))
    print(format_orientation_rows(rows), end="")
    if args.json is not None:
        text = json.dumps({"results": str(args.results), "cells": args.cells, "rows": rows},
                          indent=1)
        args.json.write_text(text + "\n", encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
