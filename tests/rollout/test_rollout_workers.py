"""The workers' typed requests, and worker deaths on every backend that has worker
processes. The deaths are real: a worker process (or Ray actor) gets SIGKILL in the middle
of a batch, and the engine must restart it and give the uninterrupted result."""

import dataclasses
import multiprocessing
import os
import pickle
import signal
import threading

import numpy as np
import pytest

from cc_drake.rollout import (
    MAX_DEATHS_IN_A_ROW,
    Begin,
    Episodes,
    LocalWorker,
    ProcessWorker,
    RolloutEngine,
    RolloutWorkerError,
    RunPlans,
    StepKnot,
    WarmUp,
    WorkerDied,
)


def _pid(worker) -> int:
    """The process id of a worker ("processes": its Process; "ray": what the actor said)."""
    return worker.pid if hasattr(worker, "pid") else int(worker.where.split("pid ")[1].split()[0])


def assert_same(results, reference):
    for ours, theirs in zip(results, reference, strict=True):
        np.testing.assert_array_equal(ours.cube_states, theirs.cube_states)
        np.testing.assert_array_equal(ours.robot_states, theirs.robot_states)


def test_a_request_holds_a_read_only_copy_of_its_arrays():
    action = np.full(9, 0.5)
    request = StepKnot(2, action)
    action[:] = -1.0  # the caller reuses its buffer: a replayed request must not see it
    np.testing.assert_array_equal(request.action, np.full(9, 0.5))
    with pytest.raises(ValueError, match="read-only"):
        request.action[0] = 0.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        request.knot = 3
    plans = np.zeros((2, 6, 9))
    assert RunPlans(plans).plans is not plans and not RunPlans(plans).plans.flags.writeable


def test_requests_travel_through_a_pipe_as_they_are():
    for request in (WarmUp(), RunPlans(np.zeros((1, 6, 9))), Begin(), StepKnot(0, np.zeros(9)),
                    Episodes()):
        again = pickle.loads(pickle.dumps(request))
        assert type(again) is type(request)
        assert [np.asarray(getattr(again, f.name)).tolist() for f in dataclasses.fields(again)] \
            == [np.asarray(getattr(request, f.name)).tolist() for f in dataclasses.fields(request)]


@pytest.mark.parametrize("kind", ["local", "process"])
def test_a_worker_answers_each_request_as_its_shard_would(kind, factor_sets, plans,
                                                           serial_results):
    shard = factor_sets[1::2]  # what worker 1 of 2 owns
    if kind == "local":
        worker = LocalWorker(shard, None)
    else:
        worker = ProcessWorker(shard, None, context=multiprocessing.get_context("spawn"))
    try:
        assert worker.call(WarmUp()) == 2
        (episodes,) = worker.call(RunPlans(plans[:1]))
        np.testing.assert_array_equal([e.cube_states for e in episodes],
                                      serial_results[0].cube_states[1::2])
        assert worker.call(Begin()) is None
        for knot in range(6):
            states = worker.call(StepKnot(knot, plans[0][knot]))
        assert states.shape == (2, 13)
        np.testing.assert_array_equal([e.cube_states for e in worker.call(Episodes())],
                                      serial_results[0].cube_states[1::2])
    finally:
        worker.close()


@pytest.mark.slow
@pytest.mark.parametrize(("backend", "how"), [("processes", "killed by SIGKILL"),
                                              ("ray", r"died \(Ray: ")])
def test_a_worker_killed_mid_batch_is_restarted(request, factor_sets, backend, how, plans,
                                                serial_results):
    if backend == "ray":
        request.getfixturevalue("local_ray")
    batch = np.concatenate([plans] * 3)  # 12 episodes a worker: killed in the middle
    with RolloutEngine(factor_sets, backend=backend, workers=2) as engine:
        victim = _pid(engine._workers[1])
        killer = threading.Timer(0.2, os.kill, (victim, signal.SIGKILL))
        killer.start()
        with pytest.warns(RuntimeWarning, match=f"rollout worker 1 .*{how}.*variations \\[1, 3\\]"):
            results = engine.run(batch)
        killer.join()
        assert _pid(engine._workers[1]) != victim
        assert_same(results, serial_results * 3)
        assert_same(engine.run(plans[:1]), serial_results[:1])  # and it goes on working


def test_a_knot_by_knot_episode_survives_a_killed_worker(factor_sets, plans, serial_results):
    with RolloutEngine(factor_sets, backend="processes", workers=2) as engine:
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
    def call(self, request):
        raise WorkerDied("killed by SIGKILL")


def test_a_worker_that_keeps_dying_is_a_clear_error(monkeypatch, factor_sets):
    monkeypatch.setattr(RolloutEngine, "_NewWorker",
                        lambda self, index: _AlwaysDying([], None))
    with pytest.warns(RuntimeWarning, match="restarting"):
        with pytest.raises(RolloutWorkerError) as error:
            RolloutEngine(factor_sets, backend="threads", workers=2)
    message = str(error.value)
    assert f"died {MAX_DEATHS_IN_A_ROW} times in a row" in message
    assert "owns variations [0, 2] of 4" in message and "killed by SIGKILL" in message
