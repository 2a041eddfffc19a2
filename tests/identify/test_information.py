"""The info design: the information bound, the greedy choice of pushes given the ones
chosen before, and a build that saves the chosen plans and resumes."""

import json

import numpy as np
import pytest

from cc_drake.identify import IdentifyConfig, build_identifier
from cc_drake.identify.designs import info_candidates
from cc_drake.identify.information import NO_INFORMATION, information_bound, select_pushes
from cc_drake.identify.summary import PUSH_SUMMARY_SIZE
from cc_drake.identify.synthetic import SyntheticEngines


def _pool(rng, unit, seen_by_candidate, noise=0.02):
    """Summaries (N, 63 M): candidate m's columns read the factors seen_by_candidate[m]."""
    columns = []
    for seen in seen_by_candidate:
        push = rng.normal(size=(len(unit), PUSH_SUMMARY_SIZE))  # what says nothing
        for column, factor in enumerate(seen):
            push[:, column] = unit[:, factor] + noise * rng.normal(size=len(unit))
        columns.append(push)
    return np.concatenate(columns, axis=1)


def test_the_bound_grows_with_what_the_pushes_show():
    rng = np.random.default_rng(0)
    unit = rng.uniform(size=(80, 5))
    nothing = information_bound(rng.normal(size=(80, 4)), unit, seed=0)
    # noise says nothing: at most the prior mean's value (a regressor fitting noise loses)
    assert np.all(nothing < NO_INFORMATION + 0.1)
    two = information_bound(np.c_[unit[:, :2], rng.normal(size=(80, 2))], unit, seed=0)
    assert np.all(two[:2] > NO_INFORMATION + 1.0)
    assert np.all(two[2:] < NO_INFORMATION + 0.1)


def test_each_next_push_is_the_one_that_adds_the_most_to_those_chosen():
    """Candidate 1 repeats candidate 0 (the most informative alone); after 0 is chosen,
    candidate 2, which shows the other factors, adds more than the repeat."""
    rng = np.random.default_rng(1)
    unit = rng.uniform(size=(60, 5))
    pool = _pool(rng, unit, [(0, 1, 2), (0, 1, 2), (3, 4), ()])
    choice = select_pushes(pool, unit, 2, seed=0)
    assert choice["chosen"][0] in (0, 1)
    assert choice["chosen"][1] == 2
    first, second = choice["steps"]
    assert second["bound"] > first["bound"]
    assert second["candidates"]["2"] > second["candidates"][str(1 - choice["chosen"][0])]
    assert choice["pool_cubes"] == 60


def test_failed_pool_cubes_are_left_out_and_bad_shapes_refused():
    rng = np.random.default_rng(2)
    unit = rng.uniform(size=(30, 5))
    pool = _pool(rng, unit, [(0,), (1,)])
    pool[3, 5] = np.nan
    assert select_pushes(pool, unit, 1, seed=0)["pool_cubes"] == 29
    with pytest.raises(ValueError, match="per candidate"):
        select_pushes(pool[:, :-1], unit, 1, seed=0)
    with pytest.raises(ValueError, match="per candidate"):
        select_pushes(pool, unit, 3, seed=0)


def test_an_info_build_saves_the_chosen_candidates_and_resumes(tmp_path):
    config = IdentifyConfig(pushes=2, design="info", budget=200, info_candidates=3,
                            info_cubes=12, estimator="maf", chunk=50)
    engines = SyntheticEngines()
    built = build_identifier(config=config, out=tmp_path, engines=engines, quiet=True)
    choice = json.loads((tmp_path / "design" / "info.json").read_text())
    assert len(choice["chosen"]) == 2 and len(set(choice["chosen"])) == 2
    np.testing.assert_array_equal(np.load(tmp_path / "plans.npy"),
                                  info_candidates(config)[choice["chosen"]])
    np.testing.assert_array_equal(built.plans, np.load(tmp_path / "plans.npy"))
    build = json.loads((tmp_path / "build.json").read_text())
    assert build["design_episodes"] == 36 and build["info"]["chosen"] == choice["chosen"]
    assert build["train_cubes"] == (200 - 36) // 2
    again = build_identifier(config=config, out=tmp_path, engines=engines, quiet=True)
    np.testing.assert_array_equal(again.plans, built.plans)
