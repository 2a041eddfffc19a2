"""Planners that search plans against an objective; they never build a Drake diagram.

- :class:`CEM` (with :class:`CEMConfig`, :class:`CEMResult`, :class:`IterationRecord`):
  the cross-entropy method over (6, 9) plans, numpy only.
- ``PPOConfig``, ``PPO_PRESETS``, ``ppo_preset``: PPO's settings and named presets, from
  :mod:`cc_drake.planners.ppo_config` (plain data: no torch); ``PPOPlanner`` from
  :mod:`cc_drake.planners.ppo` (torch and stable-baselines3). All loaded lazily on first
  use, so importing this package never imports torch.
"""

from cc_drake.planners.cem import CEM, CEMConfig, CEMResult, IterationRecord

# PPO names stay out of __all__: a star import must not pull torch in.
__all__ = ["CEM", "CEMConfig", "CEMResult", "IterationRecord"]

_LAZY = {
    "PPOConfig": "cc_drake.planners.ppo_config",
    "PPO_PRESETS": "cc_drake.planners.ppo_config",
    "ppo_preset": "cc_drake.planners.ppo_config",
    "PPOPlanner": "cc_drake.planners.ppo",
}


def __getattr__(name: str):
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'cc_drake.planners' has no attribute {name!r}")
