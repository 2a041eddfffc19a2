"""Diagrams reused or built per cube: the same identify build both ways, side by side.

Runs ``build_identifier`` (random design, 3 pushes, the default profile at the given
budget) twice, each in its own process: once with an ``EnginePool`` (diagrams built for
the first chunk of cubes and given every later cube in place) and once with a new
``RolloutEngine`` per chunk (a diagram per cube, as builds ran before). Writes, per
mode, the wall time, the process's peak resident set and the diagrams built, and
whether the two builds' training summaries and posteriors are bitwise the same.

    python experiments/reuse_memory.py --budget 3000 --out docs/identify/reuse_memory_b3000.json
"""

from __future__ import annotations

import argparse
import json
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

MODES = ("pool", "per_cube")


def build(mode: str, out: Path, budget: int, workers: int) -> dict:
    """One build in this process; its time, peak memory and diagrams built."""
    from cc_drake.estimation import rollout_engines
    from cc_drake.identify import build_identifier, resolve_identify_config
    from cc_drake.rollout import EnginePool

    config = resolve_identify_config(pushes=3, design="random", profile="default", seed=0,
                                     budget=budget)
    start = time.perf_counter()
    if mode == "pool":
        with EnginePool(backend="threads", workers=workers) as engines:
            build_identifier(config=config, out=out, engines=engines, quiet=True)
            built = engines.diagrams_built
    else:
        build_identifier(config=config, out=out, quiet=True,
                         engines=rollout_engines(backend="threads", workers=workers))
        built = config.train_cubes
    return {"mode": mode, "seconds": time.perf_counter() - start,
            "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
            "diagrams_built": built, "train_cubes": config.train_cubes}


def same_builds(first: Path, second: Path) -> dict:
    """Whether two build folders hold bitwise the same training summaries and posterior."""
    chunks = sorted((first / "train").glob("chunk_*.npz"))
    equal = []
    for path in chunks:
        with np.load(path) as a, np.load(second / "train" / path.name) as b:
            equal.append(bool(np.array_equal(a["summaries"], b["summaries"], equal_nan=True)
                              and str(a["failures"]) == str(b["failures"])))
    posterior = (json.loads((first / "posterior.json").read_text())
                 == json.loads((second / "posterior.json").read_text()))
    return {"chunks": len(chunks), "chunks_equal": int(sum(equal)),
            "posterior_info_equal": bool(posterior)}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--budget", type=int, default=900)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--out", type=Path, required=True, help="the JSON to write")
    parser.add_argument("--one", choices=MODES, help=argparse.SUPPRESS)
    parser.add_argument("--folder", type=Path, help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.one:  # a child: one build, its figures as JSON on stdout
        print(json.dumps(build(args.one, args.folder, args.budget, args.workers)))
        return 0
    with tempfile.TemporaryDirectory() as scratch:
        runs = {}
        for mode in MODES:
            folder = Path(scratch) / mode
            child = subprocess.run(
                [sys.executable, __file__, "--one", mode, "--folder", str(folder),
                 "--budget", str(args.budget), "--workers", str(args.workers),
                 "--out", str(args.out)], check=True, capture_output=True, text=True)
            runs[mode] = json.loads(child.stdout.strip().splitlines()[-1])
            print(runs[mode], file=sys.stderr)
        result = {"budget": args.budget, "workers": args.workers, "design": "random",
                  "pushes": 3, "runs": runs,
                  "same": same_builds(Path(scratch) / "pool", Path(scratch) / "per_cube"),
                  "memory_ratio": runs["pool"]["peak_rss_mb"] / runs["per_cube"]["peak_rss_mb"],
                  "time_ratio": runs["pool"]["seconds"] / runs["per_cube"]["seconds"]}
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(result, indent=2) + "\n")
    print(json.dumps(result, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
