"""Experiments: the paper's research questions RQ1-RQ5 run end to end (SPEC §6, §7, §10).

- :class:`ExperimentConfig`, :func:`resolve_config`, :data:`PROFILES`: what to run.
- :func:`run_experiment`: cells x seeds -> search -> test scores -> the results folder.
- :class:`PlanObjective`: plans -> rollouts on fit + eval objects -> rewards.
- :class:`Planner`, :class:`SearchProblem`, :class:`SearchOutcome`,
  :class:`IterationRow`: the interface a planner implements to plug in
  (:class:`CEMPlanner`; PPO through ``cc_drake.planners.ppo.experiment_planner``).

See ``docs/experiments.md``.
"""

from cc_drake.experiment.cem_planner import CEMPlanner
from cc_drake.experiment.checkpoint import CheckpointStore
from cc_drake.experiment.config import (
    PLANNERS,
    PROFILES,
    ExperimentConfig,
    ObjectSettings,
    PPOSettings,
    ScorerSettings,
    SearchSettings,
    derived_seeds,
    resolve_config,
)
from cc_drake.experiment.objective import PlanObjective
from cc_drake.experiment.protocol import (
    ITERATION_COLUMNS,
    IterationRow,
    Planner,
    SearchOutcome,
    SearchProblem,
    make_planner,
)
from cc_drake.experiment.runner import ExperimentReport, WorkItem, run_experiment

__all__ = [
    "ITERATION_COLUMNS",
    "PLANNERS",
    "PROFILES",
    "CEMPlanner",
    "CheckpointStore",
    "ExperimentConfig",
    "ExperimentReport",
    "IterationRow",
    "ObjectSettings",
    "PPOSettings",
    "PlanObjective",
    "Planner",
    "ScorerSettings",
    "SearchOutcome",
    "SearchProblem",
    "SearchSettings",
    "WorkItem",
    "derived_seeds",
    "make_planner",
    "resolve_config",
    "run_experiment",
]

