"""``cc-drake bench``, the scoring part: the whole reward for 20 fit + 20 evaluation
trajectories (198, 3), ours against the original's recipe (tslearn soft-DTW k-means
γ = 0.5 + hard-DTW silhouette) on tslearn's own soft-DTW kernels, as the original ran
it, and on ours (the ``paper`` profile's), same data, same run, one thread.
"""

from __future__ import annotations

import time

import numpy as np

from cc_drake.scoring.config import ScorerConfig
from cc_drake.scoring.scorer import Scorer
from cc_drake.scoring.synthetic import draw_fit_and_eval

__all__ = ["format_scoring_bench", "run_scoring_bench"]


def _timed_once(scorer: Scorer, data):
    """(wall ms, process CPU ms, result) of one scoring."""
    wall, cpu = time.perf_counter(), time.process_time()
    result = scorer.score(*data)
    return 1e3 * (time.perf_counter() - wall), 1e3 * (time.process_time() - cpu), result


def run_scoring_bench(*, repeats: int = 5, seed: int = 0) -> dict:
    """Time the whole reward on 20 + 20 trajectories (198, 3), ours vs the original.

    ``original``: the original's recipe as it ran (tslearn's kernels); ``original_ours``:
    the same recipe on our soft-DTW kernels (what ``--profile paper`` runs), whose scores
    must equal the original's. ``speedup`` is ours against ``original``,
    ``kernel_speedup`` ``original`` against ``original_ours``. All run on one thread
    (BLAS limited to 1) after a warm-up (numba compilation or
    cache load, tslearn's compilation), alternating so that both see the same machine
    load. Wall and process-CPU medians in ms (CPU time is what one core spends, robust
    to other processes on a shared machine), their ratios, and both scores.
    """
    from threadpoolctl import threadpool_limits

    if repeats < 1:
        raise ValueError(f"repeats must be ≥ 1, got {repeats}")
    data = draw_fit_and_eval(seed)
    scorers = {"ours": Scorer(), "original": Scorer(ScorerConfig.original(), kernels="tslearn"),
               "original_ours": Scorer(ScorerConfig.original())}
    timings = {name: {"wall": [], "cpu": []} for name in scorers}
    results = {}
    with threadpool_limits(limits=1):
        for scorer in scorers.values():
            scorer.score(*data)  # warm-up
        for _ in range(repeats):
            for name, scorer in scorers.items():
                wall, cpu, results[name] = _timed_once(scorer, data)
                timings[name]["wall"].append(wall)
                timings[name]["cpu"].append(cpu)
    entries = {
        name: {
            "recipe": _describe(scorers[name]),
            "median_ms": float(np.median(timings[name]["wall"])),
            "median_cpu_ms": float(np.median(timings[name]["cpu"])),
            "times_ms": timings[name]["wall"],
            "cpu_times_ms": timings[name]["cpu"],
            "f1": results[name].f1,
            "silhouette": results[name].silhouette,
            "reward": results[name].reward,
            "degenerate": results[name].degenerate,
        }
        for name in scorers
    }
    speedup = entries["original"]["median_ms"] / entries["ours"]["median_ms"]
    cpu_speedup = entries["original"]["median_cpu_ms"] / entries["ours"]["median_cpu_ms"]
    kernel_speedup = entries["original"]["median_cpu_ms"] / entries["original_ours"]["median_cpu_ms"]
    return {
        "n_fit": int(data[0].shape[0]),
        "n_eval": int(data[2].shape[0]),
        "n_frames": int(data[0].shape[1]),
        "repeats": repeats,
        "seed": seed,
        **entries,
        "speedup": speedup,
        "cpu_speedup": cpu_speedup,
        "kernel_speedup": kernel_speedup,
        "targets": {"ours_ms_at_most": 100.0, "speedup_at_least": 15.0},
        "meets_targets": bool(entries["ours"]["median_cpu_ms"] <= 100.0 and cpu_speedup >= 15.0),
    }


def _describe(scorer: Scorer) -> str:
    return (
        f"{scorer.config.clustering}, γ={scorer.config.gamma:g} m², "
        f"silhouette={scorer.config.silhouette}, k={scorer.config.silhouette_weight:g}"
    )


def format_scoring_bench(result: dict) -> str:
    """A readable table of :func:`run_scoring_bench`'s result."""
    lines = [
        f"scoring: {result['n_fit']} fit + {result['n_eval']} eval trajectories of "
        f"({result['n_frames']}, 3), median of {result['repeats']}, one thread",
        f"{'recipe':<13} {'wall ms':>9} {'cpu ms':>9} {'f1':>6} {'silhouette':>10} {'reward':>7}"
        "  details",
    ]
    for name in ("ours", "original", "original_ours"):
        entry = result[name]
        lines.append(
            f"{name:<13} {entry['median_ms']:>9.1f} {entry['median_cpu_ms']:>9.1f} "
            f"{entry['f1']:>6.3f} {entry['silhouette']:>10.3f} {entry['reward']:>7.3f}  "
            f"{entry['recipe']}"
            + (f" [degenerate: {entry['degenerate']}]" if entry["degenerate"] else "")
        )
    lines.append(
        f"original recipe on our kernels (original_ours, the `paper` profile's scorer): "
        f"{result['kernel_speedup']:.1f}x cpu faster than on tslearn's"
    )
    targets = result["targets"]
    lines.append(
        f"speedup {result['cpu_speedup']:.1f}x cpu, {result['speedup']:.1f}x wall "
        f"(target ≥ {targets['speedup_at_least']:g}x); ours {result['ours']['median_cpu_ms']:.1f}"
        f" ms cpu (target ≤ {targets['ours_ms_at_most']:g} ms): "
        + ("met" if result["meets_targets"] else "NOT met")
    )
    return "\n".join(lines)
