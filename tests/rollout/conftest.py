"""Shared by the rollout tests: four variations, two plans and their serial episodes."""

import numpy as np
import pytest

import cc_drake.scene
from cc_drake import Factors


@pytest.fixture(scope="session")
def factor_sets() -> list[Factors]:
    """Four cubes of different masses."""
    return [Factors(mass=m) for m in (0.05, 0.2, 0.35, 0.5)]


@pytest.fixture(scope="session")
def plans() -> np.ndarray:
    """Two random (6, 9) plans."""
    return np.random.default_rng(0).uniform(-1, 1, (2, 6, 9))


@pytest.fixture(scope="session")
def serial_results(factor_sets, plans):
    """The reference: both plans on the four cubes, serial backend."""
    from cc_drake.rollout import RolloutEngine

    with RolloutEngine(factor_sets, backend="serial") as engine:
        return engine.run(plans)


@pytest.fixture
def no_diagrams(monkeypatch):
    """Fails the test if any diagram is built."""

    def refuse(*args, **kwargs):
        raise AssertionError("a diagram was built before the input was checked")

    monkeypatch.setattr(cc_drake.scene.Variation, "__init__", refuse)
