"""CEM as the experiment runner's planner (cc_drake.planners.cem.adapter), driven with
the runner's checkpoint store on a synthetic objective (no simulation)."""

import csv

import numpy as np
import pytest

from cc_drake.experiment import CheckpointStore, resolve_config
from cc_drake.files import read_json
from cc_drake.planners import CEMPlanner, SearchProblem


def _cem_search(directory, *, stop_after=None, n_iterations=6):
    config = resolve_config(rq="rq1", n_iterations=n_iterations, n_plans=4)
    planner = CEMPlanner(config.cem)
    store = CheckpointStore(directory, identity={"cell": "synthetic", "seed": 0})
    target = np.linspace(-0.5, 0.5, 54).reshape(6, 9)

    def objective(plans):
        rewards = -((plans - target) ** 2).sum(axis=(1, 2))
        return rewards, {"f1": rewards, "silhouette": 0 * rewards, "n_failed": 0 * rewards}

    objective.last_sim_seconds = objective.last_score_seconds = 0.0
    problem = SearchProblem(objective=objective, engine=None, scorer=None, fit=None, eval=None,
                            seed=7, cell="synthetic")

    def callback(row):
        if stop_after is not None and row.iteration + 1 == stop_after:
            raise KeyboardInterrupt

    return planner.search(problem, checkpoint=store, callback=callback)


def test_cem_planner_resumes_to_the_uninterrupted_result(tmp_path):
    reference = _cem_search(tmp_path / "a")
    with pytest.raises(KeyboardInterrupt):
        _cem_search(tmp_path / "b", stop_after=2)
    assert len(read_json(tmp_path / "b" / "checkpoint.json", what="x")["rows"]) == 2
    resumed = _cem_search(tmp_path / "b")
    assert np.array_equal(resumed.best_plan, reference.best_plan)
    assert resumed.best_reward == reference.best_reward
    assert [r.best_reward for r in resumed.rows] == [r.best_reward for r in reference.rows]
    with open(tmp_path / "b" / "iterations.csv", newline="") as stream:
        assert [int(r["iteration"]) for r in csv.DictReader(stream)] == list(range(6))


def test_cem_planner_refuses_a_state_of_another_config(tmp_path):
    _cem_search(tmp_path, n_iterations=2)
    with pytest.raises(ValueError, match="checkpoint .*checkpoint.json is unusable"):
        _cem_search(tmp_path, n_iterations=3)
