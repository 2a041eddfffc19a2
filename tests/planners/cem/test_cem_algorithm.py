"""Tests of CEM (cc_drake.planners.cem.algorithm) on synthetic objectives (no simulation)."""

import json
import math

import numpy as np
import pytest

from cc_drake.planners import CEM, CEMConfig, CEMResult, IterationRecord

SAMPLERS = ["uniform", "gaussian"]


def quadratic(target):
    """Objective -||plan - target||^2: plans (P, H, A) -> rewards (P,)."""
    return lambda plans: -((plans - target) ** 2).sum(axis=(1, 2))


# Settings where each sampler converges for every seed tried (50): the uniform bounds need
# many plans and few elites, the gaussian a small std floor.
CONVERGING = {
    "uniform": dict(n_plans=60, elite_fraction=0.06, horizon=1, action_dim=2),
    "gaussian": dict(n_plans=20, elite_fraction=0.2, min_std=0.02, horizon=2, action_dim=3),
}


@pytest.mark.parametrize("seed", range(3))
@pytest.mark.parametrize("sampler", SAMPLERS)
def test_finds_the_optimum_of_a_quadratic(sampler, seed):
    kwargs = CONVERGING[sampler]
    target = np.array([[0.5, -0.3, 0.8], [-0.7, 0.1, 0.0]])[
        : kwargs["horizon"], : kwargs["action_dim"]
    ]
    config = CEMConfig(n_iterations=60, sampler=sampler, seed=seed, **kwargs)
    result = CEM(config).run(quadratic(target))
    assert isinstance(result, CEMResult)
    assert result.best_plan.shape == target.shape
    np.testing.assert_allclose(result.best_plan, target, atol=0.03)
    assert result.best_reward > -2e-3
    assert len(result.history) == 60
    assert result.history[-1].best_reward > result.history[0].best_reward


def test_uniform_bounds_collapse_with_two_elites_the_gaussian_floor_does_not():
    # Why the default is gaussian: with the paper's 5 plans and 2 elites the original's
    # bounds shrink to a point within a few dozen iterations; the std floor keeps searching.
    target = np.random.default_rng(1).uniform(-0.9, 0.9, (6, 9))
    uniform, gaussian = CEM(CEMConfig(sampler="uniform")), CEM(CEMConfig(sampler="gaussian"))
    for cem in (uniform, gaussian):
        for _ in range(50):
            plans = cem.ask()
            cem.tell(plans, quadratic(target)(plans))
    width = uniform.distribution["high"] - uniform.distribution["low"]
    assert np.median(width) < 1e-3
    assert np.all(gaussian.distribution["std"] >= 0.1)


@pytest.mark.parametrize("sampler", SAMPLERS)
def test_paper_settings_improve_on_random_plans(sampler):
    target = np.random.default_rng(7).uniform(-0.9, 0.9, (6, 9))
    result = CEM(CEMConfig(sampler=sampler, n_iterations=40)).run(quadratic(target))
    first = result.history[0]
    assert result.best_reward > first.best_reward + 5.0
    assert np.all(np.abs(result.best_plan) <= 1.0)


@pytest.mark.parametrize("sampler", SAMPLERS)
def test_ask_is_a_batch_in_bounds_and_stable_until_tell(sampler):
    cem = CEM(CEMConfig(sampler=sampler, init_std=1.0))
    plans = cem.ask()
    assert plans.shape == (5, 6, 9)
    assert plans.min() >= -1.0 and plans.max() <= 1.0
    np.testing.assert_array_equal(cem.ask(), plans)
    plans[0] = 7.0  # the caller's copy, not the planner's
    assert cem.ask().max() <= 1.0
    cem.tell(cem.ask(), np.arange(5.0))
    assert not np.array_equal(cem.ask(), plans)


def test_uniform_refit_widens_the_elites_span_by_its_width_and_clips():
    config = CEMConfig(n_plans=4, elite_fraction=0.5, sampler="uniform", horizon=1, action_dim=3)
    cem = CEM(config)
    plans = np.array(
        [
            [[0.1, -0.9, 0.5]],  # elite (reward 3)
            [[1.0, 1.0, -1.0]],  # not an elite
            [[0.2, -0.5, 0.9]],  # elite (reward 2)
            [[-1.0, 0.0, 0.0]],  # not an elite
        ]
    )
    record = cem.tell(plans, np.array([3.0, 0.0, 2.0, -1.0]))
    assert record.elite_rewards == (3.0, 2.0)
    dist = cem.distribution
    # entry 0: span [0.1, 0.2], width 0.1 -> [0.0, 0.3]
    # entry 1: span [-0.9, -0.5], width 0.4 -> [-1.3, -0.1] clipped to [-1, -0.1]
    # entry 2: span [0.5, 0.9], width 0.4 -> [0.1, 1.3] clipped to [0.1, 1]
    np.testing.assert_allclose(dist["low"], [[0.0, -1.0, 0.1]], atol=1e-12)
    np.testing.assert_allclose(dist["high"], [[0.3, -0.1, 1.0]], atol=1e-12)
    samples = cem.ask()
    assert np.all(samples >= dist["low"] - 1e-12) and np.all(samples <= dist["high"] + 1e-12)


def test_gaussian_refit_smooths_mean_and_std_and_floors_std():
    config = CEMConfig(
        n_plans=5,
        elite_fraction=0.6,
        sampler="gaussian",
        smoothing=0.5,
        init_std=0.5,
        min_std=0.2,
        horizon=1,
        action_dim=2,
    )
    cem = CEM(config)
    np.testing.assert_array_equal(cem.distribution["mean"], np.zeros((1, 2)))
    np.testing.assert_array_equal(cem.distribution["std"], np.full((1, 2), 0.5))
    plans = np.array([[[0.2, 0.4]], [[0.4, 0.4]], [[-1.0, 1.0]], [[0.6, 0.4]], [[1.0, -1.0]]])
    cem.tell(plans, np.array([3.0, 2.0, -5.0, 1.0, -4.0]))
    # elites: entry 0 {0.2, 0.4, 0.6} mean 0.4, std sqrt(0.08/3); entry 1 all 0.4, std 0.
    elite_std = math.sqrt(0.08 / 3)
    mean1 = np.array([[0.5 * 0.4, 0.5 * 0.4]])
    std1 = np.array([[0.5 * elite_std + 0.25, 0.25]])
    np.testing.assert_allclose(cem.distribution["mean"], mean1)
    np.testing.assert_allclose(cem.distribution["std"], std1)
    # Second refit from the first: the floor 0.2 binds on entry 1 (0.5 * 0 + 0.5 * 0.25).
    plans = np.array([[[-0.6, -0.2]], [[0.9, 0.9]], [[0.0, -0.2]], [[-0.9, 0.9]], [[0.6, -0.2]]])
    cem.tell(plans, np.array([1.0, 0.0, 1.0, 0.0, 1.0]))
    # elites: entry 0 {-0.6, 0, 0.6} mean 0, std sqrt(0.24); entry 1 all -0.2, std 0.
    mean2 = 0.5 * mean1 + 0.5 * np.array([[0.0, -0.2]])
    np.testing.assert_allclose(cem.distribution["mean"], mean2)
    std2 = [[0.5 * math.sqrt(0.24) + 0.5 * std1[0, 0], 0.2]]
    np.testing.assert_allclose(cem.distribution["std"], std2)


@pytest.mark.parametrize("n_plans", [2, 3, 5])
@pytest.mark.parametrize("sampler", SAMPLERS)
def test_never_fewer_than_two_elites(n_plans, sampler):
    config = CEMConfig(n_plans=n_plans, elite_fraction=0.1, sampler=sampler, min_std=0.0)
    assert config.n_elite == 2
    cem = CEM(config)
    record = cem.tell(cem.ask(), np.arange(float(n_plans)))
    assert len(record.elite_rewards) == 2
    # One elite would collapse the distribution to a point; two keep it open.
    spread = (
        cem.distribution["high"] - cem.distribution["low"]
        if sampler == "uniform"
        else cem.distribution["std"]
    )
    assert np.all(spread > 0)


def test_best_plan_is_the_best_ever_seen_not_the_last():
    calls = []

    def objective(plans):
        # Iteration 2 holds the best reward (plan 3); every later iteration is worse.
        calls.append(plans)
        rewards = np.full(len(plans), -float(len(calls)))
        if len(calls) == 3:
            rewards[3] = 10.0
        return rewards, {"f1": rewards * 2, "silhouette": rewards + 1}

    result = CEM(CEMConfig(n_iterations=8)).run(objective)
    assert result.best_iteration == 2
    assert result.best_reward == 10.0
    np.testing.assert_array_equal(result.best_plan, calls[2][3])
    assert not np.array_equal(result.best_plan, calls[-1][0])
    assert result.best_info == {"f1": 20.0, "silhouette": 11.0}
    assert [r.best_so_far for r in result.history] == [-1.0, -1.0, 10, 10, 10, 10, 10, 10]
    assert result.history[2].best_info == {"f1": 20.0, "silhouette": 11.0}
    assert result.history[5].best_reward == -6.0


def test_nan_and_infinite_rewards_rank_worst_and_never_become_best():
    def objective(plans):
        rewards = -((plans - 0.2) ** 2).sum(axis=(1, 2))
        rewards[0], rewards[1] = np.nan, np.inf
        return rewards

    cem = CEM(CEMConfig(n_iterations=5))
    plans = cem.ask()
    record = cem.tell(plans, objective(plans))
    assert record.n_nonfinite == 2
    assert all(math.isfinite(r) for r in record.elite_rewards)
    assert math.isfinite(record.best_reward) and math.isfinite(record.mean_reward)
    expected = -((plans[2:] - 0.2) ** 2).sum(axis=(1, 2))
    assert record.best_reward == expected.max()
    assert record.mean_reward == pytest.approx(expected.mean())
    result = cem.run(objective)
    assert math.isfinite(result.best_reward)
    assert result.best_iteration >= 0


def test_all_nan_iterations_keep_the_distribution_and_the_best():
    cem = CEM(CEMConfig(sampler="gaussian"))
    before = cem.distribution
    record = cem.tell(cem.ask(), np.full(5, np.nan))
    assert record.n_nonfinite == 5 and record.elite_rewards == ()
    assert math.isnan(record.best_reward) and math.isnan(record.best_so_far)
    np.testing.assert_array_equal(cem.distribution["mean"], before["mean"])
    result = cem.result()
    assert result.best_plan is None and result.best_iteration == -1
    assert math.isnan(result.best_reward)
    # One finite reward becomes the best but cannot refit alone.
    plans = cem.ask()
    cem.tell(plans, np.array([np.nan, np.nan, 0.5, np.nan, np.nan]))
    np.testing.assert_array_equal(cem.distribution["std"], before["std"])
    np.testing.assert_array_equal(cem.result().best_plan, plans[2])
    assert cem.result().best_iteration == 1


def test_callback_receives_every_record_in_order():
    seen = []
    result = CEM(CEMConfig(n_iterations=7)).run(
        lambda p: -np.abs(p).sum(axis=(1, 2)), callback=seen.append
    )
    assert [r.iteration for r in seen] == list(range(7))
    assert seen == result.history
    assert all(isinstance(r, IterationRecord) for r in seen)


def test_record_round_trips_through_json():
    record = IterationRecord(3, 0.5, math.nan, (0.5, 0.25), {"f1": -math.inf, "silhouette": 0.1}, 0.7, 2)
    again = IterationRecord.from_dict(json.loads(json.dumps(record.to_dict(), allow_nan=False)))
    assert again.to_dict() == record.to_dict()
    assert math.isnan(again.mean_reward) and again.best_info["f1"] == -math.inf


def test_same_seed_same_plans_and_no_global_seeding():
    # The legacy global generator is what a stray np.random.seed would touch.
    np.random.seed(123)  # noqa: NPY002
    before = np.random.get_state()[1].copy()  # noqa: NPY002
    a, b = CEM(CEMConfig(seed=4)), CEM(CEMConfig(seed=4))
    np.testing.assert_array_equal(a.ask(), b.ask())
    assert not np.array_equal(a.ask(), CEM(CEMConfig(seed=5)).ask())
    np.testing.assert_array_equal(np.random.get_state()[1], before)  # noqa: NPY002


class _Killed(Exception):
    pass


@pytest.mark.parametrize("sampler", SAMPLERS)
def test_resumed_run_equals_uninterrupted_run(sampler):
    config = CEMConfig(n_iterations=12, sampler=sampler, seed=11)
    target = np.linspace(-0.8, 0.8, 54).reshape(6, 9)

    def recording(log):
        def objective(plans):
            log.append(plans.copy())
            rewards = -((plans - target) ** 2).sum(axis=(1, 2))
            return rewards, {"f1": rewards / 2, "silhouette": -rewards}

        return objective

    full_log = []
    full = CEM(config).run(recording(full_log))

    checkpoint = {}

    def save_then_die(record):
        checkpoint["state"] = json.dumps(cem.state_dict(), allow_nan=False)
        if record.iteration == 4:
            raise _Killed

    cem = CEM(config)
    part_log = []
    with pytest.raises(_Killed):
        cem.run(recording(part_log), callback=save_then_die)
    resumed = CEM.from_state_dict(config, json.loads(checkpoint["state"]))
    assert resumed.iteration == 5
    resumed_result = resumed.run(recording(part_log))

    assert len(part_log) == len(full_log) == 12
    for mine, theirs in zip(part_log, full_log, strict=True):
        np.testing.assert_array_equal(mine, theirs)
    np.testing.assert_array_equal(resumed_result.best_plan, full.best_plan)
    assert resumed_result.best_reward == full.best_reward
    assert resumed_result.best_info == full.best_info
    assert resumed_result.best_iteration == full.best_iteration
    assert resumed_result.history == full.history


def test_checkpoint_between_ask_and_tell_resumes_exactly():
    config = CEMConfig(n_iterations=3, seed=2)
    cem = CEM(config)
    cem.tell(cem.ask(), np.arange(5.0))
    plans = cem.ask()
    state = json.loads(json.dumps(cem.state_dict()))
    resumed = CEM.from_state_dict(config, state)
    np.testing.assert_array_equal(resumed.ask(), plans)
    cem.tell(plans, np.arange(5.0))
    resumed.tell(plans, np.arange(5.0))
    np.testing.assert_array_equal(resumed.ask(), cem.ask())


def test_bad_state_is_a_clear_error():
    config = CEMConfig(n_iterations=3)
    cem = CEM(config)
    cem.tell(cem.ask(), np.arange(5.0))
    state = cem.state_dict()
    with pytest.raises(ValueError, match="config"):
        CEM.from_state_dict(CEMConfig(n_iterations=3, seed=1), state)
    with pytest.raises(ValueError, match="malformed"):
        CEM.from_state_dict(config, {k: v for k, v in state.items() if k != "rng"})
    bad = dict(state, distribution={"mean": [[0.0]], "std": [[1.0]]})
    with pytest.raises(ValueError, match="shape"):
        CEM.from_state_dict(config, bad)
    with pytest.raises(ValueError, match="records"):
        CEM.from_state_dict(config, dict(state, iteration=2))


def test_tell_rejects_badly_shaped_input():
    cem = CEM(CEMConfig())
    plans = cem.ask()
    with pytest.raises(ValueError, match="plans"):
        cem.tell(plans[:, :3], np.zeros(5))
    with pytest.raises(ValueError, match="rewards"):
        cem.tell(plans, np.zeros(4))
    with pytest.raises(ValueError, match="info"):
        cem.tell(plans, np.zeros(5), {"f1": np.zeros(3)})


