"""How far each cell's best plan slides and turns its test cubes (docs/results.md, docs/results_2ms.md).

    python experiments/turning_check.py docs/results/rq4_cem_default
    python experiments/turning_check.py docs/results/rq4_cem_default \
        --cells rq4_spinning_friction_mass rq4_spinning_friction_size
    python experiments/turning_check.py docs/results/rq5_cem_contact --cells rq5_C6 \
        --json docs/results/rq5_cem_contact/turning_check.json

Simulates each finished cell's best plan again on its test cubes (the folder's scene
config; about 20 episodes per cell and seed). See cc_drake/studies/turning.py.
"""

import argparse
import json
import sys
from pathlib import Path

from cc_drake.studies.turning import format_turning_rows, run_turning_check


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("results", help="a results folder of cc-drake experiment (or its docs copy)")
    parser.add_argument("--cells", nargs="+", default=None,
                        help="cell folder names (default: every finished cell)")
    parser.add_argument("--json", type=Path, default=None, metavar="FILE",
                        help="also write the rows to FILE (JSON), e.g. beside the folder's "
                        "results for the docs to cite")
    args = parser.parse_args(argv)
    if args.json is not None and not args.json.parent.is_dir():
        parser.error(f"--json {args.json}: its folder does not exist")
    try:
        rows = run_turning_check(args.results, cells=args.cells)
    except ValueError as error:
        parser.error(str(error))
    print(format_turning_rows(rows), end="")
    if args.json is not None:
        text = json.dumps({"results": str(args.results), "cells": args.cells, "rows": rows},
                          indent=1)
        args.json.write_text(text + "\n", encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
