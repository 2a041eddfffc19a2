"""Planners that search plans against an objective; they never build a Drake diagram.

One folder per planner, each with its settings (``config``), the search itself
(``algorithm``) and the adapter that the experiment runner drives (``adapter``), and
beside them :mod:`cc_drake.planners.protocol`, what the runner gives a planner and gets
back:

- :mod:`cc_drake.planners.cem`: :class:`CEM` (with :class:`CEMConfig`,
  :class:`CEMResult`, :class:`IterationRecord`), the cross-entropy method over (6, 9)
  plans, numpy only; :class:`CEMPlanner` runs it for the runner.
- :mod:`cc_drake.planners.random`: :class:`RandomSearch`, the control for CEM, on CEM's
  config; :class:`RandomPlanner` runs it for the runner.
- :mod:`cc_drake.planners.ppo`: ``PPOConfig``, ``PPO_PRESETS``, ``ppo_preset``, PPO's
  settings and named presets (plain data: no torch); ``PPO`` (torch and
  stable-baselines3) and its runner adapters ``PPOPlanner`` and ``FrozenPPOPlanner``
  (PPO without updates, the control). All loaded lazily on first use, so importing this
  package never imports torch.

Names: the algorithm is named for itself (``CEM``, ``RandomSearch``, ``PPO``), its
settings ``<X>Config`` and the runner's adapter ``<X>Planner``.
"""

from cc_drake.planners.cem import CEM, CEMConfig, CEMPlanner, CEMResult, IterationRecord
from cc_drake.planners.protocol import (
    ITERATION_COLUMNS,
    IterationRow,
    Planner,
    SearchOutcome,
    SearchProblem,
)
from cc_drake.planners.random import RandomPlanner, RandomSearch

# PPO names stay out of __all__: a star import must not pull torch in.
__all__ = [
    "CEM",
    "ITERATION_COLUMNS",
    "CEMConfig",
    "CEMPlanner",
    "CEMResult",
    "IterationRecord",
    "IterationRow",
    "Planner",
    "RandomPlanner",
    "RandomSearch",
    "SearchOutcome",
    "SearchProblem",
]

_LAZY = {
    "PPOConfig": "cc_drake.planners.ppo.config",
    "PPO_PRESETS": "cc_drake.planners.ppo.config",
    "ppo_preset": "cc_drake.planners.ppo.config",
    "PPO": "cc_drake.planners.ppo.algorithm",
    "PPOPlanner": "cc_drake.planners.ppo.adapter",
    "FrozenPPOPlanner": "cc_drake.planners.ppo.adapter",
}


def __getattr__(name: str):
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'cc_drake.planners' has no attribute {name!r}")
