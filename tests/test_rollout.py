"""The rollout engine: shapes, determinism across backends, failures, bad input, the
"ray" backend and worker deaths."""

import importlib.util
import os
import signal
import sys
import threading

import numpy as np
import pytest

import cc_drake.scene
from cc_drake import Factors, simulate
from cc_drake.distributed import RaySession, check_address, import_ray
from cc_drake.episode import CUBE_POSITION
from cc_drake.rollout import MAX_DEATHS_IN_A_ROW, RolloutEngine, RolloutWorkerError
from cc_drake.rollout_workers import LocalWorker, WorkerDied

FACTOR_SETS = [Factors(mass=m) for m in (0.05, 0.2, 0.35, 0.5)]


def _invalid_factors(**values) -> Factors:
    """A Factors that skips validation, to make an episode fail for real."""
    factors = Factors()
    for name, value in values.items():
        object.__setattr__(factors, name, value)
    return factors


@pytest.fixture(scope="module")
def plans():
    return np.random.default_rng(0).uniform(-1, 1, (2, 6, 9))


@pytest.fixture(scope="module")
def serial_results(plans):
    with RolloutEngine(FACTOR_SETS, backend="serial") as engine:
        return engine.run(plans)


def test_shapes(serial_results):
    result = serial_results[0]
    assert result.trajectories.shape == (4, 198, 3)
    assert result.cube_states.shape == (4, 198, 13)
    assert result.robot_states.shape == (4, 198, 18)
    assert result.failures == (None,) * 4
    np.testing.assert_array_equal(result.trajectories, result.cube_states[:, :, CUBE_POSITION])


@pytest.mark.parametrize(("backend", "workers"), [("threads", 2), ("threads", 3), ("processes", 2)])
def test_same_trajectories_whatever_the_backend(plans, serial_results, backend, workers):
    with RolloutEngine(FACTOR_SETS, backend=backend, workers=workers) as engine:
        # A different call order: the second plan first, then both.
        engine.run(plans[1])
        results = engine.run(plans)
    for ours, reference in zip(results, serial_results, strict=True):
        np.testing.assert_array_equal(ours.cube_states, reference.cube_states)


def test_simulate_one_plan(plans, serial_results):
    result = simulate(plans[0], FACTOR_SETS[:2])
    np.testing.assert_array_equal(result.trajectories, serial_results[0].trajectories[:2])


def test_knot_by_knot_through_the_engine(plans, serial_results):
    with RolloutEngine(FACTOR_SETS, backend="threads", workers=2) as engine:
        engine.begin()
        for knot in range(6):
            states = engine.step_knot(knot, plans[0][knot])
            assert states.shape == (4, 13)
        result = engine.episodes()
    np.testing.assert_array_equal(result.cube_states, serial_results[0].cube_states)


@pytest.mark.parametrize("backend", ["serial", "processes"])
def test_a_failing_episode_does_not_stop_the_others(plans, serial_results, backend):
    # Gravity pointing up: a small cube falls up between the fingers, out of the arena.
    factor_sets = [FACTOR_SETS[0], _invalid_factors(gravity=20.0, size=0.02), FACTOR_SETS[1]]
    workers = 1 if backend == "serial" else 2
    with RolloutEngine(factor_sets, backend=backend, workers=workers) as engine:
        (result,) = engine.run(plans[0])
    assert result.failed.tolist() == [False, True, False]
    assert "left the arena" in result.failures[1]
    assert np.isnan(result.trajectories[1]).all()
    np.testing.assert_array_equal(result.trajectories[[0, 2]], serial_results[0].trajectories[:2])


def test_cube_checks_name_the_failure():
    from cc_drake.scene import _CheckCube

    states = np.zeros((198, 13))
    states[:, 6] = 0.03
    assert _CheckCube(states) is None
    states[50, 6] = -0.01
    assert "fell through the table at t = 0.204 s" in _CheckCube(states)
    states[50, 6] = 0.03
    states[60:, 4] = 0.4
    assert "left the arena" in _CheckCube(states)
    states[60:, 4] = 0.0
    states[70:, 6] = 1.5
    assert "left the arena at t = 0.284 s" in _CheckCube(states)


@pytest.fixture
def no_diagrams(monkeypatch):
    """Fails the test if any diagram is built."""

    def refuse(*args, **kwargs):
        raise AssertionError("a diagram was built before the input was checked")

    monkeypatch.setattr(cc_drake.scene.Variation, "__init__", refuse)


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

# The "ray" backend and worker deaths on every backend that has workers. The deaths are
# real: a worker process (or Ray actor) gets SIGKILL in the middle of a batch, and the
# engine must restart it and give the uninterrupted result.


def _pid(worker) -> int:
    """The process id of a worker ("processes": its Process; "ray": what the actor said)."""
    return worker.pid if hasattr(worker, "pid") else int(worker.where.split("pid ")[1].split()[0])


def assert_same(results, reference):
    for ours, theirs in zip(results, reference, strict=True):
        np.testing.assert_array_equal(ours.cube_states, theirs.cube_states)
        np.testing.assert_array_equal(ours.robot_states, theirs.robot_states)


@pytest.mark.slow
def test_ray_backend_equals_serial_bitwise(local_ray, plans, serial_results):
    with RolloutEngine(FACTOR_SETS, backend="ray", workers=2) as engine:
        engine.run(plans[1])  # another call order first
        assert_same(engine.run(plans), serial_results)
        engine.begin()
        for knot in range(6):
            engine.step_knot(knot, plans[0][knot])
        assert_same([engine.episodes()], serial_results[:1])


@pytest.mark.slow
@pytest.mark.parametrize(("backend", "how"), [("processes", "killed by SIGKILL"),
                                              ("ray", r"died \(Ray: ")])
def test_a_worker_killed_mid_batch_is_restarted(request, backend, how, plans, serial_results):
    if backend == "ray":
        request.getfixturevalue("local_ray")
    batch = np.concatenate([plans] * 3)  # 12 episodes a worker: killed in the middle
    with RolloutEngine(FACTOR_SETS, backend=backend, workers=2) as engine:
        victim = _pid(engine._workers[1])
        killer = threading.Timer(0.2, os.kill, (victim, signal.SIGKILL))
        killer.start()
        with pytest.warns(RuntimeWarning, match=f"rollout worker 1 .*{how}.*variations \\[1, 3\\]"):
            results = engine.run(batch)
        killer.join()
        assert _pid(engine._workers[1]) != victim
        assert_same(results, serial_results * 3)
        assert_same(engine.run(plans[:1]), serial_results[:1])  # and it goes on working


def test_a_knot_by_knot_episode_survives_a_killed_worker(plans, serial_results):
    with RolloutEngine(FACTOR_SETS, backend="processes", workers=2) as engine:
        engine.begin()
        for knot in range(6):
            if knot == 3:
                os.kill(engine._workers[0].pid, signal.SIGKILL)
                engine._workers[0]._process.join()
                with pytest.warns(RuntimeWarning, match="killed by SIGKILL"):
                    engine.step_knot(knot, plans[0][knot])
            else:
                engine.step_knot(knot, plans[0][knot])
        assert_same([engine.episodes()], serial_results[:1])


class _AlwaysDying(LocalWorker):
    def call(self, method, *args):
        raise WorkerDied("killed by SIGKILL")


def test_a_worker_that_keeps_dying_is_a_clear_error(monkeypatch):
    monkeypatch.setattr(RolloutEngine, "_NewWorker",
                        lambda self, index: _AlwaysDying([], None))
    with pytest.warns(RuntimeWarning, match="restarting"):
        with pytest.raises(RolloutWorkerError) as error:
            RolloutEngine(FACTOR_SETS, backend="threads", workers=2)
    message = str(error.value)
    assert f"died {MAX_DEATHS_IN_A_ROW} times in a row" in message
    assert "owns variations [0, 2] of 4" in message and "killed by SIGKILL" in message


@pytest.fixture
def no_ray(monkeypatch, no_diagrams):
    """Ray looks uninstalled (and no diagram may be built)."""
    find_spec = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *a: None if name == "ray" else find_spec(name, *a))
    monkeypatch.setitem(sys.modules, "ray", None)


def test_without_ray_the_backend_is_a_clear_error(no_ray):
    with pytest.raises(ValueError, match=r"pip install 'cc-drake\[ray\]'"):
        simulate(np.zeros((6, 9)), FACTOR_SETS, backend="ray", workers=2)
    with pytest.raises(ValueError, match=r"pip install 'cc-drake\[ray\]'"):
        import_ray()


@pytest.mark.parametrize("address", ["nohost", "host:port", "ray://", ""])
def test_a_malformed_address_is_refused(address):
    with pytest.raises(ValueError, match="is invalid: give auto"):
        check_address(address)


def test_an_address_where_nothing_answers_is_a_clear_error():
    pytest.importorskip("ray")
    with pytest.raises(ValueError, match="127.0.0.1:9: no Ray cluster answers there"):
        RaySession("127.0.0.1:9").__enter__()
