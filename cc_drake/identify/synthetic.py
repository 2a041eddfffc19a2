"""A synthetic simulator with a known posterior, for testing the identifier without Drake.

Each push of a cube observes its five factors' positions in their ranges, u in [0, 1]^5,
with Gaussian noise of standard deviation :data:`NOISE`, drawn afresh per cube and push
(seeded by the cube's values and the plan, so a rerun gives the same episodes). The
cube rests at p_WC = 0.1 m * (u_0 + e_0, u_1 + e_1, u_2 + e_2), the first two joint
angles read u_3 + e_3 and u_4 + e_4 (rad), everything else is zero. Under the uniform
prior the posterior of u_i given K pushes is a Gaussian of mean the K readings' mean and
standard deviation NOISE / sqrt(K), truncated to [0, 1].

:class:`SyntheticEngines` has the shape of :func:`cc_drake.identify.default_engines`
(``factor_sets -> engine``; ``engine.run(plans) -> [result]``).
"""

from __future__ import annotations

import zlib
from dataclasses import dataclass

import numpy as np

from cc_drake.episode import NUM_FRAMES
from cc_drake.factors import FACTOR_NAMES

__all__ = ["NOISE", "SyntheticEngines", "SyntheticResult"]

NOISE = 0.05
"""The standard deviation of one push's reading of u."""
_SCALE = 0.1
"""Metres of cube position per unit of u."""


@dataclass(frozen=True)
class SyntheticResult:
    """Like :class:`cc_drake.rollout.RolloutResult`."""

    trajectories: np.ndarray
    failures: tuple
    cube_states: np.ndarray
    robot_states: np.ndarray

    @property
    def num_failed(self) -> int:
        return sum(f is not None for f in self.failures)


class _Engine:
    def __init__(self, factor_sets, counter: list[int]):
        from cc_drake.identify.simulate import to_unit

        self.values = np.array([[getattr(f, n) for n in FACTOR_NAMES] for f in factor_sets])
        self.unit = to_unit(self.values)
        self.counter = counter

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        pass

    def __len__(self) -> int:
        return len(self.values)

    def run(self, plans) -> list[SyntheticResult]:
        plans = np.asarray(plans, dtype=float).reshape(-1, 6, 9)
        results = []
        for plan in plans:
            readings = np.array([self.unit[i] + NOISE * _noise(self.values[i], plan)
                                 for i in range(len(self.unit))])
            cube = np.zeros((len(self.unit), NUM_FRAMES, 13))
            cube[:, :, 0] = 1.0
            cube[:, :, 4:7] = _SCALE * readings[:, None, :3]
            robot = np.zeros((len(self.unit), NUM_FRAMES, 18))
            robot[:, :, 0:2] = readings[:, None, 3:5]
            results.append(SyntheticResult(cube[:, :, 4:7].copy(), (None,) * len(self.unit),
                                           cube, robot))
        self.counter[0] += len(plans) * len(self.unit)
        return results


def _noise(values: np.ndarray, plan: np.ndarray) -> np.ndarray:
    key = zlib.crc32(np.ascontiguousarray(values).tobytes() + np.ascontiguousarray(plan).tobytes())
    return np.random.default_rng(key).standard_normal(len(FACTOR_NAMES))


class SyntheticEngines:
    """``factor_sets -> engine`` over the synthetic simulator; ``episodes``: episodes
    simulated so far by all its engines."""

    def __init__(self):
        self._counter = [0]

    @property
    def episodes(self) -> int:
        return self._counter[0]

    def __call__(self, factor_sets):
        return _Engine(factor_sets, self._counter)
