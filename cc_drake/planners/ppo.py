"""The PPO planner (SPEC §7): a policy network proposes the action of each of the 6 knots.

stable-baselines3's PPO on a :class:`cc_drake.rl.CausalCuriosityEnv`: one iteration is
one batch episode (6 knots, the same action for every object, the shared reward R at
the end) and one update. The planner sees only the environment, never a diagram.

SB3 settings: the paper's γ 0.9995, ent_coef 0, learning rate 5e-5, vf_coef 0.5,
max_grad_norm 10, 4 epochs, MLP [256, 128] for policy and value; ``n_steps = 6`` with
one env (one batch episode per update) and ``batch_size = 6`` (one minibatch per epoch);
``normalize_advantage = False``, because with one episode per batch the 6 advantages
share one sign and normalising them within the batch removes that common part, the only
signal; ``gae_lambda`` 0.95 and ``clip_range`` 0.2 are SB3's defaults (the paper is
silent). docs/ppo.md gives the reasons in full.

Determinism: SB3's ``seed=`` and ``torch.set_num_threads(1)``; the same config and
environment give bitwise the same curve, weights and plans (tested). Resuming: a
:meth:`PPOPlanner.snapshot` holds the SB3 model (``model.save``: weights, Adam state,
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
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import BaseCallback

__all__ = [
    "PPOConfig", "PPOIterationRecord", "PPOPlanner", "PPOResult", "experiment_planner",
    "resume_fields", "rollout_policy",
]

HORIZON = 6
"""Knots per episode (SPEC §5); not imported from cc_drake.systems, to keep pydrake out."""
CHECKPOINT_NAME = "ppo_checkpoint.pkl"
POLICY_NAME = "policy.zip"
_CHECKPOINT_VERSION = 1


def _is_int(value: Any) -> bool:
    return isinstance(value, int | np.integer) and not isinstance(value, bool)


def _check(condition: bool, field: str, value: Any, requirement: str) -> None:
    if not condition:
        raise ValueError(f"PPOConfig.{field} must be {requirement}, got {value!r}")


@dataclass(frozen=True)
class PPOConfig:
    """Settings of one PPO search; the defaults are the paper's (SPEC §7).

    n_iterations: batch episodes, one update each (paper 500 = CEM's 100 x 5 plans).
    gamma, gae_lambda, learning_rate, ent_coef, vf_coef, max_grad_norm, n_epochs,
    clip_range: as in SB3's ``PPO``. net_arch: hidden sizes of both the policy and the
    value network. checkpoint_every: iterations between checkpoints (when a state
    directory is given). seed: SB3's ``seed``.
    """

    n_iterations: int = 500
    gamma: float = 0.9995
    gae_lambda: float = 0.95
    learning_rate: float = 5e-5
    ent_coef: float = 0.0
    vf_coef: float = 0.5
    max_grad_norm: float = 10.0
    n_epochs: int = 4
    clip_range: float = 0.2
    net_arch: tuple[int, ...] = (256, 128)
    checkpoint_every: int = 10
    seed: int = 0

    def __post_init__(self) -> None:
        object.__setattr__(self, "net_arch", tuple(self.net_arch))
        for field in ("n_iterations", "n_epochs", "checkpoint_every", "seed"):
            _check(_is_int(getattr(self, field)), field, getattr(self, field), "an int")
        for field in ("n_iterations", "n_epochs", "checkpoint_every"):
            _check(getattr(self, field) >= 1, field, getattr(self, field), ">= 1")
        _check(self.seed >= 0, "seed", self.seed, ">= 0")
        _check(all(_is_int(n) and n >= 1 for n in self.net_arch) and self.net_arch,
               "net_arch", self.net_arch, "a non-empty sequence of ints >= 1")
        for field in ("gamma", "gae_lambda", "learning_rate", "ent_coef", "vf_coef",
                      "max_grad_norm", "clip_range"):
            value = getattr(self, field)
            ok = isinstance(value, float | int) and not isinstance(value, bool)
            _check(ok and math.isfinite(value) and value >= 0, field, value, "finite and >= 0")
        _check(0 < self.gamma <= 1, "gamma", self.gamma, "in (0, 1]")
        _check(0 <= self.gae_lambda <= 1, "gae_lambda", self.gae_lambda, "in [0, 1]")
        _check(self.learning_rate > 0, "learning_rate", self.learning_rate, "> 0")

    @classmethod
    def matching_cem(cls, cem_config, **changes) -> PPOConfig:
        """The PPO config with CEM's simulation budget: n_iterations = CEM iterations x plans.

        >>> from cc_drake.planners import CEMConfig
        >>> PPOConfig.matching_cem(CEMConfig(n_plans=5, n_iterations=100)).n_iterations
        500
        """
        n_iterations = int(cem_config.n_iterations) * int(cem_config.n_plans)
        return cls(**{"n_iterations": n_iterations, "seed": int(cem_config.seed), **changes})

    def sb3_kwargs(self) -> dict[str, Any]:
        """Keyword arguments of ``stable_baselines3.PPO`` (besides policy and env)."""
        arch = list(self.net_arch)
        return dict(
            n_steps=HORIZON, batch_size=HORIZON, n_epochs=self.n_epochs, gamma=self.gamma,
            gae_lambda=self.gae_lambda, learning_rate=self.learning_rate,
            ent_coef=self.ent_coef, vf_coef=self.vf_coef, max_grad_norm=self.max_grad_norm,
            clip_range=self.clip_range, normalize_advantage=False, seed=self.seed,
            device="cpu", verbose=0, policy_kwargs=dict(net_arch=dict(pi=arch, vf=arch)),
        )


@dataclass(frozen=True)
class PPOIterationRecord:
    """One training iteration (a row of the learning curve).

    iteration: 0-based. reward: the batch episode's R. f1, silhouette: its F1 and silhouette (NaN if
    the reward function gave none). n_failed: failed episodes in the batch. degenerate:
    the scorer's reason for a worst result, or None. best_so_far: best reward up to here.
    """

    iteration: int
    reward: float
    f1: float
    silhouette: float
    n_failed: int
    degenerate: str | None
    best_so_far: float

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)


@dataclass(frozen=True)
class PPOResult:
    """The outcome of training.

    policy_plan: (6, 9) the deterministic policy's actions on the training batch, with
    policy_reward and policy_info (c, s, n_failed, degenerate). best_plan, best_reward,
    best_info, best_iteration: the best (stochastic) training episode. history: one record
    per iteration. timing: seconds spent collecting episodes (simulation + scoring +
    policy forward passes) and in the network updates by this planner object (this
    session only: a resumed run counts from its restart).
    """

    policy_plan: np.ndarray
    policy_reward: float
    policy_info: dict[str, Any]
    best_plan: np.ndarray | None
    best_reward: float
    best_info: dict[str, Any]
    best_iteration: int
    history: list[PPOIterationRecord]
    timing: dict[str, float]


def rollout_policy(model, env) -> tuple[np.ndarray, float, dict[str, Any]]:
    """One episode of ``model``'s deterministic policy on ``env``: (plan (6, 9), reward, info).

    The plan is the 6 actions taken (a closed-loop policy acts on what the batch does, so
    the plan depends on the batch); replaying it open loop gives the same trajectories.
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
            if k not in ("n_iterations", "checkpoint_every")}  # JSON data: lists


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


class _IterationRecorder(BaseCallback):
    """Records each finished batch episode and times collection against updates."""

    def __init__(self, planner: PPOPlanner):
        super().__init__(verbose=0)
        self._planner = planner
        self._mark: float | None = None

    def _Lap(self, key: str) -> None:
        now = time.perf_counter()
        if self._mark is not None:
            self._planner.timing[key] += now - self._mark
        self._mark = now

    def _on_training_start(self) -> None:
        self._mark = None

    def _on_rollout_start(self) -> None:
        self._Lap("update_seconds")

    def _on_step(self) -> bool:
        if self.locals["dones"][0]:
            self._planner._Record(self.locals["infos"][0])
        return True

    def _on_rollout_end(self) -> None:
        self._Lap("collect_seconds")

    def _on_training_end(self) -> None:
        self._Lap("update_seconds")


class PPOPlanner:
    """PPO over a :class:`cc_drake.rl.CausalCuriosityEnv` (or any env with its spaces).

    >>> planner = PPOPlanner(PPOConfig(n_iterations=500))
    >>> planner.config.sb3_kwargs()["n_steps"], planner.config.sb3_kwargs()["batch_size"]
    (6, 6)

    :meth:`train` does everything (optionally checkpointing to a folder). The steps it is
    made of, for drivers with their own checkpoints: :meth:`setup` (a new model, or one
    restored from a :meth:`snapshot`), :meth:`learn` (iterations), :meth:`snapshot`,
    :meth:`result`. SB3 draws from the global Python, numpy and torch generators: the
    planner keeps its own states of them and swaps them in only inside these methods, so
    the caller's generators and torch thread count are left as they were.
    """

    def __init__(self, config: PPOConfig | None = None):
        self.config = config if config is not None else PPOConfig()
        self.model = None
        self.history: list[PPOIterationRecord] = []
        self.timing = {"collect_seconds": 0.0, "update_seconds": 0.0}
        self._best_plan: np.ndarray | None = None
        self._best_reward = math.nan
        self._best_info: dict[str, Any] = {}
        self._best_iteration = -1
        self._rng: dict[str, Any] | None = None
        self._recorder = _IterationRecorder(self)

    @property
    def iteration(self) -> int:
        """Iterations done (records in the history)."""
        return len(self.history)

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

        ValueError if the snapshot was written with other settings (all but
        ``n_iterations`` and ``checkpoint_every`` must match) or is beyond n_iterations.
        """
        with self._GlobalState():
            if snapshot is None:
                self.model = PPO("MlpPolicy", env, **self.config.sb3_kwargs())
            else:
                self._Restore(env, pickle.loads(snapshot))

    def learn(self, n_iterations: int) -> list[PPOIterationRecord]:
        """Runs ``n_iterations`` more iterations (capped at config.n_iterations); their records."""
        if self.model is None:
            raise RuntimeError("PPOPlanner.learn: call setup first")
        start = self.iteration
        count = min(int(n_iterations), self.config.n_iterations - start)
        if count <= 0:
            return []
        with self._GlobalState():
            self.model.learn(HORIZON * count, callback=self._recorder, log_interval=None,
                             reset_num_timesteps=False)
        if self.iteration != start + count:
            raise RuntimeError(f"PPO: {self.iteration - start} episodes in {count} "
                               "iterations; the env must end every episode at step 6")
        return self.history[start:]

    def snapshot(self) -> bytes:
        """Everything to resume from here, as bytes: the SB3 model (``model.save``), the
        generator states, the history and the best plan (see the module doc)."""
        buffer = io.BytesIO()
        self.model.save(buffer)
        payload = {
            "version": _CHECKPOINT_VERSION, "config": dataclasses.asdict(self.config),
            "iteration": self.iteration, "model": buffer.getvalue(), "rng": self._rng,
            "history": [record.to_dict() for record in self.history],
            "best": (None if self._best_plan is None else self._best_plan.tolist(),
                     self._best_reward, dict(self._best_info), self._best_iteration),
        }
        return pickle.dumps(payload, protocol=pickle.HIGHEST_PROTOCOL)

    def _Restore(self, env, payload: Mapping[str, Any]) -> None:
        config, written = resume_fields(self.config), resume_fields(payload.get("config"))
        if payload.get("version") != _CHECKPOINT_VERSION or written != config:
            raise ValueError(f"PPO snapshot written with config {written}, not {config}")
        if payload["iteration"] > self.config.n_iterations:
            raise ValueError(f"PPO snapshot at iteration {payload['iteration']}, beyond "
                             f"n_iterations = {self.config.n_iterations}")
        # load() re-seeds the generators (SB3's _setup_model) and resets the env: both
        # then are exactly as after the snapshot's iteration, when the env had just reset.
        self.model = PPO.load(io.BytesIO(payload["model"]), env=env, device="cpu")
        _restore_rng(payload["rng"])
        self.history = [PPOIterationRecord(**record) for record in payload["history"]]
        plan, self._best_reward, self._best_info, self._best_iteration = payload["best"]
        self._best_plan = None if plan is None else np.array(plan, dtype=float)

    def _Record(self, info: Mapping[str, Any]) -> None:
        values = _info_values(info)
        reward = float(info.get("reward", math.nan))
        if math.isfinite(reward) and not reward <= self._best_reward:  # NaN best: none yet
            self._best_plan = np.array(info["plan"], dtype=float)
            self._best_reward, self._best_info = reward, values
            self._best_iteration = self.iteration
        self.history.append(PPOIterationRecord(
            iteration=self.iteration, reward=reward, f1=values["f1"], silhouette=values["silhouette"],
            n_failed=values["n_failed"], degenerate=values["degenerate"],
            best_so_far=self._best_reward,
        ))

    def plan_on(self, env) -> tuple[np.ndarray, float, dict[str, Any]]:
        """The policy's deterministic (plan (6, 9), reward, info) on ``env``'s batch.

        ``env`` is reset afterwards: if it is the training env, SB3 expects it at the
        start of an episode, so training can go on exactly as if this had not run.
        """
        if self.model is None:
            raise RuntimeError("PPOPlanner.plan_on: call setup first")
        with self._GlobalState():
            out = rollout_policy(self.model, env)
            env.reset()
        return out

    def result(self, env) -> PPOResult:
        """The result so far; runs the deterministic policy once on ``env``'s batch."""
        plan, reward, info = self.plan_on(env)
        return PPOResult(
            policy_plan=plan, policy_reward=reward, policy_info=info,
            best_plan=None if self._best_plan is None else self._best_plan.copy(),
            best_reward=self._best_reward, best_info=dict(self._best_info),
            best_iteration=self._best_iteration, history=list(self.history),
            timing=dict(self.timing),
        )

    def save_policy(self, path: str | os.PathLike) -> Path:
        """Writes the model (``model.save``: a zip, ``stable_baselines3.PPO.load`` reads it)."""
        if self.model is None:
            raise RuntimeError("PPOPlanner.save_policy: call setup first")
        path = Path(path)
        self.model.save(path)
        return path

    def train(self, env, *, state_dir: str | os.PathLike | None = None,
              callback: Callable[[PPOIterationRecord], None] | None = None) -> PPOResult:
        """Trains for ``config.n_iterations`` batch episodes, resuming from ``state_dir``.

        Args:
            env: the training environment (its batch = fit + evaluation objects).
            state_dir: where ``ppo_checkpoint.pkl`` lives (a :meth:`snapshot`, replaced
                atomically every ``checkpoint_every`` iterations and at the end); None:
                no checkpoints.
            callback: called with each iteration's record, in order, once the
                checkpoint holding it is written.
        Returns:
            The result; the deterministic policy's plan costs one more batch episode.
        """
        path = None if state_dir is None else Path(state_dir) / CHECKPOINT_NAME
        snapshot = path.read_bytes() if path is not None and path.exists() else None
        self.setup(env, snapshot)
        every = self.config.checkpoint_every
        while self.iteration < self.config.n_iterations:
            records = self.learn(every - self.iteration % every)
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



def experiment_planner(config):
    """The PPO planner of an experiment config (``cc-drake experiment --planner ppo``):
    a :class:`cc_drake.rl.experiment_planner.ExperimentPPO`."""
    from cc_drake.rl.experiment_planner import ExperimentPPO

    return ExperimentPPO(n_iterations=config.ppo.n_iterations)
