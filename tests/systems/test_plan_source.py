"""The plan source maps a plan to joint targets, and the built-in PD tracks them."""

import numpy as np
import pytest

from cc_drake.episode import (
    FRAME_PERIOD,
    FRAMES_PER_KNOT,
    JOINT_HIGH,
    JOINT_LOW,
    plan_to_joint_targets,
    validate_plan,
)
from cc_drake.systems.plan_source import plan_trajectory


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
