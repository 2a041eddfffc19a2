"""PPO (docs/design.md#planners): a policy network proposes the action of each of the 6 knots.

stable-baselines3's PPO on a :class:`cc_drake.rl.CausalCuriosityEnv`: one iteration is
one batch episode (6 knots, the same action for every object, the shared reward R at
the end); one PPO update follows every ``episodes_per_update`` episodes. The planner
sees only the environment, never a diagram. Settings: :class:`PPOConfig` and its
presets (:mod:`cc_drake.planners.ppo.config`); docs/ppo.md gives the reasons.

The reported plan is an open-loop (6, 9) plan chosen on the training batch (fit + eval
objects) only: the deterministic policy's plan (``report="policy"``) or the best of it
and every training episode's plan (``report="best"``), exactly as CEM reports the best
plan it evaluated.

Without updates (``PPO(config, frozen=True)``, the control ``--planner
ppo-frozen``): the same episodes are collected and recorded, but SB3's ``train`` (the
gradient steps) is skipped, so every episode samples the initial policy. Training draws
no torch random numbers, so the frozen planner's episodes use the same noise as the
learning one's: its first update's episodes equal the learning planner's, bitwise.

Determinism: SB3's ``seed=`` and ``torch.set_num_threads(1)``; the same config and
environment give bitwise the same curve, weights and plans (tested). Resuming: a
:meth:`PPO.snapshot` holds the SB3 model (``model.save``: weights, Adam state,
counters, last observation), the global generator states SB3 draws from and the
history; a run restarted from the last snapshot ends bitwise equal to an uninterrupted
one (tested).
"""

from __future__ import annotations

import contextlib
import dataclasses
import io
import math
import os
import pickle
import random
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import stable_baselines3
from stable_baselines3.common.callbacks import BaseCallback

from cc_drake.episode import HORIZON
from cc_drake.planners.ppo.config import PPO_PRESETS, PPOConfig, ppo_preset
from cc_drake.rl.env import OBSERVATIONS

__all__ = [
    "PPO", "PPO_PRESETS", "PPOConfig", "PPOIterationRecord", "PPOResult",
    "PPOUpdateRecord", "ppo_preset", "resume_fields", "rollout_policy",
]

CHECKPOINT_NAME = "ppo_checkpoint.pkl"
POLICY_NAME = "policy.zip"
_CHECKPOINT_VERSION = 2


@dataclass(frozen=True)
class PPOIterationRecord:
    """One batch episode (a row of the learning curve).

    iteration: 0-based episode index. update: the PPO update it was collected for
    (0-based; the policy had been updated ``update`` times). reward: the episode's R.
    f1, silhouette: its F1 and silhouette (NaN if the reward function gave none).
    n_failed: failed episodes in the batch. degenerate: the scorer's reason for a worst
    result, or None. best_so_far: best reward up to here.
    """

    iteration: int
    update: int
    reward: float
    f1: float
    silhouette: float
    n_failed: int
    degenerate: str | None
    best_so_far: float

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)


@dataclass(frozen=True)
class PPOUpdateRecord:
    """One PPO update: what it learnt from and how the policy moved (diagnostics).

    update: 0-based. reward_mean, reward_max: over its episodes. advantage_*: the GAE
    advantages of its 6 x episodes_per_update steps before any normalisation (mean,
    std, min, max); value_mean: the value network's predictions on them. After the
    update: approx_kl, clip_fraction, explained_variance (SB3's), policy_std (mean
    action std), mean_abs and mean_max: mean and largest |policy mean action| at the
    observations of the update's last episode (for ``observation="knot"``, the
    deterministic plan itself).
    """

    update: int
    reward_mean: float
    reward_max: float
    advantage_mean: float
    advantage_std: float
    advantage_min: float
    advantage_max: float
    value_mean: float
    approx_kl: float
    clip_fraction: float
    explained_variance: float
    policy_std: float
    mean_abs: float
    mean_max: float

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)


@dataclass(frozen=True)
class PPOResult:
    """The outcome of training.

    plan, plan_reward, plan_info, plan_source: the reported open-loop (6, 9) plan, its
    reward and info (f1, silhouette, n_failed, degenerate) on the training batch, and
    where it comes from: "policy" (the deterministic policy) or "episode" (the training
    episode ``plan_iteration``; -1 for the policy). policy_plan, policy_reward,
    policy_info: the deterministic policy's actions on the training batch. best_plan,
    best_reward, best_info, best_iteration: the best (stochastic) training episode.
    history: one record per episode; updates: one per PPO update. timing: seconds spent
    collecting episodes (simulation + scoring + policy forward passes) and in the
    network updates by this planner object (this session only).
    """

    plan: np.ndarray
    plan_reward: float
    plan_info: dict[str, Any]
    plan_source: str
    plan_iteration: int
    policy_plan: np.ndarray
    policy_reward: float
    policy_info: dict[str, Any]
    best_plan: np.ndarray | None
    best_reward: float
    best_info: dict[str, Any]
    best_iteration: int
    history: list[PPOIterationRecord]
    updates: list[PPOUpdateRecord]
    timing: dict[str, float]


def rollout_policy(model, env) -> tuple[np.ndarray, float, dict[str, Any]]:
    """One episode of ``model``'s deterministic policy on ``env``: (plan (6, 9), reward, info).

    The plan is the 6 actions taken (with the "batch" observation the policy is closed
    loop and the plan depends on the batch); replaying it open loop gives the same
    trajectories.
    """
    observation, _ = env.reset()
    for _ in range(HORIZON):
        action, _ = model.predict(observation, deterministic=True)
        observation, reward, terminated, truncated, info = env.step(action)
    if not terminated:
        raise RuntimeError("rollout_policy: the episode did not end after 6 steps")
    return np.array(info["plan"], dtype=float), float(reward), _info_values(info)


def _info_values(info: Mapping[str, Any]) -> dict[str, Any]:
    return {
        "f1": float(info.get("f1", math.nan)),
        "silhouette": float(info.get("silhouette", math.nan)),
        "n_failed": int(info.get("n_failed", 0)),
        "degenerate": info.get("degenerate"),
    }


def resume_fields(config) -> dict[str, Any] | None:
    """The config fields (as JSON data) a checkpoint must match: all but the budget and the
    checkpoint interval (chunking the training draws no random numbers; a run may grow)."""
    if config is None:
        return None
    fields = config if isinstance(config, dict) else dataclasses.asdict(config)
    return {k: list(v) if isinstance(v, tuple) else v for k, v in fields.items()
            if k not in ("n_iterations", "checkpoint_every")}


def _capture_rng() -> dict[str, Any]:
    import torch

    return {
        "torch": torch.get_rng_state().numpy().tobytes(),
        "numpy": np.random.get_state(),  # noqa: NPY002 (SB3 draws from the global one)
        "python": random.getstate(),
    }


def _restore_rng(state: Mapping[str, Any]) -> None:
    import torch

    torch.set_rng_state(torch.frombuffer(bytearray(state["torch"]), dtype=torch.uint8))
    np.random.set_state(state["numpy"])  # noqa: NPY002
    random.setstate(state["python"])


def _buffer_statistics(model) -> dict[str, float]:
    """Advantage and value statistics of the rollout just collected (before the update)."""
    buffer = model.rollout_buffer
    advantages = buffer.advantages.ravel()
    return {"advantage_mean": float(advantages.mean()), "advantage_std": float(advantages.std()),
            "advantage_min": float(advantages.min()), "advantage_max": float(advantages.max()),
            "value_mean": float(buffer.values.mean())}


def _policy_statistics(model, observations: np.ndarray) -> dict[str, float]:
    """Mean action std, and mean and max |policy mean| at ``observations`` (n, obs_dim)."""
    import torch

    policy = model.policy
    with torch.no_grad():
        tensor = torch.as_tensor(observations, dtype=torch.float32)
        mean = policy.get_distribution(tensor).distribution.mean.clamp(-1.0, 1.0).numpy()
        std = float(torch.exp(policy.log_std).mean())
    return {"policy_std": std, "mean_abs": float(np.abs(mean).mean()),
            "mean_max": float(np.abs(mean).max())}


class _FrozenPPO(stable_baselines3.PPO):
    """SB3's PPO without its update: rollouts are collected, the policy never moves."""

    def train(self) -> None:
        """No gradient step (the control of a search without learning)."""


class _Recorder(BaseCallback):
    """Records each finished episode and each update; times collection against updates."""

    def __init__(self, ppo: PPO):
        super().__init__(verbose=0)
        self._ppo = ppo
        self._mark: float | None = None
        self._pending: dict[str, Any] | None = None

    def _Lap(self, key: str) -> None:
        now = time.perf_counter()
        if self._mark is not None:
            self._ppo.timing[key] += now - self._mark
        self._mark = now

    def _FinishUpdate(self) -> None:
        """After an update: SB3's training statistics and where the policy now is."""
        if self._pending is None:
            return
        pending, self._pending = self._pending, None
        logged = self.model.logger.name_to_value
        values = {name: float(logged.get(f"train/{name}", math.nan))
                  for name in ("approx_kl", "clip_fraction", "explained_variance")}
        observations = pending.pop("observations")
        self._ppo.updates.append(PPOUpdateRecord(
            **pending, **values, **_policy_statistics(self.model, observations)))

    def _on_training_start(self) -> None:
        self._mark = None

    def _on_rollout_start(self) -> None:
        self._Lap("update_seconds")
        self._FinishUpdate()

    def _on_step(self) -> bool:
        if self.locals["dones"][0]:
            self._ppo._Record(self.locals["infos"][0])
        return True

    def _on_rollout_end(self) -> None:
        self._Lap("collect_seconds")
        ppo = self._ppo
        rewards = [r.reward for r in ppo.history[-ppo.config.episodes_per_update:]]
        observations = self.model.rollout_buffer.observations[-HORIZON:, 0]
        self._pending = {"update": len(ppo.updates), "reward_mean": float(np.mean(rewards)),
                         "reward_max": float(np.max(rewards)), "observations": observations,
                         **_buffer_statistics(self.model)}

    def _on_training_end(self) -> None:
        self._Lap("update_seconds")
        self._FinishUpdate()


class PPO:
    """PPO over a :class:`cc_drake.rl.CausalCuriosityEnv` (or any env with its spaces).

    >>> ppo = PPO(ppo_preset("paper"))
    >>> ppo.config.sb3_kwargs()["n_steps"], ppo.config.sb3_kwargs()["batch_size"]
    (6, 6)

    The env's observation must be the config's (``CausalCuriosityEnv(...,
    observation=config.observation)``). :meth:`train` does everything (optionally
    checkpointing to a folder). The steps it is made of, for drivers with their own
    checkpoints: :meth:`setup` (a new model, or one restored from a :meth:`snapshot`),
    :meth:`learn` (updates), :meth:`snapshot`, :meth:`result`. SB3 draws from the global
    Python, numpy and torch generators: it keeps its own states of them and
    swaps them in only inside these methods, so the caller's generators and torch thread
    count are left as they were.
    """

    def __init__(self, config: PPOConfig | None = None, *, frozen: bool = False):
        self.config = PPOConfig() if config is None else config
        self.config.validate()
        if not isinstance(frozen, bool):
            raise ValueError(f"PPO: frozen must be True or False, got {frozen!r}")
        self.frozen = frozen
        self._model_class = _FrozenPPO if frozen else stable_baselines3.PPO
        self.model = None
        self.history: list[PPOIterationRecord] = []
        self.updates: list[PPOUpdateRecord] = []
        self.timing = {"collect_seconds": 0.0, "update_seconds": 0.0}
        self._best: tuple[np.ndarray | None, float, dict[str, Any], int] = (None, math.nan, {}, -1)
        self._rng: dict[str, Any] | None = None
        self._recorder = _Recorder(self)

    @property
    def iteration(self) -> int:
        """Episodes done (records in the history)."""
        return len(self.history)

    @property
    def update(self) -> int:
        """PPO updates done."""
        return len(self.updates)

    @contextlib.contextmanager
    def _GlobalState(self):
        import torch

        caller_rng, caller_threads = _capture_rng(), torch.get_num_threads()
        torch.set_num_threads(1)
        if self._rng is not None:
            _restore_rng(self._rng)
        try:
            yield
        finally:
            self._rng = _capture_rng()
            torch.set_num_threads(caller_threads)
            _restore_rng(caller_rng)

    def setup(self, env, snapshot: bytes | None = None) -> None:
        """A new seeded model on ``env``, or the one of ``snapshot`` (see :meth:`snapshot`).

        ValueError if the env's observation is not the config's, if the snapshot was
        written with other settings (all but ``n_iterations`` and ``checkpoint_every``
        must match) or is beyond n_iterations.
        """
        expected = (OBSERVATIONS[self.config.observation],)
        if env.observation_space.shape != expected:
            raise ValueError(f"PPO: the env's observations have shape "
                             f"{env.observation_space.shape}, not {expected} "
                             f"(observation={self.config.observation!r})")
        with self._GlobalState():
            if snapshot is None:
                self.model = self._model_class("MlpPolicy", env, **self.config.sb3_kwargs())
            else:
                self._Restore(env, pickle.loads(snapshot))

    def learn(self, n_updates: int) -> list[PPOIterationRecord]:
        """Runs ``n_updates`` more updates (capped at config.n_updates); their episodes."""
        if self.model is None:
            raise RuntimeError("PPO.learn: call setup first")
        start, per_update = self.iteration, self.config.episodes_per_update
        count = min(int(n_updates), self.config.n_updates - self.update)
        if count <= 0:
            return []
        with self._GlobalState():
            self.model.learn(HORIZON * per_update * count, callback=self._recorder,
                             log_interval=None, reset_num_timesteps=False)
        if self.iteration != start + count * per_update:
            raise RuntimeError(f"PPO: {self.iteration - start} episodes in {count} updates "
                               f"of {per_update}; the env must end every episode at step 6")
        return self.history[start:]

    def snapshot(self) -> bytes:
        """Everything to resume from here, as bytes: the SB3 model (``model.save``), the
        generator states, the history and the best plan (see the module doc)."""
        buffer = io.BytesIO()
        self.model.save(buffer)
        plan, reward, info, iteration = self._best
        payload = {
            "version": _CHECKPOINT_VERSION, "config": dataclasses.asdict(self.config),
            "frozen": self.frozen,
            "iteration": self.iteration, "model": buffer.getvalue(), "rng": self._rng,
            "history": [record.to_dict() for record in self.history],
            "updates": [record.to_dict() for record in self.updates],
            "best": (None if plan is None else plan.tolist(), reward, dict(info), iteration),
        }
        return pickle.dumps(payload, protocol=pickle.HIGHEST_PROTOCOL)

    def _Restore(self, env, payload: Mapping[str, Any]) -> None:
        config, written = resume_fields(self.config), resume_fields(payload.get("config"))
        if payload.get("version") != _CHECKPOINT_VERSION or written != config:
            raise ValueError(f"PPO snapshot written with config {written}, not {config}")
        if payload.get("frozen", False) != self.frozen:
            raise ValueError(f"PPO snapshot of a planner with frozen={payload.get('frozen')}, "
                             f"not {self.frozen}")
        if payload["iteration"] > self.config.n_iterations:
            raise ValueError(f"PPO snapshot at iteration {payload['iteration']}, beyond "
                             f"n_iterations = {self.config.n_iterations}")
        # load() re-seeds the generators (SB3's _setup_model) and resets the env: both
        # then are exactly as after the snapshot's update, when the env had just reset.
        self.model = self._model_class.load(io.BytesIO(payload["model"]), env=env,
                                            device="cpu")
        _restore_rng(payload["rng"])
        self.history = [PPOIterationRecord(**record) for record in payload["history"]]
        self.updates = [PPOUpdateRecord(**record) for record in payload["updates"]]
        plan, reward, info, iteration = payload["best"]
        self._best = (None if plan is None else np.array(plan, dtype=float), reward, info,
                      iteration)

    def _Record(self, info: Mapping[str, Any]) -> None:
        values = _info_values(info)
        reward = float(info.get("reward", math.nan))
        if math.isfinite(reward) and not reward <= self._best[1]:  # NaN best: none yet
            self._best = (np.array(info["plan"], dtype=float), reward, values, self.iteration)
        self.history.append(PPOIterationRecord(
            iteration=self.iteration, update=self.update, reward=reward, f1=values["f1"],
            silhouette=values["silhouette"], n_failed=values["n_failed"],
            degenerate=values["degenerate"], best_so_far=self._best[1],
        ))

    def plan_on(self, env) -> tuple[np.ndarray, float, dict[str, Any]]:
        """The policy's deterministic (plan (6, 9), reward, info) on ``env``'s batch.

        ``env`` is reset afterwards: if it is the training env, SB3 expects it at the
        start of an episode, so training can go on exactly as if this had not run.
        """
        if self.model is None:
            raise RuntimeError("PPO.plan_on: call setup first")
        with self._GlobalState():
            out = rollout_policy(self.model, env)
            env.reset()
        return out

    def result(self, env) -> PPOResult:
        """The result so far; runs the deterministic policy once on ``env``'s batch
        (the training env: the reported plan is chosen on the training batch)."""
        policy_plan, policy_reward, policy_info = self.plan_on(env)
        best_plan, best_reward, best_info, best_iteration = self._best
        use_best = (self.config.report == "best" and best_plan is not None
                    and not best_reward <= policy_reward)  # a NaN policy reward loses
        return PPOResult(
            plan=(best_plan if use_best else policy_plan).copy(),
            plan_reward=best_reward if use_best else policy_reward,
            plan_info=dict(best_info if use_best else policy_info),
            plan_source="episode" if use_best else "policy",
            plan_iteration=best_iteration if use_best else -1,
            policy_plan=policy_plan, policy_reward=policy_reward, policy_info=policy_info,
            best_plan=None if best_plan is None else best_plan.copy(),
            best_reward=best_reward, best_info=dict(best_info), best_iteration=best_iteration,
            history=list(self.history), updates=list(self.updates), timing=dict(self.timing),
        )

    def save_policy(self, path: str | os.PathLike) -> Path:
        """Writes the model (``model.save``: a zip, ``stable_baselines3.PPO.load`` reads it)."""
        if self.model is None:
            raise RuntimeError("PPO.save_policy: call setup first")
        path = Path(path)
        self.model.save(path)
        return path

    def train(self, env, *, state_dir: str | os.PathLike | None = None,
              callback: Callable[[PPOIterationRecord], None] | None = None) -> PPOResult:
        """Trains for ``config.n_iterations`` batch episodes, resuming from ``state_dir``.

        Args:
            env: the training environment (its batch = fit + evaluation objects).
            state_dir: where ``ppo_checkpoint.pkl`` lives (a :meth:`snapshot`, replaced
                atomically every ``checkpoint_every`` updates and at the end); None:
                no checkpoints.
            callback: called with each episode's record, in order, once the
                checkpoint holding it is written.
        Returns:
            The result; the deterministic policy's plan costs one more batch episode.
        """
        path = None if state_dir is None else Path(state_dir) / CHECKPOINT_NAME
        snapshot = path.read_bytes() if path is not None and path.exists() else None
        self.setup(env, snapshot)
        every = self.config.checkpoint_every
        while self.update < self.config.n_updates:
            records = self.learn(every - self.update % every)
            if path is not None:
                _write_atomic(path, self.snapshot())
            for record in records if callback is not None else ():
                callback(record)
        return self.result(env)


def _write_atomic(path: Path, data: bytes) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    temporary = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    with open(temporary, "wb") as file:
        file.write(data)
        file.flush()
        os.fsync(file.fileno())
    os.replace(temporary, path)
