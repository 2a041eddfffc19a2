"""Measures for ``docs/scale.md``: Ray against processes, cells on a Ray cluster, and a
projection of the paper's programme.

``python -m cc_drake.studies.scale [--json docs/scale.json]`` runs:

1. :func:`side_by_side`: the "processes" and "ray" backends at 2 workers, both engines
   alive, their batches interleaved, so both see the same (shared, noisy) machine.
2. :func:`cell_scaling`: k items (cells x seeds) through ``--executor ray`` on a local
   ``ray.cluster_utils.Cluster`` of W one-CPU nodes, against one item alone on the same
   kind of cluster (the target: within 1.15x of (k / W) x one item's time).
3. :func:`projection`: the paper's programme from per-episode, per-plan, per-iteration
   and per-cell costs, on 2, 16, 64 and 256 cores.
"""

from __future__ import annotations

import argparse
import json
import math
import tempfile
import time
from pathlib import Path

import numpy as np

PAPER_CELLS = {"rq1": 5, "rq2": 5 * (1 + 2 * 6), "rq3": 5 * (1 + 4), "rq4": 18, "rq5": 6}
"""Cells each research question runs (RQ2: per factor the full-range F cell, which is
level 0 of both chains, and levels 1-6 of chains L and R; RQ3: F and gap levels 1-4)."""
PAPER_BUDGET = {"seeds": 5, "iterations": 100, "plans": 5, "episodes_per_plan": 20,
                "test_episodes": 30, "variations_built": 40}
"""Per seed of the ``paper`` profile: 100 iterations x 5 plans x (10 fit + 10 eval)
episodes; the test replays the best plan on the 10 fit + 20 test objects (40 diagrams
built in all)."""


def side_by_side(*, variations: int = 8, plans: int = 4, rounds: int = 3, seed: int = 0) -> dict:
    """Episodes/s of "processes" and "ray" at 2 workers, batches interleaved (medians)."""
    from cc_drake.bench import bench_factor_sets
    from cc_drake.rollout import RaySession, RolloutEngine

    batch = np.random.default_rng(seed).uniform(-1.0, 1.0, (plans, 6, 9))
    factor_sets = bench_factor_sets(variations)
    times: dict[str, list[float]] = {"processes": [], "ray": []}
    with RaySession(num_cpus=2), \
            RolloutEngine(factor_sets, backend="processes", workers=2) as processes, \
            RolloutEngine(factor_sets, backend="ray", workers=2) as ray:
        engines = {"processes": processes, "ray": ray}
        for engine in engines.values():
            engine.run(batch[:1])  # warm-up
        for _ in range(rounds):
            for name, engine in engines.items():
                start = time.perf_counter()
                engine.run(batch)
                times[name].append(time.perf_counter() - start)
    episodes = plans * variations
    rates = {name: episodes / float(np.median(t)) for name, t in times.items()}
    return {"episodes_per_call": episodes, "rounds": rounds, "seconds": times,
            "episodes_per_second": rates, "ray_over_processes": rates["ray"] / rates["processes"]}


def _run_items(address: str, out: Path, *, seeds: int, iterations: int, plans: int,
               objects: int) -> float:
    """Wall time (s) of the executor running ``seeds`` items of rq1/mass (plots apart)."""
    from cc_drake.experiment import make_planner, resolve_config, run_seed
    from cc_drake.experiment.executor import RayExecutor
    from cc_drake.experiment.runner import work_items

    config = resolve_config(rq="rq1", factor="mass", n_iterations=iterations, n_plans=plans,
                            objects=objects, seeds=seeds)
    planner = make_planner(config)
    items = work_items(config, out)

    def run_item(item, **options):
        return run_seed(item, config=config, planner=planner, backend="threads", workers=1,
                        **options)

    start = time.perf_counter()
    with RayExecutor(address=address, quiet=True) as executor:
        rows = list(executor.map(items, run_item))
    assert len(rows) == seeds
    return time.perf_counter() - start


def cell_scaling(*, nodes: int = 2, items: int = 4, iterations: int = 2, plans: int = 2,
                 objects: int = 2) -> dict:
    """k = ``items`` items on a local cluster of ``nodes`` one-CPU nodes vs one item alone."""
    from ray.cluster_utils import Cluster

    from cc_drake.rollout import import_ray

    ray = import_ray()
    walls = {}
    for count in (1, items):
        cluster = Cluster(initialize_head=True, head_node_args={"num_cpus": 1})
        for _ in range(nodes - 1):
            cluster.add_node(num_cpus=1)
        try:
            ray.init(address=cluster.address, include_dashboard=False, logging_level="WARNING")
            with tempfile.TemporaryDirectory() as folder:
                walls[count] = _run_items("auto", Path(folder), seeds=count,
                                          iterations=iterations, plans=plans, objects=objects)
        finally:
            ray.shutdown()
            cluster.shutdown()
    ideal = items / nodes * walls[1]
    return {"nodes": nodes, "cpus_per_node": 1, "items": items, "one_item_seconds": walls[1],
            "k_items_seconds": walls[items], "ideal_seconds": ideal,
            "ratio_to_ideal": walls[items] / ideal,
            "item": {"iterations": iterations, "plans": plans, "objects_per_group": objects}}


def projection(*, episode_s: float, score_per_plan_s: float, iteration_overhead_s: float,
               build_per_variation_s: float, task_overhead_s: float,
               cores=(2, 16, 64, 256)) -> dict:
    """Wall time of the paper's programme with one item (cell x seed) per core.

    One item costs ``I (P N e + P s + o_i) + V b + T e + o_t`` core-seconds (I iterations,
    P plans, N episodes per plan, T test episodes, V diagrams; e per episode, s scoring
    per plan, o_i per iteration, b per diagram, o_t per task); on C cores the items run
    in ceil(items / C) waves.
    """
    budget = PAPER_BUDGET
    cells = sum(PAPER_CELLS.values())
    items = cells * budget["seeds"]
    per_iteration = (budget["plans"] * budget["episodes_per_plan"] * episode_s
                     + budget["plans"] * score_per_plan_s + iteration_overhead_s)
    per_item = (budget["iterations"] * per_iteration + budget["test_episodes"] * episode_s
                + budget["variations_built"] * build_per_variation_s + task_overhead_s)
    episodes_share = (budget["iterations"] * budget["plans"] * budget["episodes_per_plan"]
                      + budget["test_episodes"]) * episode_s / per_item
    return {
        "cells": cells, "items": items, "per_iteration_s": per_iteration,
        "per_item_s": per_item, "episode_share": episodes_share,
        "inputs": {"episode_s": episode_s, "score_per_plan_s": score_per_plan_s,
                   "iteration_overhead_s": iteration_overhead_s,
                   "build_per_variation_s": build_per_variation_s,
                   "task_overhead_s": task_overhead_s},
        "hours": {str(c): math.ceil(items / c) * per_item / 3600.0 for c in cores},
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m cc_drake.studies.scale",
                                     description=__doc__.splitlines()[0])
    parser.add_argument("--json", type=Path, default=None, help="write the figures here")
    parser.add_argument("--score-per-plan", type=float, default=0.055,
                        help="scoring seconds per plan at 20 + 20 objects (docs/scoring.md)")
    args = parser.parse_args(argv)
    from cc_drake.bench import single_core_figures

    single = single_core_figures(np.random.default_rng(0).uniform(-1.0, 1.0, (3, 6, 9)))
    print(f"one core: episode {single['episode_ms']:.1f} ms, build {single['build_ms']:.1f} ms",
          flush=True)
    rollout = side_by_side()
    print(f"side by side: {rollout['episodes_per_second']} episodes/s, ray / processes "
          f"{rollout['ray_over_processes']:.2f}", flush=True)
    cells = cell_scaling()
    print(f"cells: {cells['items']} items on {cells['nodes']} nodes {cells['k_items_seconds']:.1f}"
          f" s, one item {cells['one_item_seconds']:.1f} s, ratio to ideal "
          f"{cells['ratio_to_ideal']:.2f}", flush=True)
    item = cells["item"]
    episodes = item["iterations"] * item["plans"] * 8 + 8  # 2 + 2 objects in fit, eval, test
    task_overhead = max(0.0, cells["one_item_seconds"] - episodes * single["episode_ms"] / 1e3
                        - 12 * single["build_ms"] / 1e3)
    projected = projection(episode_s=single["episode_ms"] / 1e3,
                           score_per_plan_s=args.score_per_plan, iteration_overhead_s=0.01,
                           build_per_variation_s=single["build_ms"] / 1e3,
                           task_overhead_s=task_overhead)
    print(json.dumps(projected["hours"]), flush=True)
    figures = {"single_core": single, "side_by_side": rollout, "cell_scaling": cells,
               "projection": projected}
    if args.json is not None:
        args.json.write_text(json.dumps(figures, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
