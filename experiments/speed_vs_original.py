"""One episode on one core: the original's, today's scene's and the previous scene's, in one run.

    python experiments/speed_vs_original.py --original-python DIR/venv/bin/python \\
        --original-tools PATH/TO/original [--rounds 3] [--out docs/speed_vs_original.json]

Each round times the original (its own ``bench_original.py``), today's default scene and
the scene before the contact study (``docs/fidelity/before_scene.yaml``), one after the
other, so that all three see the same machine (:func:`cc_drake.bench.run_original_comparison`
for the first two; the previous scene's episodes the same way). ``cc-drake bench --part
original`` gives the first comparison alone.
"""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path

import numpy as np

BEFORE = Path(__file__).resolve().parent.parent / "docs" / "fidelity" / "before_scene.yaml"


def main(argv: list[str] | None = None) -> int:
    from cc_drake.bench import run_original_comparison, time_episodes_ms
    from cc_drake.experiment.config import load_config

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--original-python", required=True)
    parser.add_argument("--original-tools", type=Path, required=True)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--episodes", type=int, default=12)
    parser.add_argument("--out", type=Path, default=None)
    args = parser.parse_args(argv)
    before = load_config(BEFORE).scene
    rounds, previous = [], []
    for index in range(args.rounds):
        rounds.append(run_original_comparison(
            original_python=args.original_python, original_tools=args.original_tools,
            rounds=1, episodes=args.episodes, seed=index))
        previous += time_episodes_ms(before, args.episodes, index)
    original = [t for r in rounds for t in r["original_episode_ms"]]
    ours = [t for r in rounds for t in r["ours_episode_ms"]]
    figures = {
        "original_episode_ms_median": float(np.median(original)),
        "ours_episode_ms_median": float(np.median(ours)),
        "before_episode_ms_median": float(np.median(previous)),
        "speed_up": float(np.median(original) / np.median(ours)),
        "speed_up_before": float(np.median(original) / np.median(previous)),
        "rounds": args.rounds, "episodes_per_round": args.episodes,
        "original_episode_ms": original, "ours_episode_ms": ours,
        "before_episode_ms": [round(t, 1) for t in previous],
        "load_average": list(os.getloadavg()), "scene": rounds[0]["scene"],
    }
    print(json.dumps({k: v for k, v in figures.items() if not isinstance(v, list)}, indent=1))
    if args.out is not None:
        args.out.write_text(json.dumps(figures, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
