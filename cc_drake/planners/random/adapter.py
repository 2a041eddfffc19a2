"""Random search (:mod:`cc_drake.planners.random.algorithm`) as a planner of the experiment
runner (``cc-drake experiment --planner random``): the control for CEM.

It reads CEM's section of the config (``cem.n_plans`` x ``cem.n_iterations``: the same
number of plans as CEM, drawn uniformly in [-1, 1]; CEM's sampler settings are unused),
checkpoints after every iteration as CEM does (``{"random": RandomSearch.state_dict()}``)
and reports the best plan on the fit + eval objects; the runner tests it on the test set
exactly as CEM's. The seed folder holds the same files as CEM's.
"""

from __future__ import annotations

from cc_drake.planners.cem.adapter import CEMPlanner
from cc_drake.planners.random.algorithm import RandomSearch

__all__ = ["RandomPlanner"]


class RandomPlanner(CEMPlanner):
    """The runner's random search: ``search(problem, *, checkpoint, callback)``.

    config: a :class:`~cc_drake.planners.cem.config.CEMConfig` (its budget and plan shape; the
    seed is replaced by the problem's).
    """

    name = "random"
    state_key = "random"
    search_class = RandomSearch
