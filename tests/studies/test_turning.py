"""The turning check re-simulates a results folder's best plans on the runner's own test cubes."""

import numpy as np
import pytest

from cc_drake.episode import CUBE_POSITION
from cc_drake.studies.turning import format_turning_rows, rotation_degrees, run_turning_check


def test_the_turn_is_the_rotation_angle_between_the_first_and_last_orientation():
    def about(axis, degrees):
        half = np.radians(degrees) / 2
        return np.concatenate([[np.cos(half)], np.sin(half) * np.asarray(axis, dtype=float)])

    identity = about([0, 0, 1], 0.0)
    assert rotation_degrees(identity, about([0, 0, 1], 30.0)) == pytest.approx(30.0)
    assert rotation_degrees(identity, about([1, 0, 0], 90.0)) == pytest.approx(90.0)  # tipped over
    assert rotation_degrees(identity, -about([0, 0, 1], 30.0)) == pytest.approx(30.0)  # q and -q
    assert rotation_degrees(about([0, 0, 1], 10.0), about([0, 0, 1], 350.0)) == pytest.approx(20.0)


@pytest.mark.slow
def test_the_check_reproduces_the_runners_test_cubes_and_reports_each_cell(tiny_run):
    out = tiny_run
    seed_dir = out / "cells" / "rq1_mass" / "seed_0"
    (row,) = run_turning_check(out)
    assert (row["cell"], row["seed"], row["factor"]) == ("rq1_mass", "seed_0", "mass")
    # the same objects, plan and scene as the runner's test: the same displacements
    trajectories = np.load(seed_dir / "test_trajectories.npy")
    moved = np.linalg.norm(trajectories[:, -1, :2] - trajectories[:, 0, :2], axis=1)
    assert trajectories.shape[2] == CUBE_POSITION.stop - CUBE_POSITION.start
    assert row["displacement_m"] == pytest.approx(np.median(moved), abs=1e-12)
    assert list(row["r_displacement"]) == ["mass"]  # the one factor rq1/mass varies
    assert len(row["turn_deg"]) == 2 and min(row["turn_deg"]) >= 0.0
    low, high = row["eval_gap"]  # rq1/mass: 0.1733 to 0.3367 apart, so the gap spans that
    assert low <= 0.1733 < 0.3367 <= high
    mass = np.load(seed_dir / "test_factors.npy")[:, 0]
    assert row["test_in_gap"] == np.sum((mass > low) & (mass < high))
    assert "| rq1_mass | seed_0 |" in format_turning_rows([row])


def test_bad_folders_and_cells_are_refused_before_any_simulation(tmp_path):
    with pytest.raises(ValueError, match="is not a results folder"):
        run_turning_check(tmp_path)
    (tmp_path / "config.yaml").write_text("rq: rq1\n")
    (tmp_path / "cells").mkdir()
    with pytest.raises(ValueError, match="no finished cell"):
        run_turning_check(tmp_path)
    with pytest.raises(ValueError, match=r"cells \['rq1_size'\]: not finished"):
        run_turning_check(tmp_path, cells=["rq1_size"])


def test_an_rq5_cell_clusters_by_the_factors_its_groups_differ_in():
    from cc_drake.scenarios import get_scenario
    from cc_drake.studies.turning import clustered_factor

    assert clustered_factor(get_scenario("rq5/C6")) == ("spinning_friction", "spinning_friction")
    assert clustered_factor(get_scenario("rq5/C1")) == ("gravity", "gravity")
    assert clustered_factor(get_scenario("rq5/C4")) == (None, "lateral_friction+spinning_friction")
    assert clustered_factor(get_scenario("rq1/mass"), "mass") == ("mass", "mass")


def test_the_eval_gap_is_the_interval_no_eval_cube_of_either_group_falls_in():
    from cc_drake.scenarios import get_scenario, sample_object_sets
    from cc_drake.studies.turning import eval_gap

    scenario = get_scenario("rq3/spinning_friction/4")
    sets = sample_object_sets(scenario, seed=3)
    values = sets.eval.values()[:, 3]
    labels = np.asarray(sets.eval.labels)
    low, high = eval_gap(sets.eval, "spinning_friction")
    assert low == values[labels == 0].max() and high == values[labels == 1].min()
    assert low < high and not np.any((values > low) & (values < high))
    # gravity: the group of the stronger pull has the lower (more negative) values
    gravity = sample_object_sets(get_scenario("rq1/gravity"), seed=0).eval
    g_low, g_high = eval_gap(gravity, "gravity")
    g = gravity.values()[:, 4]
    assert g_low == g[g < -6].max() and g_high == g[g > -6].min()
