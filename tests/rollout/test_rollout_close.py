"""Closing an engine on an interruption (Ctrl-C, SIGTERM) does not wait for the batch that
is running: a local shard stops before its next episode, a worker process is terminated,
and no closed worker is restarted."""

import threading
import warnings

import numpy as np
import pytest

from cc_drake import Factors
from cc_drake.rollout import RolloutEngine, Stopped


def _run_in_a_thread(engine, plans):
    """engine.run(plans) in another thread; the box receives its result or exception."""
    box = {}

    def target():
        try:
            box["result"] = engine.run(plans)
        except Exception as error:  # noqa: BLE001 (handed to the test)
            box["error"] = error

    thread = threading.Thread(target=target)
    thread.start()
    return thread, box


@pytest.mark.parametrize("backend", ["threads", "processes"])
def test_an_aborted_close_ends_the_running_batch_early(backend):
    plans = np.random.default_rng(1).uniform(-1, 1, (200, 6, 9))  # 200 episodes a worker
    engine = RolloutEngine([Factors(mass=0.1), Factors(mass=0.4)], backend=backend, workers=2)
    thread, box = _run_in_a_thread(engine, plans)
    thread.join(timeout=1.5)  # the batch is under way (it takes about a minute)
    assert thread.is_alive()
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a restarted worker would warn
        engine.close(abort=True)
    thread.join(timeout=10)
    assert not thread.is_alive(), "the batch was waited for"
    assert isinstance(box.get("error"), Stopped), box
    with pytest.raises(RuntimeError, match="closed"):
        engine.run(plans[:1])


def test_leaving_the_with_block_on_an_exception_does_not_wait_for_the_batch():
    """What Ctrl-C or SIGTERM does to a run: the exception leaves the ``with`` block while
    the workers are in a batch, and the engine closes without waiting for it."""
    plans = np.random.default_rng(2).uniform(-1, 1, (200, 6, 9))
    with pytest.raises(KeyboardInterrupt):
        with RolloutEngine([Factors(), Factors(mass=0.3)], backend="threads",
                           workers=2) as engine:
            thread, box = _run_in_a_thread(engine, plans)
            thread.join(timeout=1.5)
            raise KeyboardInterrupt
    thread.join(timeout=10)
    assert not thread.is_alive(), "the batch was waited for"
    assert isinstance(box.get("error"), Stopped), box
