"""How far each cell's best plan slides and turns its test cubes (docs/results.md, RQ4).

    python experiments/turning_check.py docs/results/rq4_cem_default
    python experiments/turning_check.py docs/results/rq4_cem_default \
        --cells rq4_spinning_friction_mass rq4_spinning_friction_size

Simulates each finished cell's best plan again on its test cubes (the folder's scene
config; about 20 episodes per cell and seed). See cc_drake/studies/turning.py.
"""

import argparse
import sys

from cc_drake.studies.turning import format_turning_rows, run_turning_check


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("results", help="a results folder of cc-drake experiment (or its docs copy)")
    parser.add_argument("--cells", nargs="+", default=None,
                        help="cell folder names (default: every finished cell)")
    args = parser.parse_args(argv)
    try:
        rows = run_turning_check(args.results, cells=args.cells)
    except ValueError as error:
        parser.error(str(error))
    print(format_turning_rows(rows), end="")
    return 0


if __name__ == "__main__":
    sys.exit(main())
