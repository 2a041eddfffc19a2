"""An engine given other cubes reuses its diagrams and runs what a new engine runs."""

import numpy as np
import pytest

from cc_drake import Factors
from cc_drake.rollout import EnginePool, RolloutEngine

CUBES = [Factors(mass=0.1, size=0.06), Factors(lateral_friction=0.4), Factors(gravity=-6.0)]


def _fresh(cubes, plans):
    with RolloutEngine(cubes, backend="serial") as engine:
        return engine.run(plans)


@pytest.mark.parametrize("backend", ["threads", "processes"])
def test_set_factor_sets_equals_a_new_engine(factor_sets, plans, backend):
    with RolloutEngine(factor_sets, backend=backend, workers=2) as engine:
        engine.run(plans[:1])
        built = engine.set_factor_sets(CUBES)  # fewer cubes: nothing to build
        assert built == 0 and len(engine) == 3
        got = engine.run(plans)
        more = CUBES + [Factors(spinning_friction=0.08), Factors(size=0.09)]
        assert engine.set_factor_sets(more) == 1  # 4 were built (one kept idle); 1 new
        grown = engine.run(plans[:1])
    for result, expected in zip(got, _fresh(CUBES, plans), strict=True):
        assert np.array_equal(result.cube_states, expected.cube_states, equal_nan=True)
    assert np.array_equal(grown[0].cube_states, _fresh(more, plans[:1])[0].cube_states)


def test_set_factor_sets_refuses_what_is_not_factors(factor_sets):
    with RolloutEngine(factor_sets[:1], backend="serial") as engine:
        with pytest.raises(ValueError, match=r"factor_sets\[1\]"):
            engine.set_factor_sets([Factors(), "heavy"])
        assert engine.factor_sets == tuple(factor_sets[:1])


def test_a_pool_builds_once_and_keeps_its_engine(plans):
    with EnginePool(backend="serial") as pool:
        with pool(CUBES) as engine:
            first = engine
            engine.run(plans[:1])
        with pool(CUBES[:2]) as engine:
            assert engine is first and len(engine) == 2
            result = engine.run(plans[:1])[0]
        assert pool.diagrams_built == 3
    assert np.array_equal(result.cube_states, _fresh(CUBES[:2], plans[:1])[0].cube_states)


def test_an_exception_in_a_call_closes_the_pools_engine():
    pool = EnginePool(backend="serial")
    with pytest.raises(KeyError):
        with pool(CUBES[:1]) as engine:
            raise KeyError("interrupted")
    with pytest.raises(RuntimeError, match="closed"):
        engine.run(np.zeros((6, 9)))


def test_a_pool_checks_its_backend_before_building(no_diagrams):
    with pytest.raises(ValueError, match="backend 'gpu'"):
        EnginePool(backend="gpu")
