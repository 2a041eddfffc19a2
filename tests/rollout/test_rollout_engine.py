"""The rollout engine: shapes, determinism across backends, failures and bad input."""

import numpy as np
import pytest

from cc_drake import Factors, simulate
from cc_drake.episode import CUBE_POSITION
from cc_drake.rollout import RolloutEngine


def _invalid_factors(**values) -> Factors:
    """A Factors that skips validation, to make an episode fail for real."""
    factors = Factors()
    for name, value in values.items():
        object.__setattr__(factors, name, value)
    return factors


def test_shapes(serial_results):
    result = serial_results[0]
    assert result.trajectories.shape == (4, 198, 3)
    assert result.cube_states.shape == (4, 198, 13)
    assert result.robot_states.shape == (4, 198, 18)
    assert result.failures == (None,) * 4
    np.testing.assert_array_equal(result.trajectories, result.cube_states[:, :, CUBE_POSITION])


@pytest.mark.parametrize(("backend", "workers"), [("threads", 2), ("threads", 3), ("processes", 2)])
def test_same_trajectories_whatever_the_backend(factor_sets, plans, serial_results, backend,
                                                 workers):
    with RolloutEngine(factor_sets, backend=backend, workers=workers) as engine:
        # A different call order: the second plan first, then both.
        engine.run(plans[1])
        results = engine.run(plans)
    for ours, reference in zip(results, serial_results, strict=True):
        np.testing.assert_array_equal(ours.cube_states, reference.cube_states)


def test_simulate_one_plan(factor_sets, plans, serial_results):
    result = simulate(plans[0], factor_sets[:2])
    np.testing.assert_array_equal(result.trajectories, serial_results[0].trajectories[:2])


def test_knot_by_knot_through_the_engine(factor_sets, plans, serial_results):
    with RolloutEngine(factor_sets, backend="threads", workers=2) as engine:
        engine.begin()
        for knot in range(6):
            states = engine.step_knot(knot, plans[0][knot])
            assert states.shape == (4, 13)
        result = engine.episodes()
    np.testing.assert_array_equal(result.cube_states, serial_results[0].cube_states)


@pytest.mark.parametrize("backend", ["serial", "processes"])
def test_a_failing_episode_does_not_stop_the_others(factor_sets, plans, serial_results, backend):
    # Gravity pointing up: a small cube falls up between the fingers, out of the arena.
    factor_sets = [factor_sets[0], _invalid_factors(gravity=20.0, size=0.02), factor_sets[1]]
    workers = 1 if backend == "serial" else 2
    with RolloutEngine(factor_sets, backend=backend, workers=workers) as engine:
        (result,) = engine.run(plans[0])
    assert result.failed.tolist() == [False, True, False]
    assert "left the arena" in result.failures[1]
    assert np.isnan(result.trajectories[1]).all()
    np.testing.assert_array_equal(result.trajectories[[0, 2]], serial_results[0].trajectories[:2])


def test_cube_checks_name_the_failure():
    from cc_drake.scene import check_cube_states

    states = np.zeros((198, 13))
    states[:, 6] = 0.03
    assert check_cube_states(states) is None
    states[50, 6] = -0.01
    assert "fell through the table at t = 0.204 s" in check_cube_states(states)
    states[50, 6] = 0.03
    states[60:, 4] = 0.4
    assert "left the arena" in check_cube_states(states)
    states[60:, 4] = 0.0
    states[70:, 6] = 1.5
    assert "left the arena at t = 0.284 s" in check_cube_states(states)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"plan": np.zeros((6, 8))}, r"shape \(6, 8\)"),
        ({"plan": np.full((6, 9), 2.0)}, r"outside \[-1, 1\]"),
        ({"plan": np.full((6, 9), np.nan)}, "not finite"),
        ({"plan": np.zeros((2, 6, 9))}, "is a batch"),
        ({"backend": "gpu"}, "backend 'gpu' is unknown"),
        ({"backend": "threads", "workers": 0}, "workers 0 is invalid"),
        ({"backend": "serial", "workers": 2}, "invalid for the serial backend"),
        ({"factor_sets": []}, "factor_sets: empty"),
        ({"factor_sets": [{"mass": 0.1}]}, r"factor_sets\[0\]: dict is not a cc_drake.Factors"),
    ],
)
def test_bad_input_is_rejected_before_any_simulation(no_diagrams, kwargs, message):
    arguments = {"plan": np.zeros((6, 9)), "factor_sets": [Factors()], **kwargs}
    with pytest.raises(ValueError, match=message):
        simulate(arguments.pop("plan"), arguments.pop("factor_sets"), **arguments)


def test_step_knot_rejects_bad_actions():
    with RolloutEngine([Factors()], backend="serial") as engine:
        engine.begin()
        with pytest.raises(ValueError, match="knot: 6 is invalid"):
            engine.step_knot(6, np.zeros(9))
        with pytest.raises(ValueError, match="outside"):
            engine.step_knot(0, np.full(9, 1.5))
