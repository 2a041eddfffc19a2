"""Tests of the gymnasium environment over a batch of scenes (real simulations)."""

import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env as gymnasium_check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env

from cc_drake import Factors
from cc_drake.rl import OBSERVATION_DIM, CausalCuriosityEnv, batch_observation, cube_features
from cc_drake.rollout import RolloutEngine
from cc_drake.scenarios import get_scenario, sample_object_sets
from cc_drake.scoring import Scorer


# A real failure: a light, frictionless 0.2 m cube in weak gravity is thrown out of the
# arena by the fingers even under the all-zero plan.
def _Unchecked(**values) -> Factors:
    """A Factors that skips validation, to make an episode fail for real."""
    factors = Factors()
    for name, value in values.items():
        object.__setattr__(factors, name, value)
    return factors


FLUNG_OUT = _Unchecked(size=0.02, gravity=20.0)
"""Gravity up: a small cube falls up between the fingers, out of the arena."""


@pytest.fixture(scope="module")
def small_sets():
    return sample_object_sets(get_scenario("rq1/mass"), seed=0, fit=(1, 1), eval=(1, 2))


@pytest.fixture(scope="module")
def env(small_sets):
    env = CausalCuriosityEnv.from_objects(small_sets.fit, small_sets.eval, backend="serial")
    yield env
    env.close()


def run_episode(env, actions):
    observations, rewards = [], []
    observation, info = env.reset(seed=0)
    observations.append(observation)
    for action in actions:
        observation, reward, terminated, truncated, info = env.step(action)
        observations.append(observation)
        rewards.append(reward)
    return np.array(observations), np.array(rewards), terminated, truncated, info


def test_passes_gymnasium_and_sb3_check_env(env):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        gymnasium_check_env(env, skip_render_check=True)
        sb3_check_env(env, warn=True)
    assert [str(w.message) for w in caught] == []


def test_episode_is_six_knots_with_the_scorer_reward_at_the_end(env):
    actions = np.random.default_rng(3).uniform(-1, 1, (6, 9)).astype(np.float32)
    observations, rewards, terminated, truncated, info = run_episode(env, actions)
    assert observations.shape == (7, OBSERVATION_DIM) and observations.dtype == np.float32
    assert all(env.observation_space.contains(o) for o in observations)
    np.testing.assert_array_equal(observations[:, :7], np.eye(7))  # the knot one-hot
    assert terminated and not truncated
    np.testing.assert_array_equal(rewards[:5], 0.0)
    assert rewards[5] == info["reward"] == pytest.approx(info["f1"] + 0.1 * info["silhouette"])
    assert 0.0 <= info["f1"] <= 1.0 and info["n_failed"] == 0 and info["degenerate"] is None
    np.testing.assert_array_equal(info["plan"], actions.astype(float))
    with pytest.raises(RuntimeError, match="reset"):
        env.step(actions[0])
    # Knot by knot equals the open-loop plan, bitwise, and the same actions repeat exactly.
    replay = env.engine.run(info["plan"])[0]
    np.testing.assert_array_equal(replay.trajectories, env.last_result.trajectories)
    again = run_episode(env, actions)
    np.testing.assert_array_equal(again[0], observations)
    np.testing.assert_array_equal(again[1], rewards)


def final_x(result):
    """A reward for batches too small to score: mean final x of the cubes (m)."""
    return float(np.mean(result.trajectories[:, -1, 0])), {}


@pytest.mark.parametrize("batch_size", [1, 2, pytest.param(20, marks=pytest.mark.slow)])
def test_observation_and_reward_shapes_for_any_batch_size(batch_size):
    if batch_size == 20:
        sets = sample_object_sets(get_scenario("rq1/size"), seed=1, fit=(5, 5), eval=(5, 5))
        env = CausalCuriosityEnv.from_objects(sets.fit, sets.eval, workers=2)
    else:
        factors = [Factors(mass=m) for m in (0.05, 0.4)[:batch_size]]
        engine = RolloutEngine(factors, backend="serial")
        env = CausalCuriosityEnv(engine, reward_fn=final_x, owns_engine=True)
    with env:
        assert env.batch_size == batch_size
        actions = np.tile(np.linspace(-0.5, 0.5, 9, dtype=np.float32), (6, 1))
        observations, rewards, terminated, _, info = run_episode(env, actions)
    assert observations.shape == (7, OBSERVATION_DIM) and observations.dtype == np.float32
    assert np.all(np.isfinite(observations)) and terminated
    assert rewards.shape == (6,) and isinstance(info["reward"], float)
    assert info["n_failed"] == 0 and info["plan"].shape == (6, 9)
    if batch_size == 1:  # one object: no spread
        np.testing.assert_array_equal(observations[:, 15:22], 0.0)
    if batch_size == 20:
        assert info["degenerate"] is None and rewards[-1] > 0.5


def test_failed_episode_in_the_batch_gives_the_worst_reward():
    light, heavy = Factors(mass=0.02), Factors(mass=0.45)
    factors = [light, heavy, light.replace(mass=0.03), heavy, FLUNG_OUT]
    scorer = Scorer()
    with CausalCuriosityEnv(RolloutEngine(factors, backend="serial"), [0, 1], [0, 1, 0],
                            scorer, owns_engine=True) as env:
        observations, rewards, terminated, _, info = run_episode(env, np.zeros((6, 9), np.float32))
        failed = env.last_result.failed
    assert failed.tolist() == [False, False, False, False, True], "FLUNG_OUT no longer fails"
    assert terminated and rewards[-1] == -scorer.config.silhouette_weight
    assert (info["f1"], info["silhouette"], info["n_failed"]) == (0.0, -1.0, 1)
    assert info["degenerate"] == "failed episode"
    assert all(env.observation_space.contains(o) for o in observations)


def test_features_and_statistics_of_a_batch():
    # Cube 0 at rest at its start; cube 1 moved 2 cm along x, yawed 0.3 rad, moving.
    states = np.zeros((2, 13))
    states[:, 0] = 1.0
    states[:, 6] = 0.05
    states[1, [0, 3]] = np.cos(0.15), np.sin(0.15)
    states[1, 4], states[1, 9], states[1, 10] = 0.02, 5.0, 0.3
    features = cube_features(states, np.array([[0.0, 0.0, 0.05]] * 2))
    np.testing.assert_allclose(features[0], 0.0, atol=1e-15)
    np.testing.assert_allclose(features[1], [0.2, 0, 0, 0.3, 0, 0.3, 0.5], atol=1e-12)
    observation = batch_observation(3, features, np.array([False, False]))
    assert observation[3] == 1.0 and observation[7] == 0.0
    np.testing.assert_allclose(observation[8:15], features.mean(axis=0), rtol=1e-6)
    np.testing.assert_allclose(observation[29:36], features[1], rtol=1e-6)
    all_failed = batch_observation(6, features, np.array([True, True]))
    assert all_failed[7] == 1.0 and not np.any(all_failed[8:])


def test_labels_must_match_the_engine_and_be_scorable(env):
    with pytest.raises(ValueError, match="6 labels for an engine of 5"):
        CausalCuriosityEnv(env.engine, [0, 1], [0, 1, 1, 0])
    with pytest.raises(ValueError, match="eval_labels"):
        CausalCuriosityEnv(env.engine, [0, 1, 0], [0, 1])
    with pytest.raises(ValueError, match="either reward_fn"):
        CausalCuriosityEnv(env.engine, [0, 1], [0, 1, 0], reward_fn=final_x)
    assert isinstance(env.observation_space, gym.spaces.Box)


def test_knot_observation_is_the_one_hot_only_and_passes_check_env():
    from cc_drake.rl.synthetic import QuadraticObjective, SyntheticEngine, known_best_plan

    env = CausalCuriosityEnv(SyntheticEngine(3), reward_fn=QuadraticObjective(known_best_plan()),
                             observation="knot")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        gymnasium_check_env(env, skip_render_check=True)
        sb3_check_env(env, warn=True)
    assert [str(w.message) for w in caught] == []
    observations, rewards, terminated, _, info = run_episode(env, known_best_plan())
    np.testing.assert_array_equal(observations, np.eye(7, dtype=np.float32))
    assert terminated and rewards[-1] == info["reward"] == 1.0
    with pytest.raises(ValueError, match="observation 'pixels' is unknown"):
        CausalCuriosityEnv(env.engine, reward_fn=final_x, observation="pixels")


def test_batch_observation_of_the_synthetic_engine_follows_the_actions():
    from cc_drake.rl.synthetic import SyntheticEngine

    env = CausalCuriosityEnv(SyntheticEngine(3), reward_fn=final_x)
    observations, *_ = run_episode(env, np.full((6, 9), 0.5, np.float32))
    assert observations.shape == (7, OBSERVATION_DIM)
    assert np.all(observations[1:, 8] > 0) and np.all(np.diff(observations[1:, 8]) > 0)  # dx
