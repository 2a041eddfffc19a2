"""CEM's settings, :class:`CEMConfig`: plain data, read and written with Drake's typed YAML.

This module deliberately does not use ``from __future__ import annotations``: Drake's
``yaml_load_typed`` reads the field types from the class, and string annotations are
opaque to it. The algorithm itself is :mod:`cc_drake.planners.cem.algorithm`.
"""

import dataclasses
import math
from typing import Any

from cc_drake.checks import is_int
from cc_drake.episode import ACTION_DIM, HORIZON

__all__ = ["SAMPLERS", "CEMConfig"]

SAMPLERS = ("uniform", "gaussian")


def _check(condition: bool, field: str, value: Any, requirement: str) -> None:
    if not condition:
        raise ValueError(f"CEMConfig.{field} must be {requirement}, got {value!r}")


@dataclasses.dataclass
class CEMConfig:
    """Settings of one CEM search; the defaults are the paper's (docs/design.md#planners).

    n_plans: plans sampled per iteration (P).
    n_iterations: iterations of :meth:`CEM.run`.
    elite_fraction: share of the P plans kept to refit; see :attr:`n_elite`.
    sampler: ``"gaussian"`` (default) or ``"uniform"`` (the original's bounds refit).
    smoothing: gaussian only, weight a of the new elite statistics, in (0, 1].
    init_std: gaussian only, initial std of every entry (mean starts at 0).
    min_std: gaussian only, floor of the std after each refit, so the search never
        collapses; in [0, init_std].
    horizon, action_dim: plan shape, (6, 9) for the TriFinger (docs/design.md#episode).
    seed: seed of the planner's own ``np.random.default_rng``.
    """

    n_plans: int = 5
    n_iterations: int = 100
    elite_fraction: float = 0.4
    sampler: str = "gaussian"
    smoothing: float = 0.7
    init_std: float = 0.5
    min_std: float = 0.1
    horizon: int = HORIZON
    action_dim: int = ACTION_DIM
    seed: int = 0

    def __post_init__(self) -> None:
        self.validate()

    def validate(self) -> None:
        """ValueError naming the field of the first invalid setting (run again after
        a typed-YAML load, which sets the fields after construction)."""
        for field in ("n_plans", "n_iterations", "horizon", "action_dim", "seed"):
            _check(is_int(getattr(self, field)), field, getattr(self, field), "an int")
        _check(self.n_plans >= 2, "n_plans", self.n_plans, ">= 2")
        _check(self.n_iterations >= 1, "n_iterations", self.n_iterations, ">= 1")
        _check(self.horizon >= 1, "horizon", self.horizon, ">= 1")
        _check(self.action_dim >= 1, "action_dim", self.action_dim, ">= 1")
        _check(self.seed >= 0, "seed", self.seed, ">= 0")
        _check(self.sampler in SAMPLERS, "sampler", self.sampler, f"one of {SAMPLERS}")
        for field in ("elite_fraction", "smoothing", "init_std", "min_std"):
            value = getattr(self, field)
            ok = isinstance(value, float | int) and not isinstance(value, bool)
            _check(ok and math.isfinite(value), field, value, "a finite number")
        _check(0 < self.elite_fraction <= 1, "elite_fraction", self.elite_fraction, "in (0, 1]")
        _check(0 < self.smoothing <= 1, "smoothing", self.smoothing, "in (0, 1]")
        _check(self.init_std > 0, "init_std", self.init_std, "> 0")
        _check(0 <= self.min_std <= self.init_std, "min_std", self.min_std, "in [0, init_std]")

    @property
    def n_elite(self) -> int:
        """Elites per iteration: round(elite_fraction * n_plans), half up, in [2, n_plans].

        >>> CEMConfig().n_elite, CEMConfig(n_plans=5, elite_fraction=0.1).n_elite
        (2, 2)
        """
        return min(self.n_plans, max(2, math.floor(self.elite_fraction * self.n_plans + 0.5)))

    @property
    def plan_shape(self) -> tuple[int, int]:
        """(horizon, action_dim)."""
        return (self.horizon, self.action_dim)
