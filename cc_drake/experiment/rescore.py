"""Like with like: a results folder's best plans scored again with the paper's recipe.

Our clustering score is the silhouette on the soft-DTW divergence (γ 0.01, k-medoids);
the paper's is tslearn's soft-DTW k-means (γ 0.5) with a DTW silhouette
(``ScorerConfig.original()``). To compare our numbers with the paper's, each finished
seed's best plan is scored by both on the same trajectories: q_M fitted on the fit cubes'
trajectories, the test cubes assigned and scored (the runner's own protocol).

The runner keeps only the test trajectories (``test_trajectories.npy``) and a published
copy (docs/results/) not even those, so the best plan is simulated again on the seed's fit
cubes (and on its test cubes when their trajectories are absent), redrawn from its
``scenario.yaml`` with the folder's scene config. Our scorer on those trajectories must
give the seed's recorded F1 and S: ``reproduced`` says whether it does (within 1e-9),
which is what makes the pair a like-with-like comparison (a scene changed since the run
would show here). Each seed's result is written to ``rescored_original.json`` beside its
``test_scores.json``; a seed that has one is not simulated again.
"""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from cc_drake.experiment.layout import ResultsPaths, SeedPaths
from cc_drake.files import read_json, write_json_atomic

__all__ = ["RESCORED_NAME", "like_with_like_markdown", "rescore_folder", "rescore_seed"]

RESCORED_NAME = "rescored_original.json"
TOLERANCE = 1e-9


def rescore_seed(seed_dir: str | Path, *, scene, backend: str = "threads",
                 workers: int = 2) -> dict[str, Any]:
    """Score one finished seed's best plan with our scorer and the paper's recipe on the
    same fit and test trajectories; writes and returns ``rescored_original.json``."""
    from cc_drake.rollout import RolloutEngine
    from cc_drake.scenarios import read_scenario, sample_object_sets
    from cc_drake.scoring import Scorer, ScorerConfig

    seed = SeedPaths(seed_dir)
    scores = read_json(seed.test_scores, what="test scores")
    plan = np.load(seed.best_plan)
    sets = sample_object_sets(read_scenario(seed.scenario))
    saved = seed.test_trajectories
    factors = [*sets.fit.factors, *([] if saved.is_file() else sets.test.factors)]
    with RolloutEngine(factors, backend=backend, workers=workers, config=scene) as engine:
        rollout = engine.run(plan)[0]
    n_fit = len(sets.fit.factors)
    fit = rollout.trajectories[:n_fit]
    test = np.load(saved) if saved.is_file() else rollout.trajectories[n_fit:]
    ours = Scorer().score(fit, sets.fit.labels, test,
                                                    sets.test.labels)
    original = Scorer(ScorerConfig.original()).score(
        fit, sets.fit.labels, test, sets.test.labels)
    reproduced = (abs(ours.f1 - scores["f1"]) <= TOLERANCE
                  and abs(ours.silhouette - scores["silhouette"]) <= TOLERANCE)
    result = {"cell": scores["cell"], "seed": scores["seed"], "planner": scores["planner"],
              "recorded": {"f1": scores["f1"], "silhouette": scores["silhouette"]},
              "ours": {"f1": ours.f1, "silhouette": ours.silhouette},
              "original": {"f1": original.f1, "silhouette": original.silhouette,
                           "degenerate": original.degenerate},
              "reproduced": bool(reproduced),
              "test_trajectories": "saved" if saved.is_file() else "simulated again"}
    write_json_atomic(seed.path / RESCORED_NAME, result)
    return result


def rescore_folder(folder: str | Path, *, cells: Sequence[str] | None = None,
                   backend: str = "threads", workers: int = 2) -> list[dict[str, Any]]:
    """:func:`rescore_seed` for every finished seed of a results folder (or its docs
    copy) without ``rescored_original.json``; returns every seed's result, in order."""
    from cc_drake.experiment.config import load_config
    from cc_drake.experiment.results import finished_seeds

    seeds = finished_seeds(folder, cells=cells)
    scene = load_config(ResultsPaths(folder).config).scene
    results = []
    for seed in seeds:
        path = seed.path / RESCORED_NAME
        if path.is_file():
            results.append(read_json(path, what="rescored scores"))
        else:
            results.append(rescore_seed(seed.path, scene=scene, backend=backend,
                                        workers=workers))
    return results


def _mean(values: Sequence[float]) -> float:
    return float(np.mean(values)) if values else math.nan


def like_with_like_markdown(folders: Sequence[Any]) -> str:
    """A section comparing, per cell and planner, our clustering score with the paper's
    recipe on the same trajectories and with the paper's value; "" when no seed of the
    folders has ``rescored_original.json``. A cell and planner shown once: the first
    folder's (the F rows an RQ2 or RQ3 folder copies from RQ1 are not shown twice)."""
    from cc_drake.experiment.intervals import mean_interval
    from cc_drake.experiment.paper import paper_values

    rows, seen = [], set()
    for folder in folders:
        for cell in dict.fromkeys(row["cell"] for row in folder.rows):
            if (cell, folder.planner) in seen:
                continue  # e.g. RQ3's F rows: RQ1's cells, copied into the RQ3 folder
            seen.add((cell, folder.planner))
            files = sorted(ResultsPaths(folder.path).cell(cell).glob(f"seed_*/{RESCORED_NAME}"))
            if not files:
                continue
            seeds = [json.loads(path.read_text(encoding="utf-8")) for path in files]
            ours = [s["ours"]["silhouette"] for s in seeds]
            original = [s["original"]["silhouette"] for s in seeds]
            f1 = [s["original"]["f1"] for s in seeds]
            interval = mean_interval(original)
            paper = paper_values(cell, folder.planner)[1]
            reproduced = sum(1 for s in seeds if s["reproduced"])
            inside = ("—" if paper is None or interval.low is None else
                      "yes" if interval.low <= paper <= interval.high else "no")
            rows.append(
                f"| `{cell}` | {folder.planner.upper()} | {len(seeds)} ({reproduced}) | "
                f"{_mean(ours):.3f} | {_mean(original):.3f} {interval.text(3)} | "
                f"{_mean(f1):.2f} | {'—' if paper is None else f'{paper:.3f}'} | {inside} |")
    if not rows:
        return ""
    return (
        "## Like with like: the paper's recipe on our best plans\n\n"
        "Per cell: the best plans' test trajectories scored by our scorer (soft-DTW "
        "divergence silhouette, γ 0.01, k-medoids) and by the paper's recipe "
        "(`ScorerConfig.original()`: tslearn soft-DTW k-means, γ 0.5, DTW silhouette), q_M "
        "fitted on the same fit trajectories, means over the seeds; the paper's recipe's S "
        "with its Student-t interval over seeds; whether the paper's value lies inside it. "
        "Seeds (reproduced): the seeds rescored, of them those whose trajectories, "
        "simulated again, give our recorded F1 and S exactly "
        "(`cc_drake.experiment.rescore`).\n\n"
        "| cell | planner | seeds (reproduced) | our S | paper's recipe S, 95 % interval | "
        "paper's recipe F1 | paper S | paper's S inside |\n|---|---|---|---|---|---|---|---|\n"
        + "\n".join(rows) + "\n")
