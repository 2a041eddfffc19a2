"""CEM and PPO search curves on one episode axis (no simulation, no results folder)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from matplotlib.figure import Figure

from cc_drake.experiment.config import profile_config, resolve_config
from cc_drake.scenarios.model import ObjectCounts
from cc_drake.viz.plots import (
    SearchCurve,
    _MedianPanel,
    draw_search_curves,
    episodes_per_iteration,
    episodes_so_far,
    plot_cell_curves,
)


def _config(planner: str, **changes):
    """config.yaml's mapping, as the runner writes it (typed YAML, then read back)."""
    config = profile_config("default", rq="rq1", planner=planner)
    return dataclasses.replace(config, **changes).to_dict()


def test_an_iteration_costs_its_plans_times_every_fit_and_eval_object():
    objects = ObjectCounts(fit=[2, 3], eval=[4, 1], test=[7, 7])  # 10 searched, test not
    cem = _config("cem", objects=objects)
    assert (cem["cem"]["n_plans"], cem["ppo"]["episodes_per_update"]) == (5, 5)
    assert episodes_per_iteration(cem) == 5 * 10
    np.testing.assert_array_equal(episodes_so_far(cem, np.array([0.0, 1.0, 2.0])),
                                  [50, 100, 150])
    ppo = _config("ppo", objects=objects, ppo=dataclasses.replace(
        profile_config("default").ppo, episodes_per_update=2))
    np.testing.assert_array_equal(episodes_so_far(ppo, np.arange(3)), [20, 40, 60])


def test_equal_budgets_end_at_the_same_episode():
    """CLI budget of 2 plans x 3 iterations on 2 + 2 fit and eval objects: CEM's 3
    iterations of 2 x 8 episodes and PPO's 2 updates of 3 x 8 both end at 48."""
    cem, ppo = (resolve_config(rq="rq1", planner=planner, profile="quick", n_plans=2,
                               n_iterations=3, objects=2).to_dict() for planner in ("cem", "ppo"))
    np.testing.assert_array_equal(episodes_so_far(cem, np.arange(3)), [16, 32, 48])
    np.testing.assert_array_equal(episodes_so_far(ppo, np.arange(2)), [24, 48])


@pytest.mark.parametrize("change, key", [
    ({"planner": "cma"}, "planner 'cma'"),
    ({"ppo": {}}, "ppo.episodes_per_update = None"),
    ({"objects": {"fit": [2, 2]}}, "objects.fit / objects.eval"),
])
def test_a_config_without_the_budget_is_refused_naming_the_key(change, key):
    config = {**_config("ppo"), **change}
    with pytest.raises(ValueError, match=key.replace(".", r"\.")):
        episodes_per_iteration(config)


def _curve(label, planner, episodes, reward, colour="#000000"):
    reward = np.asarray(reward, dtype=float)
    return SearchCurve(label=label, planner=planner, per_iteration=f"{planner} batch best",
                       episodes=np.asarray(episodes), reward=reward,
                       best_so_far=np.maximum.accumulate(reward), finished=planner == "cem",
                       colour=colour)


def test_the_planners_share_one_axes_in_episodes():
    curves = [_curve("CEM", "cem", [16, 32, 48], [0.9, 0.8, 1.0], "#009E73"),
              _curve("PPO", "ppo", [24, 48], [0.7, 0.95], "#D55E00")]
    ax = Figure().subplots()
    draw_search_curves(ax, curves, title="seed 0")
    lines = {line.get_label(): line for line in ax.get_lines()}
    assert set(lines) == {"CEM: best so far", "CEM: cem batch best", "PPO: best so far",
                          "PPO: ppo batch best"}
    np.testing.assert_array_equal(lines["PPO: best so far"].get_xdata(), [24, 48])
    np.testing.assert_array_equal(lines["PPO: best so far"].get_ydata(), [0.7, 0.95])
    np.testing.assert_array_equal(lines["CEM: best so far"].get_ydata(), [0.9, 0.9, 1.0])
    np.testing.assert_array_equal(lines["CEM: cem batch best"].get_ydata(), [0.9, 0.8, 1.0])
    assert lines["PPO: best so far"].get_color() == "#D55E00"
    assert ax.get_xlabel().startswith("simulated episodes")
    assert ax.get_title() == "seed 0, PPO still running"


def test_the_median_over_seeds_runs_over_the_iterations_every_seed_has():
    by_seed = {0: [_curve("CEM", "cem", [16, 32, 48], [0.9, 0.8, 1.0])],
               1: [_curve("CEM", "cem", [16, 32, 48], [0.5, 1.2, 1.1])],
               2: [_curve("CEM", "cem", [16, 32], [0.2, 0.3])]}  # still running
    ax = Figure().subplots()
    _MedianPanel(ax, by_seed)
    (median,) = [line for line in ax.get_lines() if line.get_label().startswith("CEM: median")]
    assert median.get_label() == "CEM: median over 3 seeds"
    np.testing.assert_array_equal(median.get_xdata(), [16, 32])
    np.testing.assert_array_equal(median.get_ydata(), [0.5, 0.9])


def test_a_cell_figure_is_one_png_at_its_nested_cell_path(tmp_path):
    by_seed = {seed: [_curve("CEM", "cem", [16, 32, 48], [0.9, 0.8, 1.0 + seed]),
                      _curve("PPO", "ppo", [24, 48], [0.7, 0.95])] for seed in (0, 1)}
    path = plot_cell_curves("rq2/mass/L/6", by_seed, tmp_path / "rq2/mass/L/6.png")
    assert path == tmp_path / "rq2/mass/L/6.png"
    assert path.read_bytes().startswith(b"\x89PNG\r\n\x1a\n") and path.stat().st_size > 10_000
    assert [p.name for p in tmp_path.rglob("*") if p.is_file()] == ["6.png"]
