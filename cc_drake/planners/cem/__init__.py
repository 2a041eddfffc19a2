"""CEM: its settings (:mod:`~cc_drake.planners.cem.config`), the cross-entropy method
itself (:mod:`~cc_drake.planners.cem.algorithm`) and its adapter for the experiment
runner (:mod:`~cc_drake.planners.cem.adapter`); numpy only."""

from cc_drake.planners.cem.adapter import CEMPlanner
from cc_drake.planners.cem.algorithm import CEM, CEMResult, IterationRecord
from cc_drake.planners.cem.config import CEMConfig

__all__ = ["CEM", "CEMConfig", "CEMPlanner", "CEMResult", "IterationRecord"]
