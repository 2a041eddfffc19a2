"""A synthetic simulator for the plan tree: no Drake, trajectories monotone in a factor.

:class:`SyntheticEngines` has the shape of :func:`cc_drake.estimation.rollout_engines`
(``factor_sets -> engine``; ``engine.run(plans) -> [result]``), so a tree can be built,
saved and evaluated in milliseconds (tests, examples). Under a plan, cube ``i`` slides
along x by ``reach(plan) * (1 - u_i)`` metres over the episode, where ``u_i`` in [0, 1]
is its factor's position in the factor's full range: a plan that pushes harder
(larger ``reach``) separates values better, as in the real scene a push separates
masses. ``reach(plan) = 0.02 + 0.08 * (plan[0, 0] + 1) / 2`` (m).

>>> import numpy as np
>>> from cc_drake import Factors
>>> with SyntheticEngines()([Factors(mass=0.01), Factors(mass=0.5)]) as engine:
...     result = engine.run(np.ones((6, 9)))[0]
>>> np.round(result.trajectories[:, -1, 0], 3).tolist()
[0.1, 0.0]
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cc_drake.episode import NUM_FRAMES
from cc_drake.factors import FACTOR_RANGES

__all__ = ["SyntheticEngines", "SyntheticResult"]


@dataclass(frozen=True)
class SyntheticResult:
    """Like :class:`cc_drake.rollout.RolloutResult`: trajectories (N, 198, 3), failures."""

    trajectories: np.ndarray
    failures: tuple

    @property
    def num_failed(self) -> int:
        return sum(f is not None for f in self.failures)


class _Engine:
    def __init__(self, factor_sets, factor: str, counter: list[int]):
        low, high = FACTOR_RANGES[factor]
        self.u = np.array([(getattr(f, factor) - low) / (high - low) for f in factor_sets])
        self.factor_sets = list(factor_sets)
        self.counter = counter

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        pass

    def __len__(self) -> int:
        return len(self.factor_sets)

    def run(self, plans) -> list[SyntheticResult]:
        plans = np.asarray(plans, dtype=float).reshape(-1, 6, 9)
        time = np.linspace(1.0 / NUM_FRAMES, 1.0, NUM_FRAMES)
        results = []
        for plan in plans:
            reach = 0.02 + 0.08 * (plan[0, 0] + 1.0) / 2.0
            x = reach * (1.0 - self.u)[:, None] * time[None, :]
            trajectories = np.zeros((len(self.u), NUM_FRAMES, 3))
            trajectories[:, :, 0] = x
            trajectories[:, :, 2] = 0.0375
            results.append(SyntheticResult(trajectories, (None,) * len(self.u)))
        self.counter[0] += len(plans) * len(self.u)
        return results


class SyntheticEngines:
    """``factor_sets -> engine`` over the synthetic simulator of ``factor``;
    ``episodes``: episodes simulated so far by all its engines."""

    def __init__(self, factor: str = "mass"):
        self.factor = factor
        self._counter = [0]

    @property
    def episodes(self) -> int:
        return self._counter[0]

    def __call__(self, factor_sets):
        return _Engine(factor_sets, self.factor, self._counter)
