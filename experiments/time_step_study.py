"""Reproduces the time-step study of docs/time_step_study.md.

    python experiments/time_step_study.py [--plans 10] [--out study.json] [--config FILE.yaml]
        [--steps 4,2,1] [--reference 0.5] [--no-point-row]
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
    parser.add_argument("--config", default=None, metavar="FILE.yaml",
                        help="study the scene of this experiment config (its scene: section)")
    parser.add_argument("--steps", default="4,2,1", help="candidate steps in ms, e.g. 4,2,1")
    parser.add_argument("--reference", type=float, default=0.5, help="reference step, ms")
    parser.add_argument("--no-point-row", action="store_true",
                        help="leave out Drake's point contact at the first step")
    args = parser.parse_args()
    scene = None
    if args.config:
        from cc_drake.experiment.config import load_config

        scene = load_config(args.config).scene
    steps = tuple(float(step) / 1e3 for step in args.steps.split(","))
    study = run_time_step_study(num_plans=args.plans, seed=args.seed, scene=scene, steps=steps,
                                reference=args.reference / 1e3, point_row=not args.no_point_row)
    if scene is not None:
        from pydrake.common.yaml import yaml_dump_typed

        study["scene"] = yaml_dump_typed(scene)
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
