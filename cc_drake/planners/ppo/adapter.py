"""PPO as a planner of the experiment runner (``cc-drake experiment --planner ppo``).

:class:`PPOPlanner` satisfies :class:`cc_drake.planners.protocol.Planner`,
shaped like :class:`cc_drake.planners.cem.adapter.CEMPlanner`: it trains a
:class:`cc_drake.planners.ppo.algorithm.PPO` on a :class:`cc_drake.rl.CausalCuriosityEnv`
over the problem's engine (fit + eval objects), scored by the problem's objective. One
runner iteration is one PPO update (``episodes_per_update`` batch episodes, as one CEM
iteration is ``n_plans`` plans); after each, a snapshot and the iteration's row go
through the runner's checkpoint store. The reported plan is an open-loop (6, 9) plan
chosen on the fit and eval objects only (``PPOConfig.report``); the runner then tests it
exactly as CEM's best plan. Files in the seed's folder besides the runner's:
``ppo_state_<update>.pkl`` (the latest snapshot), ``learning_curve.csv`` (one row per
batch episode), ``ppo_updates.csv`` (one row per update: advantage and policy
statistics), ``policy.zip`` and ``ppo_summary.json``. Importing this module imports
torch and stable-baselines3 (a missing one is a ModuleNotFoundError here, before any
simulation).

:class:`FrozenPPOPlanner` (``--planner ppo-frozen``) is the control without
learning: the same config, episodes and files, but no gradient step
(``PPO(config, frozen=True)``): every episode samples the initial policy.
"""

from __future__ import annotations

import dataclasses
import hashlib
import math
import time
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from cc_drake.planners.ppo.algorithm import POLICY_NAME, PPO, resume_fields
from cc_drake.planners.ppo.config import PPOConfig
from cc_drake.planners.protocol import Checkpoint, IterationRow, SearchOutcome, SearchProblem

__all__ = ["CURVE_NAME", "SUMMARY_NAME", "UPDATES_NAME", "FrozenPPOPlanner", "PPOPlanner"]

SNAPSHOT_PATTERN = "ppo_state_{:06d}.pkl"
CURVE_NAME = "learning_curve.csv"
CURVE_COLUMNS = ("iteration", "update", "reward", "f1", "silhouette", "n_failed", "best_so_far")
"""learning_curve.csv: one row per batch episode (iteration = episode, 0-based)."""
UPDATES_NAME = "ppo_updates.csv"
SUMMARY_NAME = "ppo_summary.json"
SNAPSHOT_KEYS = ("file", "sha256", "iteration", "update", "config")
"""The checkpoint state: {"ppo": {file name, its SHA-256, episodes, updates, resume_fields}}."""


class _ObjectiveReward:
    """The runner's scoring (``PlanObjective.score_rollout``) as the env's reward."""

    def __init__(self, objective):
        self.objective = objective

    def __call__(self, result) -> tuple[float, dict[str, Any]]:
        score = self.objective.score_rollout(result)
        return float(score.reward), {"f1": score.f1, "silhouette": score.silhouette,
                                     "degenerate": score.degenerate}


class PPOPlanner:
    """The runner's PPO: ``search(problem, *, checkpoint, callback)``.

    config: a :class:`~cc_drake.planners.ppo.config.PPOConfig` (e.g. ``ppo_preset("default",
    n_iterations=...)``); its seed is replaced by the problem's (derived per cell and
    seed). ``n_iterations`` (the runner's iterations, one row each) is the number of
    PPO updates, ``config.n_iterations / config.episodes_per_update``.
    """

    name = "ppo"
    frozen = False
    """Whether the policy is never updated (:class:`FrozenPPOPlanner`)."""

    def __init__(self, config: PPOConfig):
        config.validate()
        self.settings = config
        self.n_iterations = config.n_updates

    def config(self, seed: int) -> PPOConfig:
        """The PPOConfig of one cell and seed (checkpoints after every update)."""
        return dataclasses.replace(self.settings, seed=int(seed), checkpoint_every=1)

    def check_state(self, state: Mapping[str, Any], *, seed: int) -> None:
        """ValueError unless ``state`` is a PPO snapshot reference for this seed."""
        entry = state.get("ppo") if isinstance(state, Mapping) else None
        if not isinstance(entry, Mapping) or not set(SNAPSHOT_KEYS) <= set(entry):
            raise ValueError("its state is not a PPO state")
        expected = resume_fields(self.config(seed))
        if entry["config"] != expected:
            raise ValueError(f"its PPO config {entry['config']} is not {expected}")
        update = entry["update"]
        if not (type(update) is int and 0 <= update <= self.n_iterations):
            raise ValueError(f"its PPO update {update!r} is not in [0, {self.n_iterations}]")

    def search(self, problem: SearchProblem, *, checkpoint: Checkpoint,
               callback: Callable[[IterationRow], None] | None = None) -> SearchOutcome:
        """Train (or resume) to ``n_iterations`` updates; the reported open-loop plan."""
        from cc_drake.rl import CausalCuriosityEnv

        config = self.config(problem.seed)
        ppo = PPO(config, frozen=self.frozen)
        env = CausalCuriosityEnv(problem.engine, reward_fn=_ObjectiveReward(problem.objective),
                                 observation=config.observation)
        state = checkpoint.load()
        try:
            if state is not None:
                self.check_state(state, seed=problem.seed)
            ppo.setup(env, None if state is None else _snapshot(state, checkpoint))
        except ValueError as error:
            raise checkpoint.fail(str(error)) from None
        checkpoint.directory.mkdir(parents=True, exist_ok=True)
        _remove_stale(checkpoint, state)
        while ppo.update < self.n_iterations:
            self._Iterate(ppo, env, problem, checkpoint, callback)
        start = time.perf_counter()
        result = ppo.result(env)  # + 1 batch episode: the deterministic policy
        problem.objective.sim_seconds += env.sim_seconds  # env counts from its creation
        ppo.save_policy(checkpoint.directory / POLICY_NAME)
        _write_summary(checkpoint, config, result,
                       policy_seconds=time.perf_counter() - start, frozen=self.frozen)
        return SearchOutcome(
            best_plan=result.plan, best_reward=result.plan_reward,
            best_info={k: result.plan_info[k] for k in ("f1", "silhouette", "n_failed")},
            best_iteration=_update_of(result, config), rows=list(checkpoint.rows),
        )

    def _Iterate(self, ppo, env, problem, checkpoint, callback) -> None:
        start, sim, score = time.perf_counter(), env.sim_seconds, env.reward_seconds
        records = ppo.learn(1)
        name = SNAPSHOT_PATTERN.format(ppo.update)
        data = ppo.snapshot()
        checkpoint.write_bytes(name, data)
        rewards = np.array([r.reward for r in records])
        finite = np.isfinite(rewards)
        best = records[int(np.nanargmax(rewards))] if finite.any() else records[0]
        row = IterationRow(
            iteration=ppo.update - 1,
            best_reward=best.reward if finite.any() else math.nan,
            mean_reward=float(rewards[finite].mean()) if finite.any() else math.nan,
            elite_rewards=(), f1=best.f1, silhouette=best.silhouette,
            best_so_far=records[-1].best_so_far, n_failed=sum(r.n_failed for r in records),
            seconds=time.perf_counter() - start, sim_seconds=env.sim_seconds - sim,
            score_seconds=env.reward_seconds - score,
        )
        checkpoint.save({"ppo": {"file": name, "sha256": hashlib.sha256(data).hexdigest(),
                                 "iteration": ppo.iteration, "update": ppo.update,
                                 "config": resume_fields(ppo.config)}}, row)
        _remove_stale(checkpoint, {"ppo": {"file": name}})
        _write_curves(checkpoint, ppo)
        if callback is not None:
            callback(row)


class FrozenPPOPlanner(PPOPlanner):
    """PPO without updates: the episodes of :class:`PPOPlanner` (same config,
    seed and budget) drawn from the initial policy, which no gradient step changes; the
    reported plan is chosen the same way (``PPOConfig.report``)."""

    name = "ppo-frozen"
    frozen = True


def _snapshot(state, checkpoint) -> bytes:
    """The snapshot bytes a checked ``state`` refers to; ValueError if it is gone."""
    path = checkpoint.directory / state["ppo"]["file"]
    data = path.read_bytes() if path.exists() else b""
    if hashlib.sha256(data).hexdigest() != state["ppo"]["sha256"]:
        raise ValueError(f"{path.name} is missing or does not match its hash")
    if state["ppo"]["update"] != len(checkpoint.rows):
        raise ValueError(f"its PPO state is at update {state['ppo']['update']} "
                         f"but it has {len(checkpoint.rows)} rows")
    return data


def _update_of(result, config: PPOConfig) -> int:
    """The runner's iteration (update) where the reported plan was found."""
    if result.plan_source == "episode":
        return result.plan_iteration // config.episodes_per_update
    return config.n_updates - 1


def _remove_stale(checkpoint, state) -> None:
    """Deletes snapshots other than the one ``state`` refers to (left by a killed run)."""
    keep = None if state is None else state["ppo"]["file"]
    for path in checkpoint.directory.glob("ppo_state_*.pkl"):
        if path.name != keep:
            path.unlink()


def _write_curves(checkpoint: Checkpoint, ppo: PPO) -> None:
    checkpoint.write_rows(CURVE_NAME, CURVE_COLUMNS,
                          [[getattr(r, k) for k in CURVE_COLUMNS] for r in ppo.history])
    if ppo.updates:
        columns = list(ppo.updates[0].to_dict())
        checkpoint.write_rows(UPDATES_NAME, columns,
                              [list(r.to_dict().values()) for r in ppo.updates])


def _write_summary(checkpoint: Checkpoint, config: PPOConfig, result, *,
                   policy_seconds: float, frozen: bool) -> None:
    checkpoint.write_json(SUMMARY_NAME, {
        "frozen": frozen,
        "reported_plan": result.plan.tolist(),
        "reported_source": result.plan_source,
        "reported_iteration": result.plan_iteration,
        "reported_reward_training_batch": result.plan_reward,
        "reported_info_training_batch": result.plan_info,
        "policy_plan_training_batch": result.policy_plan.tolist(),
        "policy_reward_training_batch": result.policy_reward,
        "policy_info_training_batch": result.policy_info,
        "best_training_plan": None if result.best_plan is None else result.best_plan.tolist(),
        "best_training_reward": result.best_reward,
        "best_training_info": result.best_info,
        "best_training_iteration": result.best_iteration,
        "episodes": len(result.history),
        "updates": len(result.updates),
        "config": dataclasses.asdict(config),
        "timing_this_session": {**result.timing, "policy_episode_seconds": policy_seconds},
    })
