"""Tests of PPO (cc_drake.planners.ppo.algorithm): learning, determinism, resume.

Most run on the Drake-free synthetic objective (:mod:`cc_drake.rl.synthetic`, best plan
known, in seconds); one module fixture runs real simulations at a tiny budget.
"""

import dataclasses

import numpy as np
import pytest
import torch

from cc_drake.planners import PPO, PPOConfig
from cc_drake.planners.ppo.config import ppo_preset
from cc_drake.rl import CausalCuriosityEnv
from cc_drake.rl.synthetic import QuadraticObjective, SyntheticEngine, known_best_plan

SMALL = ppo_preset("default", n_iterations=6, episodes_per_update=2, checkpoint_every=2)
"""3 updates of 2 episodes, checkpoints after updates 2 and 3."""


def synthetic_env(config: PPOConfig, objective=None) -> CausalCuriosityEnv:
    objective = QuadraticObjective(known_best_plan()) if objective is None else objective
    return CausalCuriosityEnv(SyntheticEngine(4), reward_fn=objective,
                              observation=config.observation)


def curve(result):
    return [dataclasses.astuple(record) for record in result.history]


def parameters(planner):
    return {k: v.clone() for k, v in planner.model.policy.state_dict().items()}


def assert_same_run(planner_a, result_a, planner_b, result_b):
    assert curve(result_a) == curve(result_b)
    assert result_a.updates == result_b.updates
    np.testing.assert_array_equal(result_a.plan, result_b.plan)
    np.testing.assert_array_equal(result_a.policy_plan, result_b.policy_plan)
    np.testing.assert_array_equal(result_a.best_plan, result_b.best_plan)
    assert (result_a.policy_reward, result_a.plan_source) == (result_b.policy_reward,
                                                              result_b.plan_source)
    a, b = parameters(planner_a), parameters(planner_b)
    assert a.keys() == b.keys() and all(torch.equal(a[k], b[k]) for k in a)


def test_an_env_with_another_observation_is_refused():
    env = synthetic_env(ppo_preset("paper"))  # "batch": 36 numbers
    with pytest.raises(ValueError, match=r"shape \(36,\), not \(7,\)"):
        PPO(ppo_preset("default")).setup(env)


# --- learning on the synthetic objective ----------------------------------------------


def deterministic_rewards(config: PPOConfig, objective) -> list[float]:
    """The deterministic policy's reward before training and after each update."""
    env = synthetic_env(config, objective)
    planner = PPO(config)
    planner.setup(env)
    rewards = [planner.plan_on(env)[1]]
    while planner.update < config.n_updates:
        planner.learn(1)
        rewards.append(planner.plan_on(env)[1])
    return rewards


def test_the_default_configuration_improves_the_deterministic_policy():
    # The best plan (entries ±0.8) scores 1, the all-zero plan (the untrained policy) 0.
    # (With best entries ±0.5, closer than the exploration std 1, the default climbs to
    # ~0.15 in 25 episodes and falls back: docs/ppo.md.)
    objective = QuadraticObjective(known_best_plan(amplitude=0.8))
    rewards = deterministic_rewards(ppo_preset("default", seed=0), objective)
    assert len(rewards) == 11 and abs(rewards[0]) < 0.01
    assert rewards[-1] > 0.1 and np.mean(rewards[-3:]) > np.mean(rewards[1:4]) + 0.05
    # At the same budget the paper's settings hardly leave the zero plan.
    paper = deterministic_rewards(ppo_preset("paper", n_iterations=50, seed=0), objective)
    assert max(abs(r) for r in paper) < 0.05


def test_update_records_show_where_the_policy_is():
    planner = PPO(SMALL)
    result = planner.train(synthetic_env(SMALL))
    assert [u.update for u in result.updates] == [0, 1, 2]
    assert [r.update for r in result.history] == [0, 0, 1, 1, 2, 2]
    first = result.updates[0]
    assert first.reward_max == max(r.reward for r in result.history[:2])
    assert first.advantage_min <= first.advantage_mean <= first.advantage_max
    assert 0.9 < first.policy_std < 1.1 and first.approx_kl > 0 and first.mean_abs > 0
    # "knot" observations: the last update's mean actions are the deterministic plan.
    assert result.updates[-1].mean_max == pytest.approx(np.abs(result.policy_plan).max(), 1e-6)


def test_the_reported_plan_is_the_best_of_the_policy_and_the_episodes():
    objective = QuadraticObjective(known_best_plan())
    for report in ("best", "policy"):
        config = dataclasses.replace(SMALL, report=report)
        result = PPO(config).train(synthetic_env(config, objective))
        candidates = [result.policy_reward, *(r.reward for r in result.history)]
        if report == "best":
            assert result.plan_reward == max(candidates)
        else:
            assert (result.plan_source, result.plan_reward) == ("policy", result.policy_reward)
        assert objective.reward(result.plan) == result.plan_reward  # open loop, replayable
        if result.plan_source == "episode":
            np.testing.assert_array_equal(result.plan, result.best_plan)
            assert result.history[result.plan_iteration].reward == result.plan_reward


# --- determinism and resume ------------------------------------------------------------


@pytest.fixture(scope="module")
def uninterrupted(tmp_path_factory):
    planner, records = PPO(SMALL), []
    state_dir = tmp_path_factory.mktemp("uninterrupted")
    result = planner.train(synthetic_env(SMALL), state_dir=state_dir, callback=records.append)
    return planner, result, records, state_dir


def test_training_records_every_episode_and_the_best_plan(uninterrupted):
    planner, result, records, state_dir = uninterrupted
    assert [r.iteration for r in result.history] == list(range(6)) and records == result.history
    rewards = [r.reward for r in result.history]
    assert result.best_reward == max(rewards) == result.history[-1].best_so_far
    assert result.best_iteration == rewards.index(max(rewards))
    assert result.best_plan.shape == result.policy_plan.shape == result.plan.shape == (6, 9)
    assert np.all(np.abs(result.policy_plan) <= 1.0)
    assert result.timing["update_seconds"] > 0 and result.timing["collect_seconds"] > 0
    assert (state_dir / "ppo_checkpoint.pkl").exists()


def test_same_seed_gives_the_same_curve_and_plan_and_restores_global_state(uninterrupted):
    planner, result, _, _ = uninterrupted
    np.random.seed(123)  # noqa: NPY002 (checks that training leaves the caller's state alone)
    before = np.random.get_state()[1].copy()  # noqa: NPY002
    threads = torch.get_num_threads()
    env = synthetic_env(SMALL)
    again = PPO(SMALL)
    again.setup(env)
    again.learn(1)
    again.plan_on(env)  # a look at the policy mid-training changes nothing
    again.learn(5)  # capped at n_updates
    assert_same_run(planner, result, again, again.result(env))
    np.testing.assert_array_equal(np.random.get_state()[1], before)  # noqa: NPY002
    assert torch.get_num_threads() == threads


def test_another_seed_gives_another_network_and_curve(uninterrupted):
    _, result, _, _ = uninterrupted
    other = PPO(dataclasses.replace(SMALL, seed=1))
    assert curve(other.train(synthetic_env(SMALL))) != curve(result)
    weights = [parameters(p) for p in (uninterrupted[0], other)]
    assert not torch.equal(weights[0]["action_net.weight"], weights[1]["action_net.weight"])


class Interrupt(Exception):
    pass


def test_resume_equals_an_uninterrupted_run(uninterrupted, tmp_path):
    planner, result, _, finished_dir = uninterrupted
    objective, calls = QuadraticObjective(known_best_plan()), []

    def interrupted(episode):
        calls.append(1)
        if len(calls) == 6:  # during update 2 (episodes 4-5), after the checkpoint of 0-1
            raise Interrupt
        return objective(episode)

    with pytest.raises(Interrupt):
        PPO(SMALL).train(synthetic_env(SMALL, interrupted), state_dir=tmp_path)
    with pytest.raises(ValueError, match="config"):
        PPO(dataclasses.replace(SMALL, seed=5)).train(synthetic_env(SMALL),
                                                            state_dir=tmp_path)
    resumed, records = PPO(SMALL), []
    resumed_result = resumed.train(synthetic_env(SMALL), state_dir=tmp_path,
                                   callback=records.append)
    assert [r.iteration for r in records] == [4, 5]
    assert_same_run(planner, result, resumed, resumed_result)
    # A finished run resumes to the same result without training again.
    finished, records = PPO(SMALL), []
    assert_same_run(planner, result, finished, finished.train(
        synthetic_env(SMALL), state_dir=finished_dir, callback=records.append))
    assert records == []


# --- real simulations ------------------------------------------------------------------


@pytest.mark.parametrize("preset", ["paper", "default"])
def test_trains_on_real_simulations_reproducibly(preset):
    from cc_drake.scenarios import get_scenario, sample_object_sets

    sets = sample_object_sets(get_scenario("rq1/mass"), seed=0, fit=(1, 1), eval=(1, 2))
    config = ppo_preset(preset, n_iterations=2, episodes_per_update=2 if preset == "default" else 1)
    results = []
    for _ in range(2):
        with CausalCuriosityEnv.from_objects(sets.fit, sets.eval, backend="serial",
                                             observation=config.observation) as env:
            planner = PPO(config)
            result = planner.train(env)
            # The reported plan, replayed open loop on the batch, gives its reward.
            assert env.reward_fn(env.engine.run(result.plan)[0])[0] == result.plan_reward
        results.append((planner, result))
    assert_same_run(*results[0], *results[1])
