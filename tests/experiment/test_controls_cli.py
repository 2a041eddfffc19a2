"""The controls through `cc-drake experiment` on real Drake simulations, tiny budget:
``--planner random`` (uniform plans, CEM's budget) and ``--planner ppo-frozen`` (PPO's
episodes without any gradient step). Each writes a results folder laid out as CEM's
(PPO's files besides for ppo-frozen), its best plan chosen on the fit and eval objects
only: another test set leaves the search and the plan unchanged."""

import csv
import json

import numpy as np
import pytest
import yaml

from cc_drake.cli import main

TINY = ["experiment", "rq1", "--factor", "mass", "--iterations", "2", "--plans", "2",
        "--seeds", "1", "--quiet", "--backend", "serial"]
OBJECTS = "objects:\n  fit: [2, 2]\n  eval: [2, 2]\n  test: [{0}, {0}]\n"
SEED_DIR = ("cells", "rq1_mass", "seed_0")
TIMING = ("seconds", "sim_seconds", "score_seconds")
PPO_FILES = {"learning_curve.csv", "ppo_updates.csv", "ppo_summary.json", "policy.zip"}


def files(folder):
    return {p.relative_to(folder).as_posix() for p in folder.rglob("*") if p.is_file()}


def rows_without_timing(seed_dir):
    with open(seed_dir / "iterations.csv", newline="") as stream:
        return [{k: v for k, v in row.items() if k not in TIMING}
                for row in csv.DictReader(stream)]


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    root = tmp_path_factory.mktemp("controls")
    tiny, other_test = root / "tiny.yaml", root / "other_test.yaml"
    tiny.write_text(OBJECTS.format(2))
    other_test.write_text(OBJECTS.format(3))
    out = {}
    for planner in ("cem", "random", "ppo-frozen"):
        out[planner] = root / planner
        assert main([*TINY, "--planner", planner, "--config", str(tiny),
                     "--out", str(out[planner])]) == 0
    for planner in ("random", "ppo-frozen"):
        out[f"{planner} other test"] = root / f"{planner}_other_test"
        assert main([*TINY, "--planner", planner, "--config", str(other_test),
                     "--out", str(out[f"{planner} other test"])]) == 0
    return out


@pytest.mark.slow
def test_random_search_writes_cems_folder_and_reports_its_best_plan(runs):
    assert files(runs["random"]) == files(runs["cem"])
    seed_dir = runs["random"].joinpath(*SEED_DIR)
    config = yaml.safe_load((runs["random"] / "config.yaml").read_text())
    assert config["planner"] == "random" and config["cem"]["n_plans"] == 2
    state = json.loads((seed_dir / "checkpoint.json").read_text())["state"]["random"]
    assert state["config"]["sampler"] == "uniform" and state["iteration"] == 2
    assert state["distribution"] == {"low": [[-1.0] * 9] * 6, "high": [[1.0] * 9] * 6}
    plan = np.load(seed_dir / "best_plan.npy")
    assert plan.tolist() == state["best_plan"]
    rows = rows_without_timing(seed_dir)
    scores = json.loads((seed_dir / "test_scores.json").read_text())
    assert scores["planner"] == "random"
    assert scores["best_search_reward"] == max(float(r["best_reward"]) for r in rows)
    assert scores["reward"] == pytest.approx(scores["f1"] + 0.1 * scores["silhouette"])
    assert np.load(seed_dir / "test_trajectories.npy").shape == (4, 198, 3)
    # Random search's plans are not CEM's (CEM's first batch is Gaussian).
    assert not np.array_equal(plan, np.load(runs["cem"].joinpath(*SEED_DIR, "best_plan.npy")))


@pytest.mark.slow
def test_frozen_ppo_writes_ppos_folder_without_a_gradient_step(runs):
    frozen = runs["ppo-frozen"]
    assert files(frozen) - files(runs["cem"]) - {"cells/rq1_mass/seed_0/ppo_state_000001.pkl"} \
        == {f"cells/rq1_mass/seed_0/{name}" for name in PPO_FILES}
    seed_dir = frozen.joinpath(*SEED_DIR)
    summary = json.loads((seed_dir / "ppo_summary.json").read_text())
    assert summary["frozen"] is True and summary["episodes"] == 4 and summary["updates"] == 1
    scores = json.loads((seed_dir / "test_scores.json").read_text())
    assert scores["planner"] == "ppo-frozen"
    np.testing.assert_array_equal(np.load(seed_dir / "best_plan.npy"), summary["reported_plan"])
    assert scores["best_search_reward"] == summary["reported_reward_training_batch"]
    with open(seed_dir / "ppo_updates.csv", newline="") as stream:
        update = next(csv.DictReader(stream))
    assert update["approx_kl"] == "nan"  # SB3's train() never ran


@pytest.mark.slow
@pytest.mark.parametrize("planner", ["random", "ppo-frozen"])
def test_the_plan_does_not_depend_on_the_test_set(runs, planner):
    seed_dir, other = (runs[key].joinpath(*SEED_DIR) for key in (planner, f"{planner} other test"))
    np.testing.assert_array_equal(np.load(seed_dir / "best_plan.npy"),
                                  np.load(other / "best_plan.npy"))
    assert rows_without_timing(seed_dir) == rows_without_timing(other)
    assert np.load(other / "test_trajectories.npy").shape == (6, 198, 3)


def test_an_unknown_planner_is_refused_before_any_work(tmp_path, capsys):
    assert main([*TINY, "--objects", "2", "--planner", "grid",
                 "--out", str(tmp_path / "x")]) == 2
    assert "planner 'grid' is unknown" in capsys.readouterr().err
    assert not (tmp_path / "x").exists()
