"""Score results folders' best plans again with the paper's recipe, beside ours.

    python experiments/rescore_original.py docs/results/rq1_cem_default docs/results/rq1_ppo_default
    python experiments/rescore_original.py docs/results/rq3_cem_default --cells rq3_mass_4

Per finished seed: the best plan simulated again on its fit cubes (and its test cubes
when test_trajectories.npy is absent, as in a docs/results copy), both scorers on the
same trajectories, rescored_original.json written beside test_scores.json (40 episodes a
seed at the default profile; a seed that has the file is skipped). `cc-drake report`
then shows the comparison. See cc_drake/experiment/rescore.py.
"""

import argparse
import sys

from cc_drake.experiment.rescore import rescore_folder


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("folders", nargs="+", help="results folders (or their docs copies)")
    parser.add_argument("--cells", nargs="+", default=None,
                        help="cell folder names (default: every finished cell)")
    parser.add_argument("--workers", type=int, default=2, help="rollout workers (default 2)")
    args = parser.parse_args(argv)
    for folder in args.folders:
        try:
            rows = rescore_folder(folder, cells=args.cells, workers=args.workers)
        except ValueError as error:
            parser.error(str(error))
        for row in rows:
            print(f"{folder} {row['cell']} seed {row['seed']}: ours S "
                  f"{row['ours']['silhouette']:.3f} (recorded {row['recorded']['silhouette']:.3f},"
                  f" reproduced {row['reproduced']}), paper's recipe S "
                  f"{row['original']['silhouette']:.3f}, F1 {row['original']['f1']:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
