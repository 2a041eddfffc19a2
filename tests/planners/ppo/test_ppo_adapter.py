"""Tests of PPO as the experiment runner's planner (cc_drake.planners.ppo.adapter).

The adapter is driven directly with a :class:`SearchProblem`: on the Drake-free
synthetic engine and objective for the protocol (files, resume, seeding, the reported
plan), and once end to end through the command line on real simulations (slow).
"""

import csv
import dataclasses
import json

import numpy as np
import pytest
import torch

from cc_drake.experiment.checkpoint import CheckpointStore
from cc_drake.planners.ppo.adapter import PPOPlanner
from cc_drake.planners.ppo.algorithm import PPO
from cc_drake.planners.ppo.config import ppo_preset
from cc_drake.planners.protocol import ITERATION_COLUMNS, Planner, SearchProblem
from cc_drake.rl.synthetic import QuadraticObjective, SyntheticEngine, known_best_plan

CONFIG = ppo_preset("default", n_iterations=6, episodes_per_update=2)
IDENTITY = {"cell": "synthetic", "seed": 0, "planner": "ppo"}


def problem(seed: int = 11, **extra) -> SearchProblem:
    return SearchProblem(objective=QuadraticObjective(known_best_plan()),
                         engine=SyntheticEngine(4), scorer=None, fit=None, eval=None,
                         seed=seed, cell="synthetic", **extra)


def search(directory, *, seed: int = 11, config=CONFIG):
    store = CheckpointStore(directory, identity=IDENTITY)
    rows = []
    outcome = PPOPlanner(config).search(problem(seed), checkpoint=store,
                                                  callback=rows.append)
    return outcome, rows


def read_csv(path):
    with open(path, newline="") as file:
        return list(csv.DictReader(file))


def without_timing(directory):
    """checkpoint rows, learning curve, summary and weights of a seed folder, timings aside."""
    timing = {"seconds", "sim_seconds", "score_seconds"}
    assert timing <= set(ITERATION_COLUMNS)
    rows = [{k: v for k, v in row.items() if k not in timing}
            for row in json.loads((directory / "checkpoint.json").read_text())["rows"]]
    summary = json.loads((directory / "ppo_summary.json").read_text())
    summary.pop("timing_this_session")
    import stable_baselines3

    weights = stable_baselines3.PPO.load(directory / "policy.zip", device="cpu").policy.state_dict()
    return rows, (directory / "learning_curve.csv").read_text(), summary, weights


def assert_same_folders(a, b):
    rows_a, curve_a, summary_a, weights_a = without_timing(a)
    rows_b, curve_b, summary_b, weights_b = without_timing(b)
    assert (rows_a, curve_a, summary_a) == (rows_b, curve_b, summary_b)
    assert all(torch.equal(weights_a[k], weights_b[k]) for k in weights_a)


@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    directory = tmp_path_factory.mktemp("finished")
    outcome, rows = search(directory)
    return directory, outcome, rows


def test_satisfies_the_runners_planner_protocol():
    planner = PPOPlanner(ppo_preset("default"))
    assert isinstance(planner, Planner)
    assert (planner.name, planner.n_iterations) == ("ppo", 10)  # one runner iteration per update
    assert PPOPlanner(ppo_preset("paper")).n_iterations == 500
    assert planner.config(seed=4).seed == 4 and planner.settings.seed == 0  # not mutated


def test_writes_one_row_per_update_and_the_learning_curve_per_episode(finished):
    directory, outcome, rows = finished
    assert [row.iteration for row in rows] == [0, 1, 2] and outcome.rows == rows
    curve = read_csv(directory / "learning_curve.csv")
    assert list(curve[0]) == ["iteration", "update", "reward", "f1", "silhouette", "n_failed",
                              "best_so_far"]
    assert [int(r["iteration"]) for r in curve] == list(range(6))
    assert [int(r["update"]) for r in curve] == [0, 0, 1, 1, 2, 2]
    rewards = [float(r["reward"]) for r in curve]
    for row, pair in zip(rows, (rewards[0:2], rewards[2:4], rewards[4:6]), strict=True):
        assert (row.best_reward, row.mean_reward) == (max(pair), np.mean(pair))
    assert len(read_csv(directory / "ppo_updates.csv")) == 3
    assert [p.name for p in directory.glob("ppo_state_*.pkl")] == ["ppo_state_000003.pkl"]
    assert (directory / "policy.zip").exists()


def test_the_reported_plan_is_chosen_on_the_training_batch_only(finished, tmp_path):
    directory, outcome, _ = finished
    summary = json.loads((directory / "ppo_summary.json").read_text())
    rewards = [float(r["reward"]) for r in read_csv(directory / "learning_curve.csv")]
    # The best of every training episode and the deterministic policy, by training reward.
    assert outcome.best_reward == max([*rewards, summary["policy_reward_training_batch"]])
    np.testing.assert_array_equal(outcome.best_plan, summary["reported_plan"])
    assert outcome.best_plan.shape == (6, 9) and np.all(np.abs(outcome.best_plan) <= 1)
    assert QuadraticObjective(known_best_plan()).reward(outcome.best_plan) == outcome.best_reward
    # The search is given no test objects; with any test set in the problem and in the
    # folder's scenario.yaml (which the old adapter read), the plan is the same.
    for test in ("first test set", "another test set"):
        other = tmp_path / test.replace(" ", "_")
        other.mkdir()
        (other / "scenario.yaml").write_text(f"# {test}\n")
        store = CheckpointStore(other, identity=IDENTITY)
        planner = PPOPlanner(CONFIG)
        again = planner.search(_ProblemWithTest(problem(), test), checkpoint=store)
        np.testing.assert_array_equal(again.best_plan, outcome.best_plan)
        assert again.best_reward == outcome.best_reward


class _ProblemWithTest:
    """A problem that also carries test objects, as a careless runner might pass."""

    def __init__(self, base: SearchProblem, test):
        for field in dataclasses.fields(base):
            setattr(self, field.name, getattr(base, field.name))
        self.test = test


def test_seeding_reproduces_the_curve_and_another_seed_changes_it(finished, tmp_path):
    directory, _, _ = finished
    search(tmp_path / "same")
    assert_same_folders(directory, tmp_path / "same")
    search(tmp_path / "other", seed=12)
    assert (tmp_path / "other" / "learning_curve.csv").read_text() != (
        directory / "learning_curve.csv").read_text()


def test_resume_after_a_kill_equals_an_uninterrupted_run(finished, tmp_path, monkeypatch):
    directory, outcome, _ = finished
    snapshot, calls = PPO.snapshot, []

    def killed(self):
        calls.append(1)
        if len(calls) == 2:  # after update 1's training, before its checkpoint
            raise KeyboardInterrupt
        return snapshot(self)

    monkeypatch.setattr(PPO, "snapshot", killed)
    with pytest.raises(KeyboardInterrupt):
        search(tmp_path)
    monkeypatch.setattr(PPO, "snapshot", snapshot)
    assert len(json.loads((tmp_path / "checkpoint.json").read_text())["rows"]) == 1
    resumed, rows = search(tmp_path)
    assert [row.iteration for row in rows] == [1, 2]
    assert_same_folders(directory, tmp_path)
    np.testing.assert_array_equal(resumed.best_plan, outcome.best_plan)
    assert [p.name for p in tmp_path.glob("ppo_state_*.pkl")] == ["ppo_state_000003.pkl"]


def test_unusable_states_are_refused(finished):
    directory, _, _ = finished
    planner = PPOPlanner(CONFIG)
    state = CheckpointStore(directory, identity=IDENTITY).load()
    planner.check_state(state, seed=11)
    with pytest.raises(ValueError, match="not a PPO state"):
        planner.check_state({"cem": {}}, seed=11)
    with pytest.raises(ValueError, match="PPO config"):
        planner.check_state(state, seed=12)
    with pytest.raises(ValueError, match="PPO config"):
        PPOPlanner(dataclasses.replace(CONFIG, learning_rate=1e-4)).check_state(
            state, seed=11)


@pytest.mark.slow
def test_command_line_experiment_with_ppo_end_to_end(tmp_path):
    from cc_drake.cli import main

    args = ["experiment", "rq1", "--planner", "ppo", "--factor", "mass", "--profile", "quick",
            "--iterations", "1", "--plans", "2", "--objects", "2", "--backend", "serial",
            "--out", str(tmp_path), "--quiet"]
    assert main(args) == 0
    seed_dir = tmp_path / "cells" / "rq1_mass" / "seed_0"
    scores = json.loads((seed_dir / "test_scores.json").read_text())
    summary = json.loads((seed_dir / "ppo_summary.json").read_text())
    assert scores["planner"] == "ppo" and 0.0 <= scores["f1"] <= 1.0
    np.testing.assert_array_equal(np.load(seed_dir / "best_plan.npy"), summary["reported_plan"])
    assert scores["best_search_reward"] == summary["reported_reward_training_batch"]
    assert len(read_csv(seed_dir / "learning_curve.csv")) == 2
