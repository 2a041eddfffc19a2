"""Random search, the control for CEM: the search (:mod:`~cc_drake.planners.random.algorithm`)
and its adapter for the experiment runner (:mod:`~cc_drake.planners.random.adapter`).
It has no settings of its own: it reads CEM's (:class:`~cc_drake.planners.cem.CEMConfig`,
the ``cem:`` section of an experiment config), so that both spend the same budget."""

from cc_drake.planners.random.adapter import RandomPlanner
from cc_drake.planners.random.algorithm import RandomSearch

__all__ = ["RandomPlanner", "RandomSearch"]
