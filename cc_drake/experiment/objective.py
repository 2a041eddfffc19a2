"""The objective of a search: plans -> rollouts on the fit and eval objects -> rewards.

For a batch of P plans the rollout engine simulates every plan on the fit and the
evaluation objects together (one parallel ``engine.run`` call, fit objects first); each
plan's episodes are split with ``RolloutResult.subset`` and scored by the
:class:`cc_drake.scoring.Scorer` (docs/design.md#scoring): q_M fitted on the fit trajectories, the
evaluation trajectories assigned, R = C + k·S. A failed episode (an all-NaN trajectory)
makes the scorer return its worst result, never an exception.

The plans of a batch are scored on ``score_workers`` threads (default: the engine's
workers, at most the local cores). Every plan's score depends on its own episodes only
and the soft-DTW kernels (ours and tslearn's) release the GIL, so the scores are the
same as one after another and the paper's tslearn scorer runs 1.7× faster on 2 cores
(docs/experiments.md).

The objective also keeps the wall time spent simulating and scoring, so the experiment
can say where its time goes.
"""

from __future__ import annotations

import os
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np

__all__ = ["PlanObjective", "PlanScore"]


@dataclass(frozen=True)
class PlanScore:
    """One plan's reward and the episodes behind it.

    score: the :class:`cc_drake.scoring.ScoreResult` (c, s, r, assignments, degenerate).
    rollout: the :class:`cc_drake.rollout.RolloutResult` over fit + eval objects
    (trajectories (N_fit + N_eval, 198, 3), metres).
    """

    score: object
    rollout: object

    @property
    def n_failed(self) -> int:
        """Failed episodes of this plan (fit and eval)."""
        return int(self.rollout.num_failed)


class PlanObjective:
    """Batch of plans (P, 6, 9) -> rewards (P,) and info {"f1", "silhouette", "n_failed"} (P,).

    engine: a :class:`cc_drake.rollout.RolloutEngine` over the fit objects followed by
    the eval objects (built once per cell and seed, reused for every batch). scorer: a
    :class:`cc_drake.scoring.Scorer`. fit_labels (N_fit,), eval_labels (N_eval,): the
    true groups, 0/1. score_workers: threads that score a batch's plans (default: the
    engine's ``workers``, at most ``os.cpu_count()``; 1 scores one after another).
    ``sim_seconds`` / ``score_seconds``: wall time so far; ``last_*``: of the latest call.
    """

    def __init__(self, *, engine, scorer, fit_labels, eval_labels, score_workers=None):
        if score_workers is None:
            score_workers = min(int(getattr(engine, "workers", 1)), os.cpu_count() or 1)
        if isinstance(score_workers, bool) or not isinstance(score_workers, int) or score_workers < 1:
            raise ValueError(f"PlanObjective: score_workers must be an integer >= 1, got {score_workers!r}")
        self.score_workers = score_workers
        self.engine = engine
        self.scorer = scorer
        self.fit_labels = np.asarray(fit_labels, dtype=np.int64)
        self.eval_labels = np.asarray(eval_labels, dtype=np.int64)
        n_fit, n_eval = len(self.fit_labels), len(self.eval_labels)
        if len(engine) != n_fit + n_eval:
            raise ValueError(
                f"PlanObjective: the engine has {len(engine)} objects, not the "
                f"{n_fit} fit + {n_eval} eval objects"
            )
        self.fit_indices = np.arange(n_fit)
        self.eval_indices = np.arange(n_fit, n_fit + n_eval)
        self.sim_seconds = self.score_seconds = 0.0
        self.last_sim_seconds = self.last_score_seconds = 0.0
        self.n_plans = 0

    def __call__(self, plans) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        """rewards (P,) = R of each plan; info: c (P,), s (P,), n_failed (P,) episodes."""
        scored = self.evaluate(plans)
        rewards = np.array([p.score.reward for p in scored], dtype=float)
        info = {
            "f1": np.array([p.score.f1 for p in scored], dtype=float),
            "silhouette": np.array([p.score.silhouette for p in scored], dtype=float),
            "n_failed": np.array([p.n_failed for p in scored], dtype=float),
        }
        return rewards, info

    def evaluate(self, plans) -> list[PlanScore]:
        """Simulate a (6, 9) plan or a (P, 6, 9) batch in one engine call; score each."""
        start = time.perf_counter()
        rollouts = self.engine.run(plans)
        self.last_sim_seconds = time.perf_counter() - start
        self.sim_seconds += self.last_sim_seconds
        start = time.perf_counter()
        workers = min(self.score_workers, len(rollouts))
        if workers > 1:
            with ThreadPoolExecutor(workers, thread_name_prefix="score") as pool:
                scores = list(pool.map(self._score, rollouts))
        else:
            scores = [self._score(r) for r in rollouts]
        scored = [PlanScore(score=s, rollout=r) for s, r in zip(scores, rollouts, strict=True)]
        self.last_score_seconds = time.perf_counter() - start
        self.score_seconds += self.last_score_seconds
        self.n_plans += len(rollouts)
        return scored

    def score_rollout(self, rollout):
        """Score episodes already simulated on this engine's objects (e.g. PPO's batch
        episode from ``engine.begin``/``step_knot``/``episodes``): a ScoreResult."""
        start = time.perf_counter()
        score = self._score(rollout)
        self.last_score_seconds = time.perf_counter() - start
        self.score_seconds += self.last_score_seconds
        return score

    def _score(self, rollout):
        fit = rollout.trajectories[self.fit_indices]
        evaluation = rollout.trajectories[self.eval_indices]
        return self.scorer.score(fit, self.fit_labels, evaluation, self.eval_labels)
