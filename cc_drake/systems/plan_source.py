"""The open-loop plan source: a (6, 9) plan in [-1, 1] -> joint targets (SPEC §5).

A plan has ``HORIZON = 6`` knots of 9 actions (3 fingers x [upper, middle,
lower]). Knot k is held (zero-order hold) for ``FRAMES_PER_KNOT = 33`` frames
of ``FRAME_PERIOD = 4 ms``; each action a maps to a joint target
``q* = low + (a + 1) / 2 * (high - low)``. The source is Drake's own
``TrajectorySource`` over ``PiecewisePolynomial.ZeroOrderHold`` with
``output_derivative_order=1``, so it outputs the desired state ``[q*; 0]``
straight into the plant's built-in joint PD (the desired-state input port).
No Python runs in the loop.
"""

from __future__ import annotations

import numpy as np

FRAME_PERIOD = 0.004
"""One frame, in s (250 Hz)."""
FRAMES_PER_KNOT = 33
HORIZON = 6
"""Knots per plan."""
ACTION_DIM = 9
"""Actions per knot: finger_0 [upper, middle, lower], finger_120 [...], finger_240 [...]."""
NUM_FRAMES = HORIZON * FRAMES_PER_KNOT
"""Frames per episode (198)."""
EPISODE_DURATION = NUM_FRAMES * FRAME_PERIOD
"""Simulated time of an episode, in s (0.792)."""

JOINT_LOW = np.tile([-1.57, -1.2, -3.0], 3)
"""Joint target for action -1, rad, in actuator order."""
JOINT_HIGH = np.tile([1.0, 1.57, 3.0], 3)
"""Joint target for action +1, rad, in actuator order."""
START_POSITIONS = np.tile([0.0, np.pi / 4, -np.pi / 4], 3)
"""The robot's start pose q0, rad, in actuator order."""


def validate_plan(plan, *, name: str = "plan") -> np.ndarray:
    """Returns ``plan`` as a float (6, 9) array, or raises a ValueError saying what is wrong.

    >>> validate_plan(np.zeros((6, 9))).shape
    (6, 9)
    >>> validate_plan(np.zeros((9, 6)))
    Traceback (most recent call last):
    ...
    ValueError: plan: shape (9, 6) is invalid: must be (6, 9) (knots x actions)
    """
    try:
        array = np.asarray(plan, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: {type(plan).__name__} is not an array of numbers") from None
    if array.shape != (HORIZON, ACTION_DIM):
        raise ValueError(
            f"{name}: shape {array.shape} is invalid: must be ({HORIZON}, {ACTION_DIM}) "
            "(knots x actions)"
        )
    if not np.all(np.isfinite(array)):
        knot, action = np.argwhere(~np.isfinite(array))[0]
        raise ValueError(f"{name}: entry [{knot}, {action}] = {array[knot, action]} is not finite")
    if np.any(np.abs(array) > 1.0):
        knot, action = np.argwhere(np.abs(array) > 1.0)[0]
        raise ValueError(
            f"{name}: entry [{knot}, {action}] = {array[knot, action]} is outside [-1, 1]"
        )
    return array


def plan_to_joint_targets(plan: np.ndarray) -> np.ndarray:
    """Maps actions in [-1, 1] to joint targets in rad (SPEC §5).

    Args:
        plan: (..., 9) actions.
    Returns:
        (..., 9) joint targets ``low + (a + 1) / 2 * (high - low)``.

    >>> plan_to_joint_targets(-np.ones(9))[:3]
    array([-1.57, -1.2 , -3.  ])
    """
    return JOINT_LOW + (np.asarray(plan) + 1.0) / 2.0 * (JOINT_HIGH - JOINT_LOW)


def plan_trajectory(plan: np.ndarray):
    """The zero-order-hold trajectory of a plan's joint targets.

    Args:
        plan: a valid (6, 9) plan.
    Returns:
        ``PiecewisePolynomial`` of size 9, knot k on
        ``[k * 33 * 4 ms, (k + 1) * 33 * 4 ms)``, defined up to 0.792 s.
    """
    from pydrake.trajectories import PiecewisePolynomial

    targets = plan_to_joint_targets(plan)  # (6, 9)
    breaks = np.arange(HORIZON + 1) * FRAMES_PER_KNOT * FRAME_PERIOD
    samples = np.vstack([targets, targets[-1:]]).T  # (9, 7): the last knot repeated.
    return PiecewisePolynomial.ZeroOrderHold(breaks, samples)


class PlanSource:
    """The plan source of one diagram: Drake's ``TrajectorySource`` and its current plan.

    Args:
        builder: the ``DiagramBuilder`` holding ``plant``.
        plant: a finalized ``MultibodyPlant`` whose robot joints carry
            ``drake:controller_gains`` (the built-in PD).
        robot_instance: the robot's ``ModelInstanceIndex``.

    The source (``system``, named ``plan_source``) is connected to the robot's
    desired-state input and holds the start pose until :meth:`set_plan`.
    ``UpdateTrajectory`` copies the trajectory into the source, so changing
    the plan costs ~0.02 ms and no rebuild.
    """

    def __init__(self, builder, plant, robot_instance):
        from pydrake.systems.primitives import TrajectorySource
        from pydrake.trajectories import PiecewisePolynomial

        hold = PiecewisePolynomial.ZeroOrderHold(
            [0.0, EPISODE_DURATION], np.column_stack([START_POSITIONS, START_POSITIONS])
        )
        self.system = builder.AddSystem(TrajectorySource(hold, output_derivative_order=1))
        self.plan: np.ndarray | None = None
        self.system.set_name("plan_source")
        builder.Connect(
            self.system.get_output_port(), plant.get_desired_state_input_port(robot_instance)
        )

    def set_plan(self, plan: np.ndarray) -> None:
        """Gives the source a new (validated) (6, 9) plan."""
        self.plan = np.array(plan, dtype=float)
        self.system.UpdateTrajectory(plan_trajectory(self.plan))
