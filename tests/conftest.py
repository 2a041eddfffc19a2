"""Shared fixtures: a fixed pushing plan and small helpers."""

import numpy as np
import pytest


@pytest.fixture(scope="session")
def push_plan() -> np.ndarray:
    """A (6, 9) plan whose fingers push the default cube (found by search, seed 0).

    Under it a 0.05 kg cube moves ~75 mm and a 0.5 kg cube ~5 mm.
    """
    return np.random.default_rng(0).uniform(-1.0, 1.0, (6, 9))


@pytest.fixture(scope="session")
def hold_plan() -> np.ndarray:
    """A (6, 9) plan holding the start pose: the fingers never touch the cube."""
    from cc_drake.episode import JOINT_HIGH, JOINT_LOW, START_POSITIONS

    action = 2.0 * (START_POSITIONS - JOINT_LOW) / (JOINT_HIGH - JOINT_LOW) - 1.0
    return np.tile(action, (6, 1))


@pytest.fixture(scope="session")
def local_ray():
    """A private local Ray (2 CPUs, no dashboard) for this test process (each xdist
    worker gets its own), shut down at the end of the session; skipped without Ray."""
    ray = pytest.importorskip("ray")
    started = not ray.is_initialized()
    if started:
        ray.init(address="local", num_cpus=2, include_dashboard=False,
                 logging_level="WARNING", log_to_driver=False)
    yield ray
    if started:
        ray.shutdown()
