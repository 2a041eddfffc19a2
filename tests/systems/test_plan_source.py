"""The plan source maps a plan to joint targets, and the built-in PD tracks them."""

import numpy as np
import pytest

from cc_drake import Factors
from cc_drake.scene import Variation
from cc_drake.systems.plan_source import (
    FRAME_PERIOD,
    FRAMES_PER_KNOT,
    JOINT_HIGH,
    JOINT_LOW,
    plan_to_joint_targets,
    plan_trajectory,
    validate_plan,
)


def test_actions_map_to_the_joint_range():
    np.testing.assert_allclose(plan_to_joint_targets(-np.ones(9)), JOINT_LOW)
    np.testing.assert_allclose(plan_to_joint_targets(np.ones(9)), JOINT_HIGH)
    np.testing.assert_allclose(plan_to_joint_targets(np.zeros(9)), (JOINT_LOW + JOINT_HIGH) / 2)


def test_trajectory_is_a_zero_order_hold_of_33_frames_per_knot():
    plan = np.linspace(-1, 1, 54).reshape(6, 9)
    trajectory = plan_trajectory(plan)
    knot_duration = FRAMES_PER_KNOT * FRAME_PERIOD
    for knot in range(6):
        for t in (knot * knot_duration, (knot + 1) * knot_duration - 1e-9):
            np.testing.assert_allclose(
                trajectory.value(t).ravel(), plan_to_joint_targets(plan[knot])
            )


@pytest.mark.parametrize(
    ("plan", "message"),
    [
        (np.zeros((6, 8)), r"shape \(6, 8\)"),
        (np.zeros(54), r"shape \(54,\)"),
        (np.full((6, 9), 1.5), r"outside \[-1, 1\]"),
        (np.where(np.eye(6, 9) > 0, np.nan, 0.0), "not finite"),
        ("plan", "not an array of numbers"),
    ],
)
def test_bad_plans_are_clear_errors(plan, message):
    with pytest.raises(ValueError, match=message):
        validate_plan(plan)


def test_pd_reaches_a_commanded_target_within_the_torque_limit():
    """finger_0's upper joint is commanded 0.3 rad away; the finger touches nothing."""
    variation = Variation(Factors())
    plant, robot = variation.plant, variation.robot
    start = 2.0 * (np.tile([0.0, np.pi / 4, -np.pi / 4], 3) - JOINT_LOW) / (JOINT_HIGH - JOINT_LOW) - 1
    action = start.copy()
    target_upper = 0.3
    action[0] = 2.0 * (target_upper - JOINT_LOW[0]) / (JOINT_HIGH[0] - JOINT_LOW[0]) - 1.0
    variation.begin()
    variation.plan_source.set_plan(np.tile(action, (6, 1)))
    plant_context = plant.GetMyContextFromRoot(variation.context)
    torques = []
    for frame in range(1, 199):
        variation.simulator.AdvanceTo(frame * FRAME_PERIOD)
        torques.append(plant.get_net_actuation_output_port(robot).Eval(plant_context))
    torques = np.array(torques)
    q = plant.GetPositions(plant_context, robot)
    assert q[0] == pytest.approx(target_upper, abs=0.02)
    assert np.abs(torques).max() <= 0.36 + 1e-9
    assert np.abs(torques[:, 0]).max() == pytest.approx(0.36, abs=1e-6)  # it saturated
