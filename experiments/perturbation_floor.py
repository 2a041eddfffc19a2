"""The floor under the fidelity targets: each simulator against itself, the cube perturbed.

    python experiments/perturbation_floor.py \
        --perturbed docs/fidelity/diagnostics/perturbation_floor/original_mass_x1.01.npz \
        --out docs/fidelity/diagnostics/perturbation_floor

``--original`` (default: the shipped `cc_drake/fidelity/recordings/original_runs.npz`) and
``--perturbed`` are recordings of the original with the same plans, the factor sets paired
in order (the perturbed one e.g. every mass x 1.01). Replays both on our scene and writes
``floor.json`` (the three comparisons of cc_drake/studies/perturbation_floor.py, every
figure of `cc-drake fidelity` for each) and ``floor.md`` (the headline table).
"""

import argparse
import json
import sys
import time
from pathlib import Path

from cc_drake.fidelity.recording import load_recording
from cc_drake.studies.perturbation_floor import floor_study, format_floor


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--original", type=Path, default=None,
                        help="the original's recording (default: the shipped original_runs)")
    parser.add_argument("--perturbed", type=Path, required=True,
                        help="the original's recording of the same plans, perturbed cubes")
    parser.add_argument("--out", type=Path, required=True, help="folder for floor.json/.md")
    parser.add_argument("--workers", type=int, default=None, help="rollout workers")
    parser.add_argument("--backend", default="threads", help="rollout backend")
    args = parser.parse_args(argv)
    try:
        original = load_recording(args.original)
        perturbed = load_recording(args.perturbed)
    except (OSError, ValueError) as error:
        parser.error(str(error))
    args.out.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    try:
        study = floor_study(original, perturbed, backend=args.backend, workers=args.workers)
    except ValueError as error:
        parser.error(str(error))
    study["seconds"] = time.perf_counter() - start
    study["recordings"] = {"original": str(args.original or "cc_drake/fidelity/recordings/"
                                           "original_runs.npz"),
                           "perturbed": str(args.perturbed)}
    (args.out / "floor.json").write_text(json.dumps(study, indent=1) + "\n", encoding="utf-8")
    table = format_floor(study)
    (args.out / "floor.md").write_text(table, encoding="utf-8")
    print(table, end="")
    return 0


if __name__ == "__main__":
    sys.exit(main())
