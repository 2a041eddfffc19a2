"""Reproduces the time-step study of docs/time_step_study.md.

    python experiments/time_step_study.py [--plans 10] [--out study.json]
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


if __name__ == "__main__":
    main()
