"""The environment made through gymnasium's registry (real simulations, a small batch)."""

import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env as gymnasium_check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env

import cc_drake.rl
from cc_drake.rl import ENV_ID, CausalCuriosityEnv

gym.register_envs(cc_drake.rl)

SMALL = {"fit": (1, 1), "eval": (1, 2), "backend": "serial"}
"""5 objects, one process: a batch episode in about a second."""


def test_gym_make_gives_a_working_env_that_passes_both_checkers():
    env = gym.make(ENV_ID, factor="mass", **SMALL)
    try:
        assert ENV_ID == "cc_drake/CausalCuriosity-v0"
        assert isinstance(env.unwrapped, CausalCuriosityEnv)
        assert env.unwrapped.batch_size == 5
        masses = [f.mass for f in env.unwrapped.engine.factor_sets]
        assert all(0.01 <= m <= 0.5 for m in masses)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            gymnasium_check_env(env.unwrapped, skip_render_check=True)
            sb3_check_env(env.unwrapped, warn=True)
        assert [str(w.message) for w in caught] == []
        env.reset(seed=0)
        for _ in range(6):
            _, reward, terminated, _, info = env.step(np.zeros(9, dtype=np.float32))
        assert terminated and reward == info["reward"]
    finally:
        env.close()


def test_gym_make_by_scenario_name_and_bad_arguments():
    env = gym.make(ENV_ID, scenario="rq1/size", observation="knot", **SMALL)
    try:
        assert env.observation_space.shape == (7,)
        assert {round(f.mass, 6) for f in env.unwrapped.engine.factor_sets} == {0.25}
    finally:
        env.close()
    with pytest.raises(ValueError, match="factor 'weight' is unknown"):
        gym.make(ENV_ID, factor="weight")
    with pytest.raises(ValueError, match="not both or neither"):
        gym.make(ENV_ID)
