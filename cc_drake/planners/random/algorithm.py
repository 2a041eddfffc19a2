"""Random search: the control that tells what CEM's refit buys (``--planner random``).

Every iteration draws ``n_plans`` plans uniformly in [-1, 1] (each of the 6 x 9 entries
independently), exactly CEM's ``"uniform"`` sampler before its first refit, and never
refits: the distribution stays U[-1, 1] for the whole budget. The result is the best
plan over all iterations with its scores, as CEM's. With the same :class:`CEMConfig`
(n_plans x n_iterations) it evaluates as many plans as CEM, so a results table compares
the two at equal simulation budget.

:class:`RandomSearch` is :class:`~cc_drake.planners.cem.algorithm.CEM` with the uniform sampler
and no refit: the same ask/tell interface, records and JSON state (``state_dict``), so
a resumed search draws the same plans as an uninterrupted one. An iteration record's
``elite_rewards`` are the batch's best ``n_elite`` rewards (kept for the same
``iterations.csv`` columns; nothing is fitted to them).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from cc_drake.planners.cem.algorithm import CEM
from cc_drake.planners.cem.config import CEMConfig

__all__ = ["RandomSearch", "random_search_config"]


def random_search_config(config: CEMConfig) -> CEMConfig:
    """``config`` with the uniform sampler (the only one random search uses); the
    budget, plan shape and seed are kept.

    >>> random_search_config(CEMConfig(n_plans=5, n_iterations=10)).sampler
    'uniform'
    """
    return dataclasses.replace(config, sampler="uniform")


class RandomSearch(CEM):
    """Uniform random plans, ``n_plans`` per iteration, the best one kept.

    >>> search = RandomSearch(CEMConfig(n_plans=4, n_iterations=3, horizon=2, action_dim=3))
    >>> result = search.run(lambda plans: -np.abs(plans).sum(axis=(1, 2)))
    >>> search.distribution["low"].min(), search.distribution["high"].max()
    (np.float64(-1.0), np.float64(1.0))
    >>> len(result.history), result.best_plan.shape
    (3, (2, 3))
    """

    def __init__(self, config: CEMConfig) -> None:
        super().__init__(random_search_config(config))

    def _refit(self, elites: np.ndarray) -> None:
        """Nothing: every batch is drawn from U[-1, 1]."""
