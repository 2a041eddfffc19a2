"""CEM (:mod:`cc_drake.planners.cem.algorithm`) as a planner of the experiment runner.

Each iteration: ask a batch of plans, evaluate it with the problem's objective (one
engine call on fit + eval objects), tell CEM the rewards and the info (f1, silhouette, n_failed),
then checkpoint ``CEM.state_dict()`` and the iteration's row. The CEM state holds its
generator state and the distribution, so a resumed search draws the same plans as an
uninterrupted one and ends with a bitwise-identical best plan.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from cc_drake.planners.cem.algorithm import CEM
from cc_drake.planners.cem.config import CEMConfig
from cc_drake.planners.protocol import Checkpoint, IterationRow, SearchOutcome, SearchProblem

__all__ = ["CEMPlanner"]


class CEMPlanner:
    """The runner's CEM: ``search(problem, *, checkpoint, callback)``.

    config: :class:`~cc_drake.planners.cem.config.CEMConfig`; its seed is replaced by the problem's
    (derived per cell and seed).
    """

    name = "cem"
    state_key = "cem"
    """The key of the search's state in ``checkpoint.json``."""
    search_class = CEM
    """What searches: :class:`~cc_drake.planners.cem.algorithm.CEM`, or a subclass with its
    interface."""

    def __init__(self, config: CEMConfig):
        self.base_config = config
        self.n_iterations = int(config.n_iterations)

    def config(self, seed: int) -> CEMConfig:
        """The CEMConfig of one cell and seed."""
        return dataclasses.replace(self.base_config, seed=int(seed))

    def _restore(self, state: Mapping[str, Any] | None, seed: int) -> CEM:
        config = self.config(seed)
        if state is None:
            return self.search_class(config)
        if self.state_key not in state:
            raise ValueError(f"its state has no {self.state_key!r} entry")
        return self.search_class.from_state_dict(config, state[self.state_key])

    def check_state(self, state: Mapping[str, Any], *, seed: int) -> None:
        """ValueError unless ``state`` restores a CEM with this config and seed."""
        self._restore(state, seed)

    def search(
        self,
        problem: SearchProblem,
        *,
        checkpoint: Checkpoint,
        callback: Callable[[IterationRow], None] | None = None,
    ) -> SearchOutcome:
        """Run (or resume) CEM to ``n_iterations``; the best plan of all iterations."""
        try:
            cem = self._restore(checkpoint.load(), problem.seed)
        except ValueError as error:
            raise checkpoint.fail(str(error)) from None
        if cem.iteration != len(checkpoint.rows):
            raise checkpoint.fail(
                f"its CEM state is at iteration {cem.iteration} but it has "
                f"{len(checkpoint.rows)} rows"
            )
        objective = problem.objective
        while not cem.done:
            start = time.perf_counter()
            plans = cem.ask()
            rewards, info = objective(plans)
            record = cem.tell(plans, rewards, info)
            row = IterationRow(
                iteration=record.iteration,
                best_reward=record.best_reward,
                mean_reward=record.mean_reward,
                elite_rewards=record.elite_rewards,
                f1=record.best_info.get("f1", math.nan),
                silhouette=record.best_info.get("silhouette", math.nan),
                best_so_far=record.best_so_far,
                n_failed=int(np.sum(info["n_failed"])),
                seconds=time.perf_counter() - start,
                sim_seconds=objective.last_sim_seconds,
                score_seconds=objective.last_score_seconds,
            )
            checkpoint.save({self.state_key: cem.state_dict()}, row)
            if callback is not None:
                callback(row)
        result = cem.result()
        if result.best_plan is None:
            raise RuntimeError(f"{problem.cell}: {self.name} found no plan with a finite reward")
        return SearchOutcome(
            best_plan=result.best_plan,
            best_reward=result.best_reward,
            best_info=result.best_info,
            best_iteration=result.best_iteration,
            rows=list(checkpoint.rows),
        )
