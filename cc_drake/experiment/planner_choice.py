"""The planner of an experiment config, behind the runner's
:class:`~cc_drake.planners.protocol.Planner` interface: CEM, PPO, and their controls,
random search and PPO without updates."""

from __future__ import annotations

from cc_drake.planners.cem.adapter import CEMPlanner
from cc_drake.planners.protocol import Planner
from cc_drake.planners.random.adapter import RandomPlanner

__all__ = ["make_planner"]


def make_planner(config) -> Planner:
    """The planner of an :class:`~cc_drake.experiment.config.ExperimentConfig`:
    :class:`~cc_drake.planners.cem.adapter.CEMPlanner` ("cem") or
    :class:`~cc_drake.planners.random.adapter.RandomPlanner` ("random") on
    ``config.cem``;
    :class:`~cc_drake.planners.ppo.adapter.PPOPlanner` ("ppo") or
    :class:`~cc_drake.planners.ppo.adapter.FrozenPPOPlanner` ("ppo-frozen") on
    ``config.ppo``.

    Raises ValueError for an unknown planner, or for a PPO planner while its dependencies
    (torch, stable-baselines3: the ``rl`` extra) are missing.
    """
    if config.planner == "cem":
        return CEMPlanner(config.cem)
    if config.planner == "random":
        return RandomPlanner(config.cem)
    if config.planner not in ("ppo", "ppo-frozen"):
        raise ValueError(f"planner {config.planner!r} is unknown; choose one of cem, ppo, "
                         "random, ppo-frozen")
    try:
        from cc_drake.planners.ppo.adapter import FrozenPPOPlanner, PPOPlanner
    except ModuleNotFoundError as error:
        raise ValueError(
            f"planner {config.planner!r} needs the module {error.name!r}: install the RL "
            "extras (pip install 'cc-drake[rl]', torch CPU build first)"
        ) from None
    if config.planner == "ppo-frozen":
        return FrozenPPOPlanner(config.ppo)
    return PPOPlanner(config.ppo)
