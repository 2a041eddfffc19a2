"""Spinning friction: a spinning cube spins down as mu_spin * f_n * t = I * dw."""

import numpy as np
import pytest

from cc_drake import Factors
from cc_drake.scene import SceneConfig, Variation
from cc_drake.systems.plan_source import FRAME_PERIOD


def _spin_down(factors: Factors, hold_plan, *, w0: float = 5.0, frames: int = 100,
               spinning: bool = True) -> np.ndarray:
    """The cube's yaw rate (rad/s) per frame after starting at w0 about z."""
    variation = Variation(factors, SceneConfig(spinning_friction=spinning))
    variation.begin()
    variation.plan_source.set_plan(hold_plan)
    plant = variation.plant
    plant_context = plant.GetMyMutableContextFromRoot(variation.context)
    plant.SetVelocities(plant_context, variation.cube, [0.0, 0.0, w0, 0.0, 0.0, 0.0])
    rates = []
    for frame in range(1, frames + 1):
        variation.simulator.AdvanceTo(frame * FRAME_PERIOD)
        rates.append(plant.GetVelocities(plant_context, variation.cube)[2])
    return np.array(rates)


def _stop_time(rates: np.ndarray) -> float:
    stopped = np.flatnonzero(np.abs(rates) < 0.05)
    return (stopped[0] + 1) * FRAME_PERIOD if stopped.size else np.inf


def test_spin_down_matches_the_analytic_time(hold_plan):
    """No lateral friction: only spinning friction acts, t = I * w0 / (mu * m * g)."""
    factors = Factors(lateral_friction=0.0, spinning_friction=0.01)
    rates = _spin_down(factors, hold_plan)
    inertia = factors.mass * factors.size**2 / 6
    analytic = inertia * 5.0 / (factors.spinning_friction * factors.mass * 9.81)
    assert _stop_time(rates) == pytest.approx(analytic, rel=0.25)
    assert np.all(rates > -0.05)  # it stops; it never spins back


def test_larger_spinning_friction_stops_sooner(hold_plan):
    low = _stop_time(_spin_down(Factors(lateral_friction=0.1, spinning_friction=0.001), hold_plan))
    high = _stop_time(_spin_down(Factors(lateral_friction=0.1, spinning_friction=0.5), hold_plan))
    assert high < low


def test_without_the_system_the_factor_has_no_effect(hold_plan):
    a = _spin_down(Factors(lateral_friction=0.0, spinning_friction=0.01), hold_plan,
                   frames=20, spinning=False)
    assert a[-1] == pytest.approx(5.0, abs=0.05)  # frictionless: keeps spinning
