"""Reinforcement learning on Causal Curiosity: a gymnasium environment over a batch.

- :class:`CausalCuriosityEnv`: one step = one knot, the same 9-D action for every object
  of the batch, the shared reward R at the 6th knot (docs/design.md#planners). Imports gymnasium, not torch.
- :class:`ScorerReward`: the default reward, the scorer's R on (fit, evaluation) parts.
- :func:`cube_features`, :func:`batch_observation`, :func:`knot_observation`: the
  observations ("batch" and "knot"), for reuse.
- Importing this package registers the environment with gymnasium as
  ``cc_drake/CausalCuriosity-v0``: ``gymnasium.make("cc_drake/CausalCuriosity-v0",
  factor="mass")`` (:mod:`cc_drake.rl.registration`, which also says what SB3's
  ``n_steps`` costs here).

The PPO planner built on it is :class:`cc_drake.planners.ppo.algorithm.PPO`;
:mod:`cc_drake.planners.ppo.adapter` plugs it into the experiment runner (it imports
torch, so it is not imported here). See docs/ppo.md.
"""

from cc_drake.rl.env import (
    FEATURES,
    OBSERVATION_DIM,
    OBSERVATIONS,
    STATISTICS,
    CausalCuriosityEnv,
    ScorerReward,
    batch_observation,
    cube_features,
    knot_observation,
)
from cc_drake.rl.registration import ENV_ID, make_causal_curiosity_env, register

register()

__all__ = [
    "ENV_ID",
    "FEATURES",
    "OBSERVATION_DIM",
    "OBSERVATIONS",
    "STATISTICS",
    "CausalCuriosityEnv",
    "ScorerReward",
    "batch_observation",
    "cube_features",
    "knot_observation",
    "make_causal_curiosity_env",
    "register",
]
