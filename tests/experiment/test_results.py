"""The results folder's walk: which seed folders count as finished."""

import pytest

from cc_drake.experiment.results import finished_seeds


def _seed(root, cell, seed, *, finished=True):
    folder = root / "cells" / cell / f"seed_{seed}"
    folder.mkdir(parents=True)
    (folder / "checkpoint.json").write_text("{}")
    if finished:
        (folder / "best_plan.npy").write_bytes(b"")
        (folder / "test_scores.json").write_text("{}")
    return folder


@pytest.fixture
def results(tmp_path):
    (tmp_path / "config.yaml").write_text("rq: rq1\n")
    _seed(tmp_path, "rq1_mass", 0)
    _seed(tmp_path, "rq1_mass", 10)
    _seed(tmp_path, "rq1_mass", 2)
    _seed(tmp_path, "rq1_size", 0, finished=False)
    _seed(tmp_path, "rq1_gravity", 1)
    return tmp_path


def test_finished_seeds_are_sorted_by_cell_then_seed_number(results):
    found = [(d.cell_folder, d.number) for d in finished_seeds(results)]
    assert found == [("rq1_gravity", 1), ("rq1_mass", 0), ("rq1_mass", 2), ("rq1_mass", 10)]


def test_cells_and_seeds_select(results):
    assert [d.number for d in finished_seeds(results, cells=["rq1_mass"], seeds=[2, 10])] \
        == [2, 10]


def test_an_unfinished_or_unknown_cell_is_named(results):
    with pytest.raises(ValueError, match=r"cells \['rq1_size'\]: not finished .*rq1_gravity"):
        finished_seeds(results, cells=["rq1_size", "rq1_mass"])


def test_no_seed_left_is_an_error(results):
    with pytest.raises(ValueError, match=r"no finished cell .*seeds \[7\]"):
        finished_seeds(results, seeds=[7])


def test_a_folder_without_config_or_cells_is_refused(tmp_path):
    with pytest.raises(ValueError, match="is not a results folder"):
        finished_seeds(tmp_path)
    (tmp_path / "config.yaml").write_text("rq: rq1\n")
    with pytest.raises(ValueError, match="is not a results folder"):
        finished_seeds(tmp_path)
