"""A gymnasium environment over a batch of parameter-varied scenes (docs/design.md#episode to #planners).

One episode runs one plan, knot by knot, on every object of the batch (one
Drake diagram per object, held by a :class:`cc_drake.rollout.RolloutEngine`):
the agent picks the 9 joint targets of a knot, the same action goes to every
object for 33 frames (132 ms), and after the 6th knot the batch's trajectories
are scored. The reward is shared and sparse: 0 for knots 1–5, then the scorer's
R = C + k·S (the fit part of the batch fits q_M, the evaluation part is
scored). A failed episode or a degenerate clustering gives the scorer's defined
worst reward (−k), never an exception.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from typing import Any

import gymnasium as gym
import numpy as np

from cc_drake.episode import (
    ACTION_DIM,
    CUBE_ANGULAR_VELOCITY,
    CUBE_POSITION,
    CUBE_QUATERNION,
    CUBE_VELOCITY,
    HORIZON,
)

FEATURES = ("dx", "dy", "dz", "yaw", "tilt", "speed", "spin")
"""Per-object features, in observation order (see :class:`CausalCuriosityEnv`)."""
STATISTICS = ("mean", "std", "min", "max")
"""Statistics across the batch, in observation order."""
OBSERVATION_DIM = (HORIZON + 1) + 1 + len(STATISTICS) * len(FEATURES)
"""36: knot one-hot (7), failed fraction (1), 4 statistics x 7 features."""
OBSERVATIONS = {"batch": OBSERVATION_DIM, "knot": HORIZON + 1}
"""Observation modes and their sizes: the batch's statistics (36), or the knot one-hot
only (7), which makes any policy an open-loop plan distribution."""
OBSERVATION_BOUND = 10.0
"""Every observation entry is clipped to [−10, 10]."""
POSITION_SCALE = 10.0
"""Displacements are observed in decimetres (m x 10)."""
SPIN_SCALE = 0.1
"""Angular speed is observed in units of 10 rad/s."""

RewardFn = Callable[[Any], tuple[float, dict[str, Any]]]
"""result (a :class:`cc_drake.rollout.RolloutResult`) -> (reward, info)."""


def _check_labels(labels, name: str, minimum: int) -> np.ndarray:
    z = np.asarray(labels)
    if z.ndim != 1 or z.size < minimum or z.dtype.kind not in "biu":
        raise ValueError(f"{name}: must be a 1-D integer array of >= {minimum} labels, got {z!r}")
    if set(np.unique(z).tolist()) != {0, 1}:
        raise ValueError(f"{name}: must be 0/1 with both groups present, got {np.unique(z)}")
    return z.astype(np.int64)


class ScorerReward:
    """The reward of one batch episode: the scorer's R on (fit, evaluation) parts.

    Args:
        scorer: a :class:`cc_drake.scoring.Scorer`.
        fit_labels: (N_fit,) groups 0/1 of the first N_fit objects of the batch
            (both groups, N_fit >= 2).
        eval_labels: (N_eval,) groups of the next N_eval objects (both groups,
            N_eval >= 3: the silhouette needs it).

    Calling it on a result over N_fit + N_eval episodes returns
    ``(r, {"f1": C, "silhouette": S, "degenerate": reason or None})``.
    """

    def __init__(self, scorer, fit_labels, eval_labels):
        self.scorer = scorer
        self.fit_labels = _check_labels(fit_labels, "fit_labels", 2)
        self.eval_labels = _check_labels(eval_labels, "eval_labels", 3)

    @property
    def batch_size(self) -> int:
        return self.fit_labels.size + self.eval_labels.size

    def __call__(self, result) -> tuple[float, dict[str, Any]]:
        n_fit = self.fit_labels.size
        trajectories = result.trajectories
        score = self.scorer.score(
            trajectories[:n_fit], self.fit_labels, trajectories[n_fit:], self.eval_labels
        )
        return float(score.reward), {"f1": score.f1, "silhouette": score.silhouette, "degenerate": score.degenerate}


def _quaternion_angles(quaternions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Yaw (rad, in (−π, π]) and tilt (rad, in [0, π]) of (n, 4) unit quaternions wxyz.

    Yaw is the rotation of the cube's x axis about world z from the start
    orientation (identity); tilt is the angle between the cube's z axis and
    world z.

    >>> q = np.array([[np.cos(0.25), 0.0, 0.0, np.sin(0.25)], [np.cos(0.5), np.sin(0.5), 0, 0]])
    >>> np.round(_quaternion_angles(q), 6).tolist()
    [[0.5, 0.0], [0.0, 1.0]]
    """
    w, x, y, z = quaternions.T
    yaw = np.arctan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    tilt = np.arccos(np.clip(1.0 - 2.0 * (x * x + y * y), -1.0, 1.0))
    return yaw, tilt


def cube_features(cube_states: np.ndarray, start_positions: np.ndarray) -> np.ndarray:
    """Observed features of each cube, (n, 7), in the order of ``FEATURES``.

    Args:
        cube_states: (n, 13) [quaternion wxyz, p_WC (m), w_WC (rad/s), v_WC (m/s)].
        start_positions: (n, 3) the p_WC displacements are measured from (m): the env
            gives the cube's centre resting on the table, ``size / 2`` high (not its start
            height, :func:`cc_drake.episode.start_height`, from which a cube smaller than
            the default drops).
    Returns:
        (n, 7): displacement from ``start_positions`` (dm), yaw and tilt (rad), linear
        speed (m/s), angular speed (10 rad/s).
    """
    yaw, tilt = _quaternion_angles(cube_states[:, CUBE_QUATERNION])
    displacement = (cube_states[:, CUBE_POSITION] - start_positions) * POSITION_SCALE
    speed = np.linalg.norm(cube_states[:, CUBE_VELOCITY], axis=1)
    spin = np.linalg.norm(cube_states[:, CUBE_ANGULAR_VELOCITY], axis=1) * SPIN_SCALE
    return np.column_stack([displacement, yaw, tilt, speed, spin])


def batch_observation(knot: int, features: np.ndarray, failed: np.ndarray) -> np.ndarray:
    """The observation (36,) float32 from per-object features (n, 7) and failed flags (n,).

    Statistics are over the objects that have not failed; all zero when every
    object has failed.
    """
    one_hot = knot_observation(knot)
    good = features[~failed]
    if len(good):
        stats = [good.mean(axis=0), good.std(axis=0), good.min(axis=0), good.max(axis=0)]
    else:
        stats = [np.zeros(len(FEATURES))] * len(STATISTICS)
    fraction_failed = np.array([failed.mean()])
    observation = np.concatenate([one_hot, fraction_failed, *stats])
    return np.clip(observation, -OBSERVATION_BOUND, OBSERVATION_BOUND).astype(np.float32)


def knot_observation(knot: int) -> np.ndarray:
    """The "knot" observation (7,) float32: the one-hot of the knots done, 0 … 6.

    >>> knot_observation(2).tolist()
    [0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0]
    """
    one_hot = np.zeros(HORIZON + 1, dtype=np.float32)
    one_hot[knot] = 1.0
    return one_hot


class CausalCuriosityEnv(gym.Env):
    """One batch episode of Causal Curiosity: 6 knots, a shared action, a shared reward.

    Args:
        engine: a :class:`cc_drake.rollout.RolloutEngine` over the batch; with
            ``fit_labels``/``eval_labels`` its first N_fit objects are the fit
            set and the next N_eval the evaluation set.
        fit_labels, eval_labels: groups 0/1 of the fit and evaluation objects.
        scorer: a :class:`cc_drake.scoring.Scorer` (default: ``Scorer()``).
        reward_fn: instead of the three above, any ``result -> (reward, info)``
            (e.g. for a batch too small to score: 1 or 2 objects).
        owns_engine: close the engine in :meth:`close`.
        observation: "batch" (default: the table below) or "knot" (the first 7
            entries only, the knot one-hot: the policy can not see the cubes, so it is
            an open-loop plan distribution; its deterministic plan is the same on any
            batch).

    **Action** ``Box(-1, 1, (9,), float32)``: the knot's normalised joint targets,
    actuator order (finger_0 [upper, middle, lower], finger_120, finger_240),
    q* = low + (a + 1)/2·(high − low) (docs/design.md#episode); applied to every object for 33
    frames. Actions are clipped to [−1, 1].

    **Observation** ``Box(-10, 10, (36,), float32)`` ("batch"; "knot": ``(7,)``, indices
    0–6), clipped, for any batch size:

    ======  ============  =========================================================
    index   name          meaning (unit)
    ======  ============  =========================================================
    0–6     knot          one-hot of the knots done so far, 0 … 6 (1 = yes)
    7       failed        fraction of the batch whose state is not finite (1)
    8–14    mean          mean over the batch of the 7 features below
    15–21   std           standard deviation of the features (population)
    22–28   min           minimum of the features
    29–35   max           maximum of the features
    ======  ============  =========================================================

    "failed" here means a solver failure (a NaN state); a cube out of the arena or
    through the table is judged on the whole episode, at the end (``n_failed``). The 7
    features of each object (statistics over objects not failed; zeros when all
    failed), at the end of the last knot:

    ======  ============================================================  ========
    name    meaning                                                       unit
    ======  ============================================================  ========
    dx, dy  displacement of the cube centre from its start (0, 0, a/2)    dm
    dz      height above the start height a/2                             dm
    yaw     rotation about world z from the start orientation, (−π, π]    rad
    tilt    angle between the cube's z axis and world z, [0, π]           rad
    speed   linear speed ‖v_WC‖                                           m/s
    spin    angular speed ‖w_WC‖                                          10 rad/s
    ======  ============================================================  ========

    **Reward**: 0 for steps 1–5; at step 6 the reward of the episode's
    :class:`cc_drake.rollout.RolloutResult` (R = C + k·S by default; the
    scorer's worst value −k for a failed episode or a degenerate clustering).
    **Episode**: terminates after 6 steps. ``info`` at the end carries ``reward``,
    ``f1``, ``silhouette``, ``degenerate``, ``n_failed`` (failed episodes in the batch) and
    ``plan`` (6, 9), the actions taken. :attr:`last_result` keeps the result;
    :attr:`sim_seconds` and :attr:`reward_seconds` add up the wall time spent in the
    engine and in the reward function.

    The simulation is deterministic, so the only seeded parts are
    ``np_random`` and the spaces (seeded by ``reset(seed=...)``).
    """

    metadata = {"render_modes": []}

    def __init__(self, engine, fit_labels=None, eval_labels=None, scorer=None, *,
                 reward_fn: RewardFn | None = None, owns_engine: bool = False,
                 observation: str = "batch"):
        if observation not in OBSERVATIONS:
            raise ValueError(f"observation {observation!r} is unknown; choose one of "
                             f"{', '.join(OBSERVATIONS)}")
        if reward_fn is None:
            if scorer is None:
                from cc_drake.scoring import Scorer

                scorer = Scorer()
            reward_fn = ScorerReward(scorer, fit_labels, eval_labels)
            if reward_fn.batch_size != len(engine):
                raise ValueError(
                    f"fit_labels + eval_labels: {reward_fn.batch_size} labels for an engine "
                    f"of {len(engine)} objects"
                )
        elif fit_labels is not None or eval_labels is not None or scorer is not None:
            raise ValueError("give either reward_fn or (fit_labels, eval_labels, scorer)")
        self.engine = engine
        self.reward_fn = reward_fn
        self._owns_engine = owns_engine
        self.batch_size = len(engine)
        self.start_positions = np.array([[0.0, 0.0, f.size / 2.0] for f in engine.factor_sets])
        self.action_space = gym.spaces.Box(-1.0, 1.0, (ACTION_DIM,), np.float32)
        self.observation = observation
        self.observation_space = gym.spaces.Box(
            -OBSERVATION_BOUND, OBSERVATION_BOUND, (OBSERVATIONS[observation],), np.float32
        )
        self.knot = None
        self.plan = np.full((HORIZON, ACTION_DIM), np.nan)
        self.last_result = None
        self.sim_seconds = 0.0
        self.reward_seconds = 0.0

    @classmethod
    def from_objects(cls, fit, eval, scorer=None, *, backend: str = "threads",
                     workers: int | None = None, config=None,
                     observation: str = "batch") -> CausalCuriosityEnv:
        """An env owning a new engine over ``fit`` + ``eval``.

        Args:
            fit, eval: :class:`cc_drake.scenarios.LabelledObjects` (``.factors``, ``.labels``).
            scorer, observation: as for the constructor. backend, workers, config: as for
                :class:`cc_drake.rollout.RolloutEngine`.
        """
        from cc_drake.rollout import RolloutEngine

        factor_sets: Sequence = (*fit.factors, *eval.factors)
        engine = RolloutEngine(factor_sets, backend=backend, workers=workers, config=config)
        return cls(engine, fit.labels, eval.labels, scorer, owns_engine=True,
                   observation=observation)

    def _observation(self, cube_states: np.ndarray | None) -> np.ndarray:
        if self.observation == "knot":
            return knot_observation(self.knot)
        features = np.zeros((self.batch_size, len(FEATURES)))
        failed = np.zeros(self.batch_size, dtype=bool)
        if cube_states is not None:  # None at the start: every cube at rest at its start
            failed = ~np.all(np.isfinite(cube_states), axis=1)
            features[~failed] = cube_features(cube_states[~failed], self.start_positions[~failed])
        return batch_observation(self.knot, features, failed)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """Starts a batch episode; returns (observation (36,), {})."""
        super().reset(seed=seed)
        if seed is not None:
            self.action_space.seed(seed)
            self.observation_space.seed(seed)
        start = time.perf_counter()
        self.engine.begin()
        self.sim_seconds += time.perf_counter() - start
        self.knot = 0
        self.plan = np.full((HORIZON, ACTION_DIM), np.nan)
        return self._observation(None), {}

    def step(self, action):
        """Runs one knot on every object; returns (obs, reward, terminated, False, info)."""
        if self.knot is None or self.knot >= HORIZON:
            raise RuntimeError("CausalCuriosityEnv: call reset() before step()")
        action = np.clip(np.asarray(action, dtype=np.float64).reshape(ACTION_DIM), -1.0, 1.0)
        start = time.perf_counter()
        cube_states = self.engine.step_knot(self.knot, action)
        self.plan[self.knot] = action
        self.knot += 1
        observation = self._observation(cube_states)
        if self.knot < HORIZON:
            self.sim_seconds += time.perf_counter() - start
            return observation, 0.0, False, False, {}
        result = self.engine.episodes()
        scoring = time.perf_counter()
        self.sim_seconds += scoring - start
        reward, info = self.reward_fn(result)
        self.reward_seconds += time.perf_counter() - scoring
        self.last_result = result
        info = {**info, "reward": float(reward), "n_failed": result.num_failed,
                "plan": self.plan.copy()}
        return observation, float(reward), True, False, info

    def close(self) -> None:
        if self._owns_engine:
            self.engine.close()
        super().close()
