"""How far each cell's best plan slides and turns its test cubes (docs/results.md, docs/results_2ms.md).

    python experiments/turning_check.py docs/results/rq4_cem_default
    python experiments/turning_check.py docs/results/rq4_cem_default \
        --cells rq4_spinning_friction_mass rq4_spinning_friction_size
    python experiments/turning_check.py docs/results/rq5_cem_contact --cells rq5_C6 \
        --json docs/results/rq5_cem_contact/turning_check.json

Simulates each finished cell's best plan again on its test cubes (the folder's scene
config; about 20 episodes per cell and seed). See cc_drake/studies/turning.py.
"""

import sys

from cc_drake.studies.folder_cli import run_folder_study
from cc_drake.studies.turning import format_turning_rows, run_turning_check


def main(argv=None) -> int:
    return run_folder_study(argv, description=__doc__, study=run_turning_check,
                            format_rows=format_turning_rows)


if __name__ == "__main__":
    sys.exit(main())
