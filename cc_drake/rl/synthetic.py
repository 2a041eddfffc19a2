"""A Drake-free stand-in for the rollout engine, with an objective whose best plan is known.

For testing and measuring planners in seconds: :class:`SyntheticEngine` has the
knot-by-knot interface of :class:`cc_drake.rollout.RolloutEngine` (``begin``,
``step_knot``, ``episodes``, ``run``) that :class:`cc_drake.rl.CausalCuriosityEnv` and
the experiment's PPO adapter use, and :class:`QuadraticObjective` scores the plan an
episode ran: R = 1 − mean((plan − best)²) / mean(best²), so R(best) = 1 and the
all-zero plan (the mid-range pose, which never touches the cube in the real scene)
scores 0. The cubes "move" with the actions, so the "batch" observation varies too.
"""

from __future__ import annotations

import dataclasses
from types import SimpleNamespace
from typing import Any

import numpy as np

from cc_drake.episode import (
    ACTION_DIM,
    CUBE_POSITION,
    CUBE_STATE_SIZE,
    CUBE_VELOCITY,
    FRAMES_PER_KNOT,
    HORIZON,
    NUM_FRAMES,
)

__all__ = ["QuadraticObjective", "SyntheticEngine", "SyntheticResult", "known_best_plan"]


def known_best_plan(seed: int = 0, amplitude: float = 0.5) -> np.ndarray:
    """(6, 9) a fixed plan away from zero: entries ±amplitude, signs drawn from ``seed``.

    >>> plan = known_best_plan()
    >>> plan.shape, sorted(set(np.abs(plan).ravel().tolist()))
    ((6, 9), [0.5])
    """
    signs = np.random.default_rng(seed).choice([-1.0, 1.0], size=(HORIZON, ACTION_DIM))
    return amplitude * signs


@dataclasses.dataclass(frozen=True)
class SyntheticResult:
    """The episodes of one plan, shaped like :class:`cc_drake.rollout.RolloutResult`.

    plan: (6, 9) the actions run. trajectories: (N, 198, 3) cube positions, m.
    failures: N entries, all None.
    """

    plan: np.ndarray
    trajectories: np.ndarray
    failures: tuple

    @property
    def num_failed(self) -> int:
        return 0


class SyntheticEngine:
    """``n_objects`` fake cubes; object i moves by ``gains[i]`` x the mean action, per knot.

    Sizes (``factor_sets[i].size``, m) are 0.05, as in the default scene.
    """

    def __init__(self, n_objects: int = 4, *, seed: int = 0):
        self.factor_sets = [SimpleNamespace(size=0.05) for _ in range(n_objects)]
        self.gains = np.random.default_rng(seed).uniform(0.005, 0.02, n_objects)
        self.backend, self.workers = "serial", 1
        self._plan = np.full((HORIZON, ACTION_DIM), np.nan)

    def __len__(self) -> int:
        return len(self.factor_sets)

    def __enter__(self) -> SyntheticEngine:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def close(self) -> None:
        pass

    def begin(self) -> None:
        self._plan = np.full((HORIZON, ACTION_DIM), np.nan)

    def _Positions(self, knots: int) -> np.ndarray:
        """(N, 3) cube positions after ``knots`` knots of the current plan."""
        drive = np.nansum(self._plan[:knots, :3], axis=0) if knots else np.zeros(3)
        return np.outer(self.gains, drive) + np.array([0.0, 0.0, 0.025])

    def step_knot(self, knot: int, action) -> np.ndarray:
        """(N, 13) cube states after knot ``knot`` (identity orientation, moving)."""
        self._plan[knot] = np.asarray(action, dtype=float)
        states = np.zeros((len(self), CUBE_STATE_SIZE))
        states[:, 0] = 1.0
        states[:, CUBE_POSITION] = self._Positions(knot + 1)
        states[:, CUBE_VELOCITY] = np.outer(self.gains, self._plan[knot, :3])
        return states

    def episodes(self) -> SyntheticResult:
        """The episode run since :meth:`begin` (positions held constant within a knot)."""
        frames = [self._Positions(k // FRAMES_PER_KNOT + 1) for k in range(NUM_FRAMES)]
        return SyntheticResult(self._plan.copy(), np.stack(frames, axis=1),
                               (None,) * len(self))

    def run(self, plans) -> list[SyntheticResult]:
        """Each (6, 9) plan of a (P, 6, 9) batch (or one plan) run knot by knot."""
        results = []
        for plan in np.asarray(plans, dtype=float).reshape(-1, HORIZON, ACTION_DIM):
            self.begin()
            for knot in range(HORIZON):
                self.step_knot(knot, plan[knot])
            results.append(self.episodes())
        return results


class QuadraticObjective:
    """R(plan) = 1 − mean((plan − best)²) / mean(best²), the run plan's reward.

    Callable on a result, as the env's ``reward_fn`` (-> (R, info)); ``score_rollout``
    gives a score with ``reward``, ``f1`` (R), ``silhouette`` (0) and ``degenerate``
    (None), as the experiment objective's does.

    >>> objective = QuadraticObjective(known_best_plan())
    >>> float(objective.reward(known_best_plan())), float(objective.reward(np.zeros((6, 9))))
    (1.0, 0.0)
    """

    def __init__(self, best_plan: np.ndarray):
        self.best_plan = np.asarray(best_plan, dtype=float)
        self.sim_seconds = 0.0

    def reward(self, plan: np.ndarray) -> float:
        error = np.mean((np.asarray(plan) - self.best_plan) ** 2)
        return float(1.0 - error / np.mean(self.best_plan**2))

    def score_rollout(self, result) -> Any:
        reward = self.reward(result.plan)
        return SimpleNamespace(reward=reward, f1=reward, silhouette=0.0, degenerate=None)

    def __call__(self, result) -> tuple[float, dict[str, Any]]:
        score = self.score_rollout(result)
        return score.reward, {"f1": score.f1, "silhouette": score.silhouette,
                              "degenerate": score.degenerate}
