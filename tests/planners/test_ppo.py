"""Tests of the PPO planner: settings, determinism, resume (real simulations, tiny budgets)."""

import dataclasses

import numpy as np
import pytest
import torch

from cc_drake.planners import CEMConfig, PPOConfig, PPOPlanner
from cc_drake.rl import CausalCuriosityEnv
from cc_drake.scenarios import get_scenario, sample_object_sets

TINY = PPOConfig(n_iterations=3, checkpoint_every=2, seed=0)


@pytest.fixture(scope="module")
def env():
    sets = sample_object_sets(get_scenario("rq1/mass"), seed=0, fit=(1, 1), eval=(1, 2))
    env = CausalCuriosityEnv.from_objects(sets.fit, sets.eval, backend="serial")
    yield env
    env.close()


@pytest.fixture(scope="module")
def uninterrupted(env, tmp_path_factory):
    planner = PPOPlanner(TINY)
    state_dir = tmp_path_factory.mktemp("uninterrupted")
    records = []
    result = planner.train(env, state_dir=state_dir, callback=records.append)
    return planner, result, records, state_dir


def curve(result):
    return [dataclasses.astuple(record) for record in result.history]


def parameters(planner):
    return {k: v.clone() for k, v in planner.model.policy.state_dict().items()}


def assert_same_run(planner_a, result_a, planner_b, result_b):
    assert curve(result_a) == curve(result_b)
    np.testing.assert_array_equal(result_a.policy_plan, result_b.policy_plan)
    np.testing.assert_array_equal(result_a.best_plan, result_b.best_plan)
    assert result_a.policy_reward == result_b.policy_reward
    a, b = parameters(planner_a), parameters(planner_b)
    assert a.keys() == b.keys() and all(torch.equal(a[k], b[k]) for k in a)


def test_defaults_are_the_paper_settings():
    config = PPOConfig()
    kwargs = config.sb3_kwargs()
    assert config.n_iterations == 500
    assert (kwargs["gamma"], kwargs["ent_coef"], kwargs["learning_rate"]) == (0.9995, 0.0, 5e-5)
    assert (kwargs["vf_coef"], kwargs["max_grad_norm"], kwargs["n_epochs"]) == (0.5, 10.0, 4)
    assert kwargs["policy_kwargs"] == {"net_arch": {"pi": [256, 128], "vf": [256, 128]}}
    assert (kwargs["n_steps"], kwargs["batch_size"], kwargs["normalize_advantage"]) == (6, 6, False)
    assert PPOConfig.matching_cem(CEMConfig()).n_iterations == 500  # 100 x 5 plans
    assert PPOConfig.matching_cem(CEMConfig(n_plans=4, n_iterations=3, seed=2)).seed == 2
    with pytest.raises(ValueError, match="n_iterations"):
        PPOConfig(n_iterations=0)
    with pytest.raises(ValueError, match="gamma"):
        PPOConfig(gamma=1.5)


def test_training_records_every_iteration_and_the_best_plan(uninterrupted, env):
    planner, result, records, state_dir = uninterrupted
    assert [r.iteration for r in result.history] == [0, 1, 2] and records == result.history
    rewards = [r.reward for r in result.history]
    assert result.best_reward == max(rewards) == result.history[-1].best_so_far
    assert result.best_iteration == rewards.index(max(rewards))
    assert result.best_plan.shape == result.policy_plan.shape == (6, 9)
    assert np.all(np.abs(result.policy_plan) <= 1.0)
    # The deterministic policy's plan, replayed open loop on the batch, gives its reward.
    assert planner.plan_on(env)[1] == result.policy_reward
    assert result.timing["update_seconds"] > 0 and result.timing["collect_seconds"] > 0
    assert (state_dir / "ppo_checkpoint.pkl").exists()


def test_same_seed_gives_the_same_curve_and_plan_and_restores_global_state(uninterrupted, env):
    planner, result, _, _ = uninterrupted
    np.random.seed(123)  # noqa: NPY002 (checks that training leaves the caller's state alone)
    before = np.random.get_state()[1].copy()  # noqa: NPY002
    threads = torch.get_num_threads()
    again = PPOPlanner(TINY)
    again.setup(env)
    again.learn(1)
    again.plan_on(env)  # a look at the policy mid-training changes nothing
    again.learn(5)  # capped at n_iterations
    assert_same_run(planner, result, again, again.result(env))
    np.testing.assert_array_equal(np.random.get_state()[1], before)  # noqa: NPY002
    assert torch.get_num_threads() == threads


def test_another_seed_gives_another_network(env):
    planners = [PPOPlanner(dataclasses.replace(TINY, seed=seed)) for seed in (0, 1, 0)]
    for planner in planners:
        planner.setup(env)
    weights = [parameters(planner) for planner in planners]
    assert all(torch.equal(weights[0][k], weights[2][k]) for k in weights[0])
    assert not torch.equal(weights[0]["action_net.weight"], weights[1]["action_net.weight"])


class Interrupt(Exception):
    pass


@pytest.mark.slow
def test_resume_equals_an_uninterrupted_run(uninterrupted, env, tmp_path):
    planner, result, _, finished_dir = uninterrupted
    score, calls = env.reward_fn, []

    def interrupted_score(episode):
        calls.append(1)
        if len(calls) == 3:  # during iteration 2, after the checkpoint of iterations 0-1
            raise Interrupt
        return score(episode)

    env.reward_fn = interrupted_score
    try:
        with pytest.raises(Interrupt):
            PPOPlanner(TINY).train(env, state_dir=tmp_path)
    finally:
        env.reward_fn = score
    with pytest.raises(ValueError, match="config"):
        PPOPlanner(dataclasses.replace(TINY, seed=5)).train(env, state_dir=tmp_path)
    resumed, records = PPOPlanner(TINY), []
    resumed_result = resumed.train(env, state_dir=tmp_path, callback=records.append)
    assert [r.iteration for r in records] == [2]
    assert_same_run(planner, result, resumed, resumed_result)
    # A finished run resumes to the same result without training again.
    finished, records = PPOPlanner(TINY), []
    assert_same_run(planner, result, finished, finished.train(env, state_dir=finished_dir,
                                                              callback=records.append))
    assert records == []


def experiment(out, *extra):
    from cc_drake.cli import main

    return main(["experiment", "rq1", "--planner", "ppo", "--factor", "mass", "--profile",
                 "quick", "--iterations", "1", "--plans", "2", "--objects", "2", "--out",
                 str(out), "--quiet", *extra])


def policy_weights(path):
    from stable_baselines3 import PPO

    return PPO.load(path, device="cpu").policy.state_dict()


@pytest.mark.slow
def test_cli_experiment_with_ppo_writes_the_results_and_resumes_exactly(tmp_path, monkeypatch):
    import json

    from cc_drake.rl.experiment_planner import ExperimentPPO

    # Budget: quick profile with CEM 2 plans x 1 iteration -> 2 PPO batch episodes.
    assert experiment(tmp_path / "a") == 0
    seed_dir = tmp_path / "a" / "cells" / "rq1_mass" / "seed_0"
    for name in ("policy.zip", "learning_curve.csv", "best_plan.npy", "test_scores.json",
                 "iterations.csv", "checkpoint.json", "ppo_summary.json"):
        assert (seed_dir / name).exists(), name
    assert [p.name for p in seed_dir.glob("ppo_state_*.pkl")] == ["ppo_state_000002.pkl"]
    curve = (seed_dir / "learning_curve.csv").read_text().splitlines()
    assert curve[0] == "iteration,reward,c,s,n_failed" and len(curve) == 3
    scores = json.loads((seed_dir / "test_scores.json").read_text())
    summary = json.loads((seed_dir / "ppo_summary.json").read_text())
    assert scores["planner"] == "ppo" and 0.0 <= scores["f1"] <= 1.0
    np.testing.assert_array_equal(np.load(seed_dir / "best_plan.npy"), summary["test_batch_plan"])
    # The closed-loop episode on fit + test objects scores exactly as the runner's replay.
    closed_loop = summary["test_scores"]["policy_plan"]
    assert (closed_loop["f1"], closed_loop["silhouette"], closed_loop["reward"]) == (
        scores["f1"], scores["silhouette"], scores["reward"])
    assert set(summary["test_scores"]["best_training_plan"]) >= {"f1", "silhouette", "reward", "degenerate"}
    assert "| mass |" in (tmp_path / "a" / "table.md").read_text().lower()
    with pytest.raises(ValueError, match="not a PPO state"):
        ExperimentPPO(n_iterations=2).check_state({"cem": {}}, seed=0)

    # Killed during iteration 1 (before its checkpoint), then rerun: the same results.
    snapshot, calls = PPOPlanner.snapshot, []

    def killed(self):
        calls.append(1)
        if len(calls) == 2:
            raise KeyboardInterrupt
        return snapshot(self)

    monkeypatch.setattr(PPOPlanner, "snapshot", killed)
    assert experiment(tmp_path / "b") == 130
    monkeypatch.setattr(PPOPlanner, "snapshot", snapshot)
    resumed_dir = tmp_path / "b" / "cells" / "rq1_mass" / "seed_0"
    assert len(json.loads((resumed_dir / "checkpoint.json").read_text())["rows"]) == 1
    assert experiment(tmp_path / "b") == 0
    assert_same_seed_results(seed_dir, resumed_dir)


def assert_same_seed_results(a, b):
    """Two seed folders hold the same results, wall-clock timings aside."""
    import json

    from cc_drake.experiment.protocol import ITERATION_COLUMNS

    assert (a / "learning_curve.csv").read_text() == (b / "learning_curve.csv").read_text()
    summaries = [json.loads((d / "ppo_summary.json").read_text()) for d in (a, b)]
    for summary in summaries:
        summary.pop("timing_this_session")
    assert summaries[0] == summaries[1]
    np.testing.assert_array_equal(np.load(a / "best_plan.npy"), np.load(b / "best_plan.npy"))
    scores = [json.loads((d / "test_scores.json").read_text()) for d in (a, b)]
    triples = [(score["f1"], score["silhouette"], score["reward"]) for score in scores]
    assert triples[0] == triples[1]
    timing = {"seconds", "sim_seconds", "score_seconds"}
    assert timing <= set(ITERATION_COLUMNS)
    rows = [[{k: v for k, v in row.items() if k not in timing}
             for row in json.loads((d / "checkpoint.json").read_text())["rows"]] for d in (a, b)]
    assert rows[0] == rows[1]
    weights = [policy_weights(d / "policy.zip") for d in (a, b)]
    assert all(torch.equal(weights[0][k], weights[1][k]) for k in weights[0])
