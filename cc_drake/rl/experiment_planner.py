"""PPO as a planner of the experiment runner (``cc-drake experiment --planner ppo``).

:class:`ExperimentPPO` satisfies :class:`cc_drake.experiment.protocol.Planner`; the
runner gets it from ``cc_drake.planners.ppo.experiment_planner(config)``. It trains a
:class:`cc_drake.planners.ppo.PPOPlanner` on a :class:`cc_drake.rl.CausalCuriosityEnv`
over the runner's engine (fit + eval objects), scored by the runner's objective, and
checkpoints after every iteration through the runner's checkpoint store. Files in the
seed's folder besides the runner's: ``ppo_state_<iteration>.pkl`` (the latest snapshot),
``learning_curve.csv``, ``policy.zip`` and ``ppo_summary.json``.
"""

from __future__ import annotations

import hashlib
import time
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from cc_drake.planners.ppo import (
    POLICY_NAME,
    PPOConfig,
    PPOIterationRecord,
    PPOPlanner,
    PPOResult,
    resume_fields,
)

__all__ = ["CURVE_NAME", "SUMMARY_NAME", "ExperimentPPO"]

SNAPSHOT_PATTERN = "ppo_state_{:06d}.pkl"
CURVE_NAME = "learning_curve.csv"
SUMMARY_NAME = "ppo_summary.json"
SNAPSHOT_KEYS = ("file", "sha256", "iteration", "config")
"""The checkpoint state: {"ppo": {file name, its SHA-256, iteration, resume_fields}}."""


class _ObjectiveReward:
    """The runner's scoring (``PlanObjective.score_rollout``) as the env's reward."""

    def __init__(self, objective):
        self.objective = objective

    def __call__(self, result) -> tuple[float, dict[str, Any]]:
        score = self.objective.score_rollout(result)
        return float(score.reward), {"f1": score.f1, "silhouette": score.silhouette, "degenerate": score.degenerate}


class ExperimentPPO:
    """PPO for the experiment runner: ``search(problem, *, checkpoint, callback)``.

    Every iteration: one batch episode on the problem's engine (fit + eval objects) and
    one update; then a snapshot ``ppo_state_<iteration>.pkl`` in the checkpoint folder
    and ``checkpoint.save`` of its name and hash (the previous snapshot is removed), and
    ``learning_curve.csv``. At the end: ``policy.zip``, ``ppo_summary.json`` and the plan:
    the deterministic policy's 6 actions on the batch fit + test objects (the training
    batch with the eval objects replaced by the test ones), which the runner replays and
    scores like CEM's best plan. ``ppo_summary.json`` also holds the test scores of that
    plan (from the closed-loop episode: equal to the runner's) and of the best training
    episode's plan. The outcome's reward and info are those of the deterministic policy
    on the training batch.
    """

    name = "ppo"

    def __init__(self, *, n_iterations: int):
        self.n_iterations = int(n_iterations)

    def config(self, seed: int) -> PPOConfig:
        return PPOConfig(n_iterations=self.n_iterations, checkpoint_every=1, seed=int(seed))

    def check_state(self, state: Mapping[str, Any], *, seed: int) -> None:
        """ValueError unless ``state`` is a PPO snapshot reference for this seed."""
        entry = state.get("ppo") if isinstance(state, Mapping) else None
        if not isinstance(entry, Mapping) or not set(SNAPSHOT_KEYS) <= set(entry):
            raise ValueError("its state is not a PPO state")
        expected = resume_fields(self.config(seed))
        if entry["config"] != expected:
            raise ValueError(f"its PPO config {entry['config']} is not {expected}")
        iteration = entry["iteration"]
        if not (type(iteration) is int and 0 <= iteration <= self.n_iterations):
            raise ValueError(f"its PPO iteration {iteration!r} is not in [0, {self.n_iterations}]")

    def _Snapshot(self, state, checkpoint) -> bytes:
        """The snapshot bytes a checked ``state`` refers to; ValueError if it is gone."""
        path = checkpoint.directory / state["ppo"]["file"]
        data = path.read_bytes() if path.exists() else b""
        if hashlib.sha256(data).hexdigest() != state["ppo"]["sha256"]:
            raise ValueError(f"{path.name} is missing or does not match its hash")
        if state["ppo"]["iteration"] != len(checkpoint.rows):
            raise ValueError(f"its PPO state is at iteration {state['ppo']['iteration']} "
                             f"but it has {len(checkpoint.rows)} rows")
        return data

    def search(self, problem, *, checkpoint, callback=None):
        """Train (or resume) to ``n_iterations``; the policy's plan on the test batch."""
        from cc_drake.experiment.protocol import SearchOutcome
        from cc_drake.rl import CausalCuriosityEnv

        planner = PPOPlanner(self.config(problem.seed))
        env = CausalCuriosityEnv(problem.engine, reward_fn=_ObjectiveReward(problem.objective))
        state = checkpoint.load()
        try:
            if state is not None:
                self.check_state(state, seed=problem.seed)
            planner.setup(env, None if state is None else self._Snapshot(state, checkpoint))
        except ValueError as error:
            raise checkpoint.fail(str(error)) from None
        _remove_stale(checkpoint, state)
        while planner.iteration < self.n_iterations:
            self._Iterate(planner, env, problem, checkpoint, callback)
        training = planner.result(env)
        planner.save_policy(checkpoint.directory / POLICY_NAME)
        plan, test_scores = self._TestPlan(planner, problem, checkpoint, training.best_plan)
        _write_summary(checkpoint.directory / SUMMARY_NAME, planner, training, plan, test_scores)
        return SearchOutcome(
            best_plan=plan, best_reward=training.policy_reward,
            best_info={k: training.policy_info[k] for k in ("f1", "silhouette", "n_failed")},
            best_iteration=self.n_iterations - 1, rows=list(checkpoint.rows),
        )

    def _Iterate(self, planner, env, problem, checkpoint, callback) -> None:
        from cc_drake.experiment.files import write_bytes_atomic
        from cc_drake.experiment.protocol import IterationRow

        start, sim, score = time.perf_counter(), env.sim_seconds, env.reward_seconds
        (record,) = planner.learn(1)
        name = SNAPSHOT_PATTERN.format(planner.iteration)
        data = planner.snapshot()
        write_bytes_atomic(checkpoint.directory / name, data)
        problem.objective.sim_seconds += env.sim_seconds - sim  # the runner's time totals
        row = IterationRow(
            iteration=record.iteration, best_reward=record.reward, mean_reward=record.reward,
            elite_rewards=(), f1=record.f1, silhouette=record.silhouette, best_so_far=record.best_so_far,
            n_failed=record.n_failed, seconds=time.perf_counter() - start,
            sim_seconds=env.sim_seconds - sim, score_seconds=env.reward_seconds - score,
        )
        checkpoint.save({"ppo": {"file": name, "sha256": hashlib.sha256(data).hexdigest(),
                                 "iteration": planner.iteration,
                                 "config": resume_fields(planner.config)}}, row)
        _remove_stale(checkpoint, {"ppo": {"file": name}})
        _write_curve(checkpoint.directory / CURVE_NAME, planner.history)
        if callback is not None:
            callback(row)

    def _TestPlan(self, planner, problem, checkpoint, best_plan) -> tuple[np.ndarray, dict]:
        """The policy's plan on the batch fit + test, and the test scores of that plan
        and of ``best_plan`` (the best training episode's), as the runner scores them."""
        from cc_drake.rl import CausalCuriosityEnv, ScorerReward
        from cc_drake.rollout import RolloutEngine

        test = getattr(problem, "test", None)
        if test is None:  # the runner's scenario.yaml redraws exactly this seed's objects
            from cc_drake.scenarios import load_scenario, sample_object_sets

            test = sample_object_sets(load_scenario(checkpoint.directory / "scenario.yaml")).test
        engine = RolloutEngine(problem.fit.factors + test.factors,
                               backend=problem.engine.backend, workers=problem.engine.workers)
        score = ScorerReward(problem.scorer, problem.fit.labels, test.labels)
        with CausalCuriosityEnv(engine, reward_fn=score, owns_engine=True) as env:
            plan, reward, info = planner.plan_on(env)
            scores = {"policy_plan": {"reward": reward, **info}}
            if best_plan is not None:
                reward, info = score(engine.run(best_plan)[0])
                scores["best_training_plan"] = {"reward": reward, **info}
        return plan, scores

def _remove_stale(checkpoint, state) -> None:
    """Deletes snapshots other than the one ``state`` refers to (left by a killed run)."""
    keep = None if state is None else state["ppo"]["file"]
    for path in checkpoint.directory.glob("ppo_state_*.pkl"):
        if path.name != keep:
            path.unlink()


def _write_curve(path: Path, history: list[PPOIterationRecord]) -> None:
    from cc_drake.experiment.files import write_csv_atomic

    columns = ("iteration", "reward", "f1", "silhouette", "n_failed")
    write_csv_atomic(path, columns, [[getattr(r, k) for k in columns] for r in history])


def _write_summary(path: Path, planner: PPOPlanner, training: PPOResult, plan,
                   test_scores: dict) -> None:
    from cc_drake.experiment.files import write_json_atomic

    write_json_atomic(path, {
        "test_batch_plan": np.asarray(plan).tolist(),
        "test_scores": test_scores,
        "policy_plan_training_batch": training.policy_plan.tolist(),
        "policy_reward_training_batch": training.policy_reward,
        "policy_info_training_batch": training.policy_info,
        "best_training_plan": None if training.best_plan is None else training.best_plan.tolist(),
        "best_training_reward": training.best_reward,
        "best_training_info": training.best_info,
        "best_training_iteration": training.best_iteration,
        "iterations": planner.iteration,
        "sb3": {k: v for k, v in planner.config.sb3_kwargs().items() if k != "verbose"},
        "timing_this_session": training.timing,
    })
