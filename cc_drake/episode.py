"""The episode and the plan, as numbers: one Drake-free home (docs/design.md#episode).

A plan has ``HORIZON = 6`` knots of ``ACTION_DIM = 9`` actions in [-1, 1]
(3 fingers x [upper, middle, lower]); knot k is held for ``FRAMES_PER_KNOT = 33``
frames of ``FRAME_PERIOD = 4 ms``; an action a maps to the joint target
``q* = low + (a + 1) / 2 * (high - low)``. The logged cube state has the layout
of the plant's free-body state, named by the ``CUBE_*`` slices below. The cube starts
at rest, upright, its centre at :func:`start_height`.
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
START_HEIGHT = 0.0325
"""Height (m) of the cube's centre at the start. The original starts every cube where
CausalWorld's default 0.065 m cube rests, whatever its size: a smaller cube drops
onto the table (0.05 m: 7.5 mm, ~40 ms); see :func:`start_height` for larger ones."""


def start_height(size: float) -> float:
    """The cube centre's start height (m): the original's 0.0325 m, or ``size / 2``.

    A cube larger than the default would start inside the table there; Bullet pushes
    it out over ~150 ms, a stiff Drake contact in one step, so it starts resting.

    >>> start_height(0.05), start_height(0.1)
    (0.0325, 0.05)
    """
    return max(START_HEIGHT, size / 2.0)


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
    """Maps actions in [-1, 1] to joint targets in rad (docs/design.md#episode).

    Args:
        plan: (..., 9) actions.
    Returns:
        (..., 9) joint targets ``low + (a + 1) / 2 * (high - low)``.

    >>> plan_to_joint_targets(-np.ones(9))[:3]
    array([-1.57, -1.2 , -3.  ])
    """
    return JOINT_LOW + (np.asarray(plan) + 1.0) / 2.0 * (JOINT_HIGH - JOINT_LOW)



CUBE_STATE_SIZE = 13
"""Entries of a logged cube state: [quaternion wxyz, p_WC (m), w_WC (rad/s), v_WC (m/s)]."""
CUBE_QUATERNION = slice(0, 4)
"""The cube's orientation in a cube state: a unit quaternion (w, x, y, z)."""
CUBE_POSITION = slice(4, 7)
"""The cube's centre p_WC in a cube state, m."""
CUBE_ANGULAR_VELOCITY = slice(7, 10)
"""The cube's angular velocity w_WC in a cube state, rad/s, in W."""
CUBE_VELOCITY = slice(10, 13)
"""The cube's centre velocity v_WC in a cube state, m/s, in W."""
ROBOT_STATE_SIZE = 18
"""Entries of a logged robot state: [q (9, rad); v (9, rad/s)], actuator order."""
