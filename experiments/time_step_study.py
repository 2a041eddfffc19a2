"""Reproduces the time-step study of docs/time_step_study.md.

    python experiments/time_step_study.py [--plans 10] [--out study.json]
    python experiments/time_step_study.py transfer RESULT_DIR [SEED ...]
"""

import argparse
import json

from cc_drake.studies.time_step import format_time_step_study, run_time_step_study


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--plans", type=int, default=10)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", default=None, help="write the figures as JSON here")
    args = parser.parse_args()
    study = run_time_step_study(num_plans=args.plans, seed=args.seed)
    print(format_time_step_study(study))
    if args.out:
        with open(args.out, "w") as file:
            json.dump(study, file, indent=2)




def transfer_main() -> None:
    """``python experiments/time_step_study.py transfer RESULT_DIR [SEED ...]``."""
    import sys

    from cc_drake.studies.time_step import format_transfer_rows, run_transfer_check

    result_dir, seeds = sys.argv[2], tuple(int(s) for s in sys.argv[3:]) or None
    print(format_transfer_rows(run_transfer_check(result_dir, seeds=seeds)), end="")


if __name__ == "__main__":
    import sys

    if sys.argv[1:2] == ["transfer"]:
        transfer_main()
    else:
        main()
