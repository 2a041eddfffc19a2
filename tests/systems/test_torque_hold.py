"""The motors' torque is held for the original's 4 ms at any plant step."""

import numpy as np
import pytest
from pydrake.multibody.plant import MultibodyPlantConfig

from cc_drake.factors import Factors
from cc_drake.scene import SceneConfig, Variation
from cc_drake.systems.torque_hold import TorqueHold

PLANS = np.random.default_rng(1).uniform(-1.0, 1.0, (3, 6, 9))
FREE_FRAMES = 10
"""Frames before any finger reaches the cube or the table for these plans."""


def _config(step: float, hold: bool) -> SceneConfig:
    return SceneConfig(plant=MultibodyPlantConfig(
        time_step=step, contact_model="hydroelastic_with_fallback",
        discrete_contact_approximation="lagged"), hold_torque=hold)


def _free_joint_angles(step: float, hold: bool) -> np.ndarray:
    variation = Variation(Factors(), _config(step, hold))
    return np.array([variation.run(plan).robot_states[:FREE_FRAMES, :9] for plan in PLANS])


def test_the_hold_is_added_only_below_the_4_ms_step():
    def names(step, hold=True):
        return {s.get_name() for s in Variation(Factors(), _config(step, hold)).diagram.GetSystems()}

    assert "torque_hold" not in names(0.004)
    assert "torque_hold" in names(0.002)
    assert "torque_hold" not in names(0.002, hold=False)


def test_the_plant_sees_one_torque_per_4_ms_period():
    variation = Variation(Factors(), _config(0.001, True))
    variation.begin()
    variation.plan_source.set_plan(PLANS[0])
    plant, context = variation.plant, variation.context
    seen = {}
    for k in range(1, 13):
        variation.simulator.AdvanceTo(k * 0.001)
        plant_context = plant.GetMyContextFromRoot(context)
        seen[k] = plant.get_actuation_input_port(variation.robot).Eval(plant_context).copy()
    # The steps at 4-7 ms (one period) see one torque, those at 8-11 ms the next one.
    for period in ((4, 5, 6, 7), (8, 9, 10, 11)):
        assert all(np.array_equal(seen[period[0]], seen[k]) for k in period)
    assert not np.allclose(seen[7], seen[8]) and not np.allclose(seen[11], seen[12])


def test_holding_makes_a_finer_step_move_the_fingers_as_the_4_ms_law_does():
    """Free motion (no contact yet): with the hold, a 2 ms plant follows the 4 ms one
    much more closely than when the law is evaluated at every 2 ms step."""
    reference = _free_joint_angles(0.004, True)
    held = np.sqrt(np.mean((_free_joint_angles(0.002, True) - reference) ** 2))
    every_step = np.sqrt(np.mean((_free_joint_angles(0.002, False) - reference) ** 2))
    assert held < 0.7 * every_step


@pytest.mark.parametrize("period, step", [(0.004, 0.003), (0.004, 0.0), (0.002, 0.004)])
def test_a_period_that_is_not_a_multiple_of_the_step_is_refused(period, step):
    with pytest.raises(ValueError, match="TorqueHold"):
        TorqueHold(9, period, step)
