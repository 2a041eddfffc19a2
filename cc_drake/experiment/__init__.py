"""Experiments: the paper's research questions RQ1-RQ5 run end to end (docs/design.md#scoring, #planners, #interfaces).

- :class:`ExperimentConfig` (typed YAML), :func:`profile_config`, :func:`resolve_config`,
  :func:`load_config`: what to run.
- :func:`run_experiment`: cells x seeds -> search -> test scores -> the results folder;
  :func:`run_seed` one of them (:class:`WorkItem`).
- :class:`PlanObjective`: plans -> rollouts on fit + eval objects -> rewards.
- :func:`make_planner`: the planner of a config (:mod:`cc_drake.planners`: the planners
  and the :class:`~cc_drake.planners.protocol.Planner` interface the runner drives them
  by); :class:`CheckpointStore`: where a planner keeps its state for one cell and seed.

See ``docs/experiments.md``.
"""

from cc_drake.experiment.checkpoint import CheckpointStore
from cc_drake.experiment.config import (
    PLANNERS,
    PROFILES,
    ExperimentConfig,
    derived_seeds,
    load_config,
    profile_config,
    resolve_config,
)
from cc_drake.experiment.objective import PlanObjective
from cc_drake.experiment.planner_choice import make_planner
from cc_drake.experiment.runner import ExperimentReport, run_experiment
from cc_drake.experiment.seed_job import WorkItem, run_seed

__all__ = [
    "PLANNERS",
    "PROFILES",
    "CheckpointStore",
    "ExperimentConfig",
    "ExperimentReport",
    "PlanObjective",
    "WorkItem",
    "derived_seeds",
    "load_config",
    "make_planner",
    "profile_config",
    "resolve_config",
    "run_experiment",
    "run_seed",
]
