"""PPO without updates, the control for learning (``--planner ppo-frozen``), on the
Drake-free synthetic engine: the same episodes' noise as PPO, no gradient step."""

import csv
import dataclasses
import json

import numpy as np
import pytest
import torch

from cc_drake.experiment.checkpoint import CheckpointStore
from cc_drake.planners.ppo.adapter import FrozenPPOPlanner, PPOPlanner
from cc_drake.planners.ppo.algorithm import PPO
from cc_drake.planners.ppo.config import ppo_preset
from cc_drake.planners.protocol import Planner, SearchProblem
from cc_drake.rl import CausalCuriosityEnv
from cc_drake.rl.synthetic import QuadraticObjective, SyntheticEngine, known_best_plan

CONFIG = ppo_preset("default", n_iterations=6, episodes_per_update=2)
SEED = 11


def problem() -> SearchProblem:
    return SearchProblem(objective=QuadraticObjective(known_best_plan()),
                         engine=SyntheticEngine(4), scorer=None, fit=None, eval=None,
                         seed=SEED, cell="synthetic")


def run(planner_class, directory):
    store = CheckpointStore(directory, identity={"cell": "synthetic", "seed": 0,
                                                 "planner": planner_class.name})
    return planner_class(CONFIG).search(problem(), checkpoint=store)


def curve(directory):
    with open(directory / "learning_curve.csv", newline="") as stream:
        return [float(row["reward"]) for row in csv.DictReader(stream)]


def weights(directory):
    import stable_baselines3

    return stable_baselines3.PPO.load(directory / "policy.zip", device="cpu").policy.state_dict()


@pytest.fixture(scope="module")
def both(tmp_path_factory):
    learning, frozen = (tmp_path_factory.mktemp(name) for name in ("ppo", "frozen"))
    return (run(PPOPlanner, learning), learning,
            run(FrozenPPOPlanner, frozen), frozen)


def test_is_a_planner_of_the_runner_on_ppos_settings():
    planner = FrozenPPOPlanner(CONFIG)
    assert isinstance(planner, Planner)
    assert (planner.name, planner.frozen, planner.n_iterations) == ("ppo-frozen", True, 3)


def test_first_update_equals_ppos_then_the_policy_never_moves(both):
    _, learning, outcome, frozen = both
    ppo_rewards, frozen_rewards = curve(learning), curve(frozen)
    assert len(ppo_rewards) == len(frozen_rewards) == 6
    assert frozen_rewards[:2] == ppo_rewards[:2]  # same draws before any update
    assert frozen_rewards[2:] != ppo_rewards[2:]  # PPO has learnt, the control has not
    # The frozen policy is the freshly initialised one of the same seed.
    env = CausalCuriosityEnv(SyntheticEngine(4), reward_fn=lambda result: (0.0, {}),
                             observation=CONFIG.observation)
    fresh = PPO(dataclasses.replace(CONFIG, seed=SEED))
    fresh.setup(env)
    initial, final = fresh.model.policy.state_dict(), weights(frozen)
    assert all(torch.equal(initial[key], final[key]) for key in initial)
    learnt = weights(learning)
    assert not all(torch.equal(initial[key], learnt[key]) for key in initial)
    summary = json.loads((frozen / "ppo_summary.json").read_text())
    assert summary["frozen"] is True and summary["updates"] == 3
    np.testing.assert_array_equal(outcome.best_plan, summary["reported_plan"])


def test_a_frozen_snapshot_does_not_resume_a_learning_planner(both):
    _, _, _, frozen = both
    state = CheckpointStore(frozen, identity={"cell": "synthetic", "seed": 0,
                                              "planner": "ppo-frozen"}).load()
    data = (frozen / state["ppo"]["file"]).read_bytes()
    env = CausalCuriosityEnv(SyntheticEngine(4), reward_fn=lambda result: (0.0, {}),
                             observation=CONFIG.observation)
    with pytest.raises(ValueError, match="frozen=True, not False"):
        PPO(dataclasses.replace(CONFIG, seed=SEED)).setup(env, data)
    with pytest.raises(ValueError, match="frozen must be True or False"):
        PPO(CONFIG, frozen="yes")
