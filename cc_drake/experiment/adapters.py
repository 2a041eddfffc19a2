"""The planner of an experiment config: CEM or PPO, each behind the runner's
:class:`~cc_drake.experiment.protocol.Planner` interface."""

from __future__ import annotations

from cc_drake.experiment.cem_planner import CEMPlanner
from cc_drake.experiment.protocol import Planner

__all__ = ["make_planner"]


def make_planner(config) -> Planner:
    """The planner of an :class:`~cc_drake.experiment.config.ExperimentConfig`:
    :class:`~cc_drake.experiment.cem_planner.CEMPlanner` on ``config.cem`` or
    :class:`~cc_drake.experiment.ppo_planner.PPOExperimentPlanner` on ``config.ppo``.

    Raises ValueError for an unknown planner, or for "ppo" while its dependencies (torch,
    stable-baselines3: the ``rl`` extra) are missing.
    """
    if config.planner == "cem":
        return CEMPlanner(config.cem)
    if config.planner != "ppo":
        raise ValueError(f"planner {config.planner!r} is unknown; choose one of cem, ppo")
    try:
        from cc_drake.experiment.ppo_planner import PPOExperimentPlanner
    except ModuleNotFoundError as error:
        raise ValueError(
            f"planner 'ppo' needs the module {error.name!r}: install the RL extras "
            "(pip install 'cc-drake[rl]', torch CPU build first)"
        ) from None
    return PPOExperimentPlanner(config.ppo)
