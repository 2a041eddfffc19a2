"""Random search, the control for CEM (cc_drake.planners.random.algorithm)."""

import json

import numpy as np
import pytest

from cc_drake.planners import CEM, CEMConfig
from cc_drake.planners.random.algorithm import RandomSearch

CONFIG = CEMConfig(n_plans=6, n_iterations=5, sampler="gaussian", seed=3)


def objective(plans):
    return -((plans - 0.3) ** 2).sum(axis=(1, 2))


def test_draws_cems_first_uniform_batch_then_never_refits():
    search = RandomSearch(CONFIG)
    assert search.config.sampler == "uniform" and CONFIG.sampler == "gaussian"
    cem = CEM(CEMConfig(n_plans=6, n_iterations=5, sampler="uniform", seed=3))
    first = search.ask()
    np.testing.assert_array_equal(first, cem.ask())  # CEM's uniform draw before any refit
    batches = [first]
    search.tell(first, objective(first))
    while not search.done:
        batches.append(search.ask())
        search.tell(batches[-1], objective(batches[-1]))
    assert np.all(search.distribution["low"] == -1) and np.all(search.distribution["high"] == 1)
    # The same generator, never narrowed: the batches are plain U[-1, 1] draws.
    rng = np.random.default_rng(3)
    for batch in batches:
        np.testing.assert_array_equal(batch, rng.uniform(-1.0, 1.0, size=(6, 6, 9)))
    all_plans = np.concatenate(batches)
    best = int(np.argmax(objective(all_plans)))
    result = search.result()
    np.testing.assert_array_equal(result.best_plan, all_plans[best])
    assert result.best_reward == objective(all_plans)[best]
    assert result.best_iteration == best // 6


def test_a_resumed_search_ends_as_an_uninterrupted_one():
    whole = RandomSearch(CONFIG).run(objective)
    first = RandomSearch(CONFIG)
    for _ in range(2):
        plans = first.ask()
        first.tell(plans, objective(plans))
    state = json.loads(json.dumps(first.state_dict()))
    resumed = RandomSearch.from_state_dict(CONFIG, state).run(objective)
    np.testing.assert_array_equal(resumed.best_plan, whole.best_plan)
    assert resumed.history == whole.history


def test_a_cem_state_is_not_a_random_search_state():
    cem = CEM(CONFIG)
    plans = cem.ask()
    cem.tell(plans, objective(plans))
    with pytest.raises(ValueError, match="config"):
        RandomSearch.from_state_dict(CONFIG, cem.state_dict())
