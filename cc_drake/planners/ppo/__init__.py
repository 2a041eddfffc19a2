"""PPO: its settings and presets (:mod:`~cc_drake.planners.ppo.config`, plain data, no
torch), the search itself (:mod:`~cc_drake.planners.ppo.algorithm`, stable-baselines3)
and its adapter for the experiment runner (:mod:`~cc_drake.planners.ppo.adapter`).

Only the settings are imported here, so that an experiment config can hold them without
importing torch; import the algorithm and the adapter from their modules (or lazily from
:mod:`cc_drake.planners`).
"""

from cc_drake.planners.ppo.config import PPO_PRESETS, PPOConfig, ppo_preset

__all__ = ["PPO_PRESETS", "PPOConfig", "ppo_preset"]
