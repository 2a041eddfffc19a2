"""Unit tests of the experiment package without Drake simulations (fast)."""

import math
import re
import sys
import types

import numpy as np
import pytest
import yaml
from pydrake.common.yaml import yaml_dump_typed

from cc_drake.experiment import (
    PROFILES,
    CheckpointStore,
    PlanObjective,
    derived_seeds,
    load_config,
    make_planner,
    resolve_config,
)
from cc_drake.experiment.paper import paper_values
from cc_drake.experiment.results import render_table, summarize
from cc_drake.files import read_json, write_json_atomic
from cc_drake.planners import CEMPlanner
from cc_drake.scene import SceneConfig
from cc_drake.scoring import Scorer, ScorerConfig


def test_paper_profile_is_spec_section_7():
    config = resolve_config(rq="rq1", profile="paper")
    assert (config.cem.n_plans, config.cem.n_iterations) == (5, 100)
    assert config.cem.elite_fraction == 0.4 and config.cem.n_elite == 2
    assert config.cem.sampler == "uniform"  # the original's bounds refit
    # 20 environments per plan, as the paper's CEM; a test set as every profile's
    assert sum(config.objects.fit) + sum(config.objects.eval) == 20
    assert config.objects.test == [10, 10]
    assert config.ppo.n_iterations == 500  # the same simulation budget as CEM
    assert config.scorer == ScorerConfig.original()
    assert config.scorer.silhouette_weight == 0.1


def test_profiles_and_overrides():
    assert set(PROFILES) == {"quick", "default", "paper"}
    quick = resolve_config(rq="rq1", profile="quick", factor="mass")
    assert (quick.cem.n_plans, quick.cem.n_iterations, quick.objects.fit) == (4, 4, [5, 5])
    tiny = resolve_config(rq="rq1", n_iterations=2, n_plans=2, objects=2, seeds=4, seed=3)
    assert (tiny.cem.n_plans, tiny.cem.n_iterations, tiny.objects.test) == (2, 2, [2, 2])
    assert tiny.experiment_seeds == [3, 4, 5, 6]
    assert tiny.ppo.n_iterations == 4  # PPO follows CEM's budget
    assert yaml_dump_typed(resolve_config(rq="rq1").scene) == yaml_dump_typed(SceneConfig())


def test_config_round_trips_through_drakes_typed_yaml(tmp_path):
    config = resolve_config(rq="rq2", factor="size", profile="quick", seeds=2, levels=[0, 6],
                            chains=["L"])
    config.scene.plant.time_step = 0.001
    path = tmp_path / "config.yaml"
    path.write_text(config.to_yaml())
    again = load_config(path)
    assert again.to_yaml() == config.to_yaml()
    assert (again.levels, again.chains, again.scene.plant.time_step) == ([0, 6], ["L"], 0.001)
    assert again.to_dict() == yaml.safe_load(path.read_text())


def test_cells_select_named_cells_in_the_papers_order(tmp_path):
    config = resolve_config(rq="rq5", cells=["rq5/C6", "rq5/C2"], seeds=1)
    assert [scenario.name for scenario in config.scenarios()] == ["rq5/C2", "rq5/C6"]
    path = tmp_path / "config.yaml"
    path.write_text(config.to_yaml())
    assert load_config(path).cells == ["rq5/C6", "rq5/C2"]
    narrowed = resolve_config(rq="rq3", levels=[4], cells=["rq3/spinning_friction/4"])
    assert [scenario.name for scenario in narrowed.scenarios()] == ["rq3/spinning_friction/4"]
    assert "cells" not in resolve_config(rq="rq5").to_yaml()  # folders of before read alike


@pytest.mark.parametrize(("cells", "message"), [
    (["rq5/C7"], "cell 'rq5/C7' is not a cell of this run; choose from rq5/C1, "),
    (["rq3/mass/3"], "cell 'rq3/mass/3' is not a cell of this run; choose from rq3/mass/4,"),
    ([], "cells [] is invalid"),
])
def test_a_cell_outside_the_selection_is_refused_naming_it(cells, message):
    rq = "rq3" if cells and cells[0].startswith("rq3") else "rq5"
    with pytest.raises(ValueError, match=re.escape(message)):
        resolve_config(rq=rq, levels=[4] if rq == "rq3" else None, cells=cells)


def test_a_config_file_overlays_the_profile(tmp_path):
    path = tmp_path / "overlay.yaml"
    path.write_text("scene:\n  plant:\n    time_step: 0.001\ncem:\n  n_iterations: 7\n")
    config = resolve_config(rq="rq1", profile="quick", config_file=path, seeds=2)
    assert config.scene.plant.time_step == 0.001
    # the rest of the plant config is the scene's default, not Drake's
    assert config.scene.plant.discrete_contact_approximation == "lagged"
    assert (config.cem.n_plans, config.cem.n_iterations, config.seeds) == (4, 7, 2)
    assert config.objects.fit == [5, 5]  # the profile's


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("scene:\n  plant:\n    time_stp: 0.001\n", "scene.plant.time_stp: unknown key"),
        ("cem:\n  n_plans: many\n", "cem.n_plans: expected an integer, got 'many'"),
        ("scene:\n  plant:\n    time_step: 0.003\n", "SceneConfig: plant.time_step"),
        ("scorer:\n  gamma: -1\n", "scorer: gamma must be a finite number > 0"),
        ("objects:\n  fit: [1]\n", "objects.fit = [1] is invalid"),
        ("colour: red\n", "colour: unknown key"),
        ("- 1\n", "expected a mapping"),
        ("scene: [\n", "not valid YAML"),
    ],
)
def test_bad_config_files_are_refused_naming_the_key(tmp_path, text, message):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(ValueError, match=re.escape(message)) as error:
        resolve_config(rq="rq1", config_file=path)
    assert str(path) in str(error.value)


def test_a_missing_config_file_is_a_clear_error(tmp_path):
    with pytest.raises(ValueError, match="cannot be read"):
        resolve_config(rq="rq1", config_file=tmp_path / "none.yaml")


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"rq": "rq9"}, "rq 'rq9' is unknown"),
        ({"rq": "rq1", "factor": "colour"}, "unknown factor 'colour'"),
        ({"rq": "rq5", "factor": "mass"}, "rq5: factor is invalid"),
        ({"rq": "rq1", "profile": "huge"}, "profile 'huge' is unknown"),
        ({"rq": "rq1", "planner": "grid"}, "planner 'grid' is unknown"),
        ({"rq": "rq1", "seeds": 0}, "seeds 0 is invalid"),
        ({"rq": "rq1", "n_plans": 1}, "n_plans must be >= 2"),
        ({"rq": "rq1", "objects": 1}, "at least 3 objects"),
    ],
)
def test_bad_configs_are_clear_errors(kwargs, message):
    with pytest.raises(ValueError, match=message):
        resolve_config(**kwargs)


def test_the_experiments_scorer_has_the_configs_settings():
    config = resolve_config(rq="rq1", profile="paper")
    scorer = config.make_scorer()
    assert scorer.config == config.scorer and scorer.config is not config.scorer


def test_derived_seeds_are_independent_per_cell_and_seed():
    seeds = {derived_seeds(k, cell) for k in range(3) for cell in ("rq1/mass", "rq1/size")}
    assert len(seeds) == 6
    objects, planner = derived_seeds(0, "rq1/mass")
    assert objects != planner and derived_seeds(0, "rq1/mass") == (objects, planner)


def test_paper_values_of_every_table():
    assert paper_values("rq1/lateral_friction", "ppo") == (1.0, 0.889)
    assert paper_values("rq2/gravity/R/6", "cem") == (1.0, 0.998)
    assert paper_values("rq3/spinning_friction/4", "cem") == (0.95, 0.6)
    assert paper_values("rq4/mass/size", "ppo") == (0.95, 0.608)
    assert paper_values("rq4/mass/gravity", "cem") == (None, None)  # not run by the paper
    assert paper_values("rq5/C6", "cem") == (0.95, 0.927)


def _rows(cells, planner="cem"):
    return [
        {"rq": cell.split("/")[0], "cell": cell, "factor": cell.split("/")[1], "planner": planner,
         "seed": seed, "f1": 1.0 - 0.1 * seed, "silhouette": 0.8, "reward": 1.08 - 0.1 * seed,
         "best_search_reward": 1.0, "seconds": 1.0}
        for cell in cells for seed in (0, 1)
    ]


def test_summary_is_mean_and_std_over_seeds():
    (row,) = summarize(_rows(["rq1/mass"]))
    assert row["n_seeds"] == 2 and row["f1_mean"] == pytest.approx(0.95)
    assert row["f1_std"] == pytest.approx(0.05)  # ddof 0
    assert (row["paper_f1"], row["paper_silhouette"]) == (1.0, 0.909)


def test_tables_carry_the_papers_values():
    rq1 = render_table("rq1", summarize(_rows(["rq1/mass", "rq1/size"])))
    assert ("| Mass | F | [0.01,0.1733][0.3367,0.5] | 0.95 ± 0.05 (paper 1.00) | "
            "0.800 ± 0.000 (paper 0.909) |") in rq1
    assert "Table 2" in rq1 and "(paper 0.879)" in rq1
    rq2 = render_table("rq2", summarize(_rows(["rq2/mass/L/6", "rq2/mass/L/3"])))
    assert ("|  | L | [0.01,0.0102][0.0104,0.0107] | 0.95 ± 0.05 (paper 1.00) | "
            "0.800 ± 0.000 (paper 0.910) |") in rq2
    assert "| Mass | L | 3 |" in rq2 and "(paper —)" in rq2
    rq4 = render_table("rq4", summarize(_rows(["rq4/size/mass", "rq4/size/gravity"])))
    assert "## CEM: F1" in rq4 and "| Size | " in rq4 and "(paper 0.788)" in rq4
    rq5 = render_table("rq5", [dict(r, factor="") for r in summarize(_rows(["rq5/C2"]))])
    assert "C2 G→L, cluster L" in rq5 and "(paper 0.626)" in rq5


class FakeEngine:
    """A stand-in for RolloutEngine over N objects: straight cube paths along x, objects
    with i % 4 < 2 slow (10 mm), the others fast (100 mm), so groups 0, 0, 1, 1 of each
    block of four separate; object ``fail`` fails (all-NaN trajectory) in every episode."""

    def __init__(self, n, fail=None):
        self.n, self.fail, self.calls = n, fail, []

    def __len__(self):
        return self.n

    def run(self, plans):
        plans = np.asarray(plans).reshape(-1, 6, 9)
        self.calls.append(len(plans))
        t = np.linspace(0.0, 1.0, 198)[None, :, None]
        out = []
        for plan in plans:
            speed = np.array([0.01 if i % 4 < 2 else 0.1 for i in range(self.n)])
            x = t * (speed * (1.0 + abs(plan.mean())))[:, None, None] * np.ones(3)
            x = x + 1e-4 * np.arange(self.n)[:, None, None]
            failures = tuple("fell" if i == self.fail else None for i in range(self.n))
            x[[i for i, f in enumerate(failures) if f]] = np.nan
            out.append(types.SimpleNamespace(trajectories=x, failures=failures,
                                             num_failed=sum(f is not None for f in failures)))
        return out


def test_objective_runs_the_batch_in_one_call_and_splits_fit_from_eval():
    labels = np.array([0, 0, 1, 1])  # objects 0-1 slow, 2-3 fast: fit 0..3, eval 4..7
    engine = FakeEngine(8)
    objective = PlanObjective(engine=engine, scorer=Scorer(), fit_labels=labels,
                              eval_labels=labels)
    rewards, info = objective(np.zeros((3, 6, 9)))
    assert engine.calls == [3]
    assert rewards.shape == (3,) and np.all(info["f1"] == 1.0) and np.all(info["n_failed"] == 0)
    assert np.allclose(rewards, info["f1"] + 0.1 * info["silhouette"])


def test_objective_gives_a_failed_episode_the_worst_reward():
    labels = np.array([0, 0, 1, 1])
    objective = PlanObjective(engine=FakeEngine(8, fail=5), scorer=Scorer(),
                              fit_labels=labels, eval_labels=labels)
    rewards, info = objective(np.zeros((2, 6, 9)))
    assert np.all(rewards == -0.1) and np.all(info["n_failed"] == 1)


@pytest.mark.parametrize("recipe", ["default", "original"])
def test_objective_scores_a_batch_on_threads_as_one_after_another(recipe):
    labels = np.array([0, 0, 1, 1])
    scorer = Scorer() if recipe == "default" else Scorer(ScorerConfig.original())
    plans = np.linspace(0.0, 1.0, 3 * 54).reshape(3, 6, 9)  # three different scores
    scores = {}
    for workers in (1, 2):
        objective = PlanObjective(engine=FakeEngine(8), scorer=scorer, fit_labels=labels,
                                  eval_labels=labels, score_workers=workers)
        scores[workers] = [p.score for p in objective.evaluate(plans)]
    assert len({s.silhouette for s in scores[1]}) == 3
    for one, threaded in zip(scores[1], scores[2], strict=True):
        assert (threaded.f1, threaded.silhouette, threaded.reward) == (one.f1, one.silhouette, one.reward)
        assert np.array_equal(threaded.eval_assignment, one.eval_assignment)


def test_objective_refuses_a_bad_number_of_score_workers():
    labels = np.array([0, 0, 1, 1])
    with pytest.raises(ValueError, match="score_workers must be an integer >= 1, got 0"):
        PlanObjective(engine=FakeEngine(8), scorer=Scorer(), fit_labels=labels,
                      eval_labels=labels, score_workers=0)


def test_checkpoint_store_names_a_corrupt_file(tmp_path):
    (tmp_path / "checkpoint.json").write_text("{not json")
    with pytest.raises(ValueError, match="checkpoint .*checkpoint.json is corrupt"):
        CheckpointStore(tmp_path, identity={}).load()
    write_json_atomic(tmp_path / "checkpoint.json", {"format": "other"})
    with pytest.raises(ValueError, match="is unusable: format 'other'"):
        CheckpointStore(tmp_path, identity={}).load()
    assert not list(tmp_path.glob(".*.tmp"))


def test_checkpoint_store_writes_a_planners_own_files_in_its_folder(tmp_path):
    store = CheckpointStore(tmp_path, identity={})
    assert store.write_bytes("state.pkl", b"\x00\x01") == tmp_path / "state.pkl"
    store.write_json("summary.json", {"reward": math.nan, "plan": [0.5]})
    store.write_rows("curve.csv", ["iteration", "reward"], [[0, 0.25], [1, 0.5]])
    assert (tmp_path / "state.pkl").read_bytes() == b"\x00\x01"
    assert read_json(tmp_path / "summary.json", what="x") == {"reward": None, "plan": [0.5]}
    assert (tmp_path / "curve.csv").read_text() == "iteration,reward\n0,0.25\n1,0.5\n"
    assert not list(tmp_path.glob(".*.tmp"))


def test_cem_planner_satisfies_the_protocol():
    from cc_drake.planners import Planner

    planner = make_planner(resolve_config(rq="rq1"))
    assert isinstance(planner, CEMPlanner) and isinstance(planner, Planner)
    assert planner.n_iterations == 10  # the default profile: 5 plans x 10 iterations


def test_ppo_without_its_dependencies_is_a_clear_error(monkeypatch):
    config = resolve_config(rq="rq1", planner="ppo")
    monkeypatch.setitem(sys.modules, "cc_drake.planners.ppo.adapter", None)
    with pytest.raises(ValueError, match="planner 'ppo' needs the module"):
        make_planner(config)
