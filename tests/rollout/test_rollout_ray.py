"""The "ray" backend (bitwise the serial episodes) and the Ray session: Ray missing, bad
addresses, a cluster that does not answer."""

import importlib.util
import sys

import numpy as np
import pytest

from cc_drake import simulate
from cc_drake.rollout import RaySession, RolloutEngine, check_address, import_ray


def assert_same(results, reference):
    for ours, theirs in zip(results, reference, strict=True):
        np.testing.assert_array_equal(ours.cube_states, theirs.cube_states)
        np.testing.assert_array_equal(ours.robot_states, theirs.robot_states)


@pytest.mark.slow
def test_ray_backend_equals_serial_bitwise(local_ray, factor_sets, plans, serial_results):
    with RolloutEngine(factor_sets, backend="ray", workers=2) as engine:
        engine.run(plans[1])  # another call order first
        assert_same(engine.run(plans), serial_results)
        engine.begin()
        for knot in range(6):
            engine.step_knot(knot, plans[0][knot])
        assert_same([engine.episodes()], serial_results[:1])


@pytest.fixture
def no_ray(monkeypatch, no_diagrams):
    """Ray looks uninstalled (and no diagram may be built)."""
    find_spec = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *a: None if name == "ray" else find_spec(name, *a))
    monkeypatch.setitem(sys.modules, "ray", None)


def test_without_ray_the_backend_is_a_clear_error(no_ray, factor_sets):
    with pytest.raises(ValueError, match=r"pip install 'cc-drake\[ray\]'"):
        simulate(np.zeros((6, 9)), factor_sets, backend="ray", workers=2)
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
