"""Score a folder's best plans again with the cube's turn beside its positions.

    python experiments/orientation_rescore.py docs/results/rq5_cem_contact --cells rq5_C6 \
        --json docs/results/rq5_cem_contact/orientation_rescore.json

Per finished seed: the best plan simulated again on its fit and test cubes (40 episodes a
seed at the default profile), scored by positions (the recorded test score, reproduced)
and by positions + the cube's rotation angle times 0.0325 m. See
cc_drake/studies/orientation.py.
"""

import sys

from cc_drake.studies.folder_cli import run_folder_study
from cc_drake.studies.orientation import format_orientation_rows, orientation_rescore


def main(argv=None) -> int:
    return run_folder_study(argv, description=__doc__, study=orientation_rescore,
                            format_rows=format_orientation_rows, workers=True)


if __name__ == "__main__":
    sys.exit(main())
