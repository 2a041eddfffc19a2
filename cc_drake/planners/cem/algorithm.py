"""The cross-entropy method (CEM) over open-loop plans (docs/design.md#planners).

A plan is a (horizon, action_dim) array in [-1, 1], (6, 9) by default. Each iteration
samples ``n_plans`` plans, scores them with an objective (a batch of plans -> rewards),
keeps the ``n_elite`` best and refits the sampling distribution to them. The planner sees
only the objective: no Drake, no scorer.

Two samplers:

- ``"uniform"``, the original's: plans start uniform in [-1, 1]; the new bounds of each
  entry are ``[min - range, max + range]`` of the elites, clipped to [-1, 1], where
  ``range = max - min``. Nothing keeps the bounds from shrinking to a point.
- ``"gaussian"``, the default: an independent normal per entry, samples clipped to
  [-1, 1]; ``mean <- a * elite_mean + (1 - a) * mean``, ``std`` likewise (elite std with
  ddof 0), then ``std >= min_std``.

Why gaussian is the default: the uniform refit has no middle ground. With two elites
(the paper's 5 plans, elite fraction 0.4) an entry's bounds shrink by a random factor
each iteration and reach a point: on a (6, 9) quadratic their median width is 0.02-0.07
after 10 iterations and below 1e-3 after 20, so the rest of the budget re-evaluates one
plan.
With four or more elites the widened span covers [-1, 1] again and the search stays
random. The gaussian's std floor (0.1, 5 % of the action range) keeps searching; on
synthetic (6, 9) objectives with the paper's budget (5 x 100) it beat the uniform refit
on every one tried (quadratic, optimum on the bounds, multimodal, few relevant entries).
``init_std = 0.5`` is close to the std of U[-1, 1] (0.58), so the first batch is as
spread as the original's; smoothing 0.7 damps the noise of a two-elite estimate.

Two fixes over the original: at least two elites always (it kept one and collapsed after
one iteration), and the result is the best plan over all iterations with its scores (it
returned the last one).

Resuming: :meth:`CEM.state_dict` is plain JSON data (distribution, iteration count,
history, best, pending batch and the generator state); a run restarted from it ends with
exactly the result of an uninterrupted run.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from cc_drake.planners.cem.config import CEMConfig

__all__ = ["CEM", "CEMConfig", "CEMResult", "IterationRecord"]


Objective = Callable[[np.ndarray], Any]
"""plans (P, horizon, action_dim) -> rewards (P,) or (rewards (P,), info {name: (P,)})."""


def _encode_float(value: float) -> float | str:
    """A float as JSON data: non-finite values become "nan", "inf", "-inf"."""
    value = float(value)
    return value if math.isfinite(value) else str(value)


@dataclass(frozen=True)
class IterationRecord:
    """What one iteration produced (a CSV row of the experiment).

    iteration: 0-based index. best_reward, mean_reward: over the finite rewards of the
    batch (NaN if none). elite_rewards: rewards of the elites, best first. best_info: the
    info values (e.g. C and S) of the batch's best plan. best_so_far: best reward over
    this and all earlier iterations (NaN while none was finite). n_nonfinite: rewards
    that were NaN or infinite (failed evaluations).
    """

    iteration: int
    best_reward: float
    mean_reward: float
    elite_rewards: tuple[float, ...]
    best_info: dict[str, float]
    best_so_far: float
    n_nonfinite: int

    def to_dict(self) -> dict[str, Any]:
        """JSON data; :meth:`from_dict` inverts it exactly."""
        return {
            "iteration": self.iteration,
            "best_reward": _encode_float(self.best_reward),
            "mean_reward": _encode_float(self.mean_reward),
            "elite_rewards": [_encode_float(r) for r in self.elite_rewards],
            "best_info": {k: _encode_float(v) for k, v in self.best_info.items()},
            "best_so_far": _encode_float(self.best_so_far),
            "n_nonfinite": self.n_nonfinite,
        }

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> IterationRecord:
        return cls(
            iteration=int(data["iteration"]),
            best_reward=float(data["best_reward"]),
            mean_reward=float(data["mean_reward"]),
            elite_rewards=tuple(float(r) for r in data["elite_rewards"]),
            best_info={str(k): float(v) for k, v in data["best_info"].items()},
            best_so_far=float(data["best_so_far"]),
            n_nonfinite=int(data["n_nonfinite"]),
        )


@dataclass(frozen=True)
class CEMResult:
    """The outcome of a search.

    best_plan: (horizon, action_dim) in [-1, 1], the best plan of all iterations; None if
    no reward was ever finite. best_reward: its reward (NaN if none). best_info: its info
    values. best_iteration: where it was found (-1 if none). history: one record per
    iteration.
    """

    best_plan: np.ndarray | None
    best_reward: float
    best_info: dict[str, float]
    best_iteration: int
    history: list[IterationRecord]


class CEM:
    """CEM with an ask/tell interface; :meth:`run` drives it with an objective.

    >>> cem = CEM(CEMConfig(n_iterations=30, horizon=2, action_dim=3))
    >>> target = np.full((2, 3), 0.5)
    >>> result = cem.run(lambda plans: -((plans - target) ** 2).sum(axis=(1, 2)))
    >>> bool(result.best_reward > -0.1), len(result.history)
    (True, 30)
    """

    def __init__(self, config: CEMConfig) -> None:
        self.config = config
        self._rng = np.random.default_rng(config.seed)
        shape = config.plan_shape
        if config.sampler == "uniform":
            self._low, self._high = np.full(shape, -1.0), np.full(shape, 1.0)
        else:
            self._mean, self._std = np.zeros(shape), np.full(shape, float(config.init_std))
        self.iteration = 0
        self.history: list[IterationRecord] = []
        self._best_plan: np.ndarray | None = None
        self._best_reward = math.nan
        self._best_info: dict[str, float] = {}
        self._best_iteration = -1
        self._pending: np.ndarray | None = None

    @property
    def done(self) -> bool:
        """Whether ``config.n_iterations`` iterations have been told."""
        return self.iteration >= self.config.n_iterations

    @property
    def distribution(self) -> dict[str, np.ndarray]:
        """Current sampling parameters, each (horizon, action_dim): low/high or mean/std."""
        if self.config.sampler == "uniform":
            return {"low": self._low.copy(), "high": self._high.copy()}
        return {"mean": self._mean.copy(), "std": self._std.copy()}

    def ask(self) -> np.ndarray:
        """This iteration's batch: (n_plans, horizon, action_dim) in [-1, 1].

        Asking again before :meth:`tell` returns the same batch, so a checkpoint taken
        between ask and tell resumes exactly.
        """
        if self._pending is None:
            size = (self.config.n_plans, *self.config.plan_shape)
            if self.config.sampler == "uniform":
                plans = self._rng.uniform(self._low, self._high, size=size)
            else:
                plans = self._rng.normal(self._mean, self._std, size=size)
            self._pending = np.clip(plans, -1.0, 1.0)
        return self._pending.copy()

    def tell(
        self,
        plans: np.ndarray,
        rewards: np.ndarray,
        info: Mapping[str, np.ndarray] | None = None,
    ) -> IterationRecord:
        """Score a batch: refit, record the iteration, keep the best plan ever seen.

        plans: (n_plans, horizon, action_dim), normally from :meth:`ask`. rewards:
        (n_plans,), higher is better; NaN and infinite rewards rank worst, are never
        elites and never best. info: optional {name: (n_plans,)} values kept for the
        best plan (e.g. {"f1": ..., "silhouette": ...}). If fewer than two rewards are finite the
        distribution is left as it was. Returns the iteration's record.
        """
        plans, rewards, info = self._check_batch(plans, rewards, info)
        finite = np.isfinite(rewards)
        order = np.argsort(-np.where(finite, rewards, -np.inf), kind="stable")
        ranked = order[: int(finite.sum())]
        elites = ranked[: self.config.n_elite]
        if len(elites) >= 2:
            self._refit(plans[elites])
        best = ranked[0] if len(ranked) else None
        if best is not None and not rewards[best] <= self._best_reward:  # NaN: none yet
            self._best_plan = plans[best].copy()
            self._best_reward = float(rewards[best])
            self._best_info = {k: float(v[best]) for k, v in info.items()}
            self._best_iteration = self.iteration
        record = IterationRecord(
            iteration=self.iteration,
            best_reward=math.nan if best is None else float(rewards[best]),
            mean_reward=math.nan if best is None else float(rewards[finite].mean()),
            elite_rewards=tuple(float(r) for r in rewards[elites]),
            best_info={} if best is None else {k: float(v[best]) for k, v in info.items()},
            best_so_far=self._best_reward,
            n_nonfinite=int((~finite).sum()),
        )
        self.history.append(record)
        self.iteration += 1
        self._pending = None
        return record

    def _check_batch(
        self, plans: Any, rewards: Any, info: Mapping[str, Any] | None
    ) -> tuple[np.ndarray, np.ndarray, dict[str, np.ndarray]]:
        shape = (self.config.n_plans, *self.config.plan_shape)
        plans = np.asarray(plans, dtype=float)
        if plans.shape != shape:
            raise ValueError(f"plans must have shape {shape}, got {plans.shape}")
        rewards = np.asarray(rewards, dtype=float)
        if rewards.shape != shape[:1]:
            raise ValueError(f"rewards must have shape {shape[:1]}, got {rewards.shape}")
        arrays = {str(k): np.asarray(v, dtype=float) for k, v in (info or {}).items()}
        for name, values in arrays.items():
            if values.shape != shape[:1]:
                raise ValueError(f"info[{name!r}] must have shape {shape[:1]}, got {values.shape}")
        return plans, rewards, arrays

    def _refit(self, elites: np.ndarray) -> None:
        """Fit the distribution to elites (n_elite, horizon, action_dim)."""
        if self.config.sampler == "uniform":
            low, high = elites.min(axis=0), elites.max(axis=0)
            span = high - low
            self._low = np.clip(low - span, -1.0, 1.0)
            self._high = np.clip(high + span, -1.0, 1.0)
        else:
            a = self.config.smoothing
            self._mean = a * elites.mean(axis=0) + (1 - a) * self._mean
            std = a * elites.std(axis=0) + (1 - a) * self._std
            self._std = np.maximum(std, self.config.min_std)

    def result(self) -> CEMResult:
        """The best plan so far and the history (copies)."""
        best = None if self._best_plan is None else self._best_plan.copy()
        return CEMResult(
            best_plan=best,
            best_reward=self._best_reward,
            best_info=dict(self._best_info),
            best_iteration=self._best_iteration,
            history=list(self.history),
        )

    def run(
        self,
        objective: Objective,
        *,
        callback: Callable[[IterationRecord], None] | None = None,
    ) -> CEMResult:
        """ask -> objective -> tell until ``config.n_iterations`` iterations are done.

        objective: plans (n_plans, horizon, action_dim) -> rewards (n_plans,), or
        (rewards, info) with info {name: (n_plans,)}. callback(record) runs after each
        iteration, once its record is in the state (checkpoint there). A CEM restored
        from a state dict continues from its next iteration.
        """
        while not self.done:
            plans = self.ask()
            out = objective(plans)
            rewards, info = out if isinstance(out, tuple) else (out, None)
            record = self.tell(plans, rewards, info)
            if callback is not None:
                callback(record)
        return self.result()

    def state_dict(self) -> dict[str, Any]:
        """Everything needed to resume, as JSON data (lists, floats, ints, strings)."""
        dist = {k: v.tolist() for k, v in self.distribution.items()}
        return {
            "config": dataclasses.asdict(self.config),
            "iteration": self.iteration,
            "distribution": dist,
            "rng": self._rng.bit_generator.state,
            "pending": None if self._pending is None else self._pending.tolist(),
            "best_plan": None if self._best_plan is None else self._best_plan.tolist(),
            "best_reward": _encode_float(self._best_reward),
            "best_info": {k: _encode_float(v) for k, v in self._best_info.items()},
            "best_iteration": self._best_iteration,
            "history": [record.to_dict() for record in self.history],
        }

    def load_state_dict(self, state: Mapping[str, Any]) -> None:
        """Restore :meth:`state_dict` output; ValueError if it is malformed or was
        written with another config."""
        try:
            self._load(state)
        except (KeyError, TypeError, AttributeError) as error:
            raise ValueError(f"malformed CEM state: {error!r}") from error

    def _load(self, state: Mapping[str, Any]) -> None:
        if dict(state["config"]) != dataclasses.asdict(self.config):
            raise ValueError(
                f"CEM state was written with config {dict(state['config'])}, "
                f"not {dataclasses.asdict(self.config)}"
            )
        shape = self.config.plan_shape
        keys = ("low", "high") if self.config.sampler == "uniform" else ("mean", "std")
        dist = [np.asarray(state["distribution"][k], dtype=float) for k in keys]
        pending = None if state["pending"] is None else np.asarray(state["pending"], float)
        best = None if state["best_plan"] is None else np.asarray(state["best_plan"], float)
        for name, array, want in [
            *zip(keys, dist, [shape] * 2, strict=True),
            ("pending", pending, (self.config.n_plans, *shape)),
            ("best_plan", best, shape),
        ]:
            if array is not None and array.shape != want:
                raise ValueError(f"CEM state {name} has shape {array.shape}, not {want}")
        history = [IterationRecord.from_dict(r) for r in state["history"]]
        iteration = int(state["iteration"])
        if len(history) != iteration:
            raise ValueError(f"CEM state has {len(history)} records for {iteration} iterations")
        rng = np.random.default_rng()
        rng.bit_generator.state = state["rng"]
        if self.config.sampler == "uniform":
            self._low, self._high = dist
        else:
            self._mean, self._std = dist
        self._rng, self._pending, self._best_plan = rng, pending, best
        self._best_reward = float(state["best_reward"])
        self._best_info = {str(k): float(v) for k, v in state["best_info"].items()}
        self._best_iteration = int(state["best_iteration"])
        self.iteration, self.history = iteration, history

    @classmethod
    def from_state_dict(cls, config: CEMConfig, state: Mapping[str, Any]) -> CEM:
        """A CEM for ``config`` resumed from ``state`` (see :meth:`load_state_dict`)."""
        cem = cls(config)
        cem.load_state_dict(state)
        return cem
