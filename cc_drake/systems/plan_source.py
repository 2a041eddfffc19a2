"""The open-loop plan source: a (6, 9) plan in [-1, 1] -> joint targets (docs/design.md#episode).

A plan has ``HORIZON = 6`` knots of 9 actions (3 fingers x [upper, middle,
lower]). Knot k is held (zero-order hold) for ``FRAMES_PER_KNOT = 33`` frames
of ``FRAME_PERIOD = 4 ms``; each action a maps to a joint target
``q* = low + (a + 1) / 2 * (high - low)``. The source is Drake's own
``TrajectorySource`` over ``PiecewisePolynomial.ZeroOrderHold``; it outputs the
joint targets q* (9) into the scene's ``joint_targets`` input (the torque law).
No Python runs in the loop.
"""

from __future__ import annotations

import numpy as np

from cc_drake.episode import (
    EPISODE_DURATION,
    FRAME_PERIOD,
    FRAMES_PER_KNOT,
    HORIZON,
    START_POSITIONS,
    plan_to_joint_targets,
)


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
        builder: the ``DiagramBuilder`` to add the source to.
        joint_targets: the input port it feeds (a scene's ``joint_targets``).

    The source (``system``, named ``plan_source``) holds the start pose until
    :meth:`set_plan`.
    ``UpdateTrajectory`` copies the trajectory into the source, so changing
    the plan costs ~0.02 ms and no rebuild.
    """

    def __init__(self, builder, joint_targets):
        from pydrake.systems.primitives import TrajectorySource
        from pydrake.trajectories import PiecewisePolynomial

        hold = PiecewisePolynomial.ZeroOrderHold(
            [0.0, EPISODE_DURATION], np.column_stack([START_POSITIONS, START_POSITIONS])
        )
        self.system = builder.AddSystem(TrajectorySource(hold, output_derivative_order=0))
        self.plan: np.ndarray | None = None
        self.system.set_name("plan_source")
        builder.Connect(self.system.get_output_port(), joint_targets)

    def set_plan(self, plan: np.ndarray) -> None:
        """Gives the source a new (validated) (6, 9) plan."""
        self.plan = np.array(plan, dtype=float)
        self.system.UpdateTrajectory(plan_trajectory(self.plan))
