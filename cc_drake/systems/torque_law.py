"""The original's joint torque law, from Drake's own C++ primitives (docs/design.md#scene).

CausalWorld computes, at every 4 ms step, from the joint state at the start of it::

    tau = clip(clip(Kp (q* - q) - Kd v, +-tau_max) - Kd_safety v, +-tau_max)

with Kp = 10 N·m/rad, Kd = [0.1, 0.3, 0.001], Kd_safety = [0.08, 0.08, 0.04]
N·m·s/rad (upper, middle, lower) and tau_max = 0.36 N·m. The safety damping acts
after the first clip, so it still brakes a saturated motor (it caps the joint speed
near 0.36 / 0.08 = 4.5 rad/s); and the second clip lets a motor that brakes against
the motion give no more than tau_max either. Drake's built-in PD clamps once, after
the damping: folding the safety damping into its gains loses the first property,
moving it to the joint's ``damping`` loses the second (measured in docs/fidelity.md).

The law is explicit, as the original's is: the plant's actuation input is the torque
of the state at the start of the step. That is stable here (the stiffest joint, the
lower one, has k·h²/I ≈ 0.3 and d·h/I ≈ 0.3 at h = 4 ms, both well below 2).

The diagram is made of ``MatrixGain``, ``Adder`` and ``Saturation`` systems: no Python
runs in the simulation loop. It is a plain ``Diagram`` made by a function, not a Python
subclass of ``Diagram``: on drake 1.51.1 a subclass built with ``BuildInto`` is never
freed, and keeps the whole diagram it is added to alive (~2 MB a variation, measured;
docs/rollout.md).
"""

from __future__ import annotations

import dataclasses

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import Adder, MatrixGain, Saturation

NUM_JOINTS = 9


@dataclasses.dataclass(frozen=True)
class TorqueLawGains:
    """Gains per joint type (upper, middle, lower), repeated for the three fingers."""

    kp: float = 10.0
    kd: tuple[float, float, float] = (0.1, 0.3, 0.001)
    kd_safety: tuple[float, float, float] = (0.08, 0.08, 0.04)
    max_torque: float = 0.36
    link_drag: tuple[float, float, float] = (0.0048, 0.0039, 0.0007)
    """Bullet's link damping as a joint damping (N·m·s/rad), added after the clips."""


def MakeFingerTorqueLaw(gains: TorqueLawGains | None = None) -> Diagram:
    """The joint torques of the nine TriFinger motors from their targets and state.

    .. pydrake_system::

        name: FingerTorqueLaw
        input_ports:
        - joint_targets
        - robot_state
        output_ports:
        - torque

    ``joint_targets``: q* (9, rad), actuator order. ``robot_state``: [q (9); v (9)].
    ``torque``: (9,) N·m, within ±``max_torque`` plus the link drag; connect it to the
    robot's actuation input. The diagram is named ``torque_law``.
    """
    gains = TorqueLawGains() if gains is None else gains
    kp = np.full(NUM_JOINTS, gains.kp)
    kd = np.tile(gains.kd, 3)
    kd_safety = np.tile(gains.kd_safety, 3)
    zeros = np.zeros((NUM_JOINTS, NUM_JOINTS))
    limit = np.full(NUM_JOINTS, gains.max_torque)
    builder = DiagramBuilder()

    def add(system, name):
        system.set_name(name)
        return builder.AddSystem(system)

    target_gain = add(MatrixGain(np.diag(kp)), "kp_target")
    state_gain = add(MatrixGain(np.hstack([-np.diag(kp), -np.diag(kd)])), "pd_state")
    pd = add(Adder(2, NUM_JOINTS), "pd")
    motor_clip = add(Saturation(-limit, limit), "motor_clip")
    safety_gain = add(MatrixGain(np.hstack([zeros, -np.diag(kd_safety)])), "safety_damping")
    braked = add(Adder(2, NUM_JOINTS), "braked")
    output_clip = add(Saturation(-limit, limit), "output_clip")

    builder.ExportInput(target_gain.get_input_port(), "joint_targets")
    builder.ConnectInput(builder.ExportInput(state_gain.get_input_port(), "robot_state"),
                         safety_gain.get_input_port())
    builder.Connect(target_gain.get_output_port(), pd.get_input_port(0))
    builder.Connect(state_gain.get_output_port(), pd.get_input_port(1))
    builder.Connect(pd.get_output_port(), motor_clip.get_input_port())
    builder.Connect(motor_clip.get_output_port(), braked.get_input_port(0))
    builder.Connect(safety_gain.get_output_port(), braked.get_input_port(1))
    builder.Connect(braked.get_output_port(), output_clip.get_input_port())
    drag_gain = add(MatrixGain(np.hstack([zeros, -np.diag(np.tile(gains.link_drag, 3))])),
                    "link_drag")
    dragged = add(Adder(2, NUM_JOINTS), "dragged")
    builder.ConnectInput("robot_state", drag_gain.get_input_port())
    builder.Connect(output_clip.get_output_port(), dragged.get_input_port(0))
    builder.Connect(drag_gain.get_output_port(), dragged.get_input_port(1))
    builder.ExportOutput(dragged.get_output_port(), "torque")
    law = builder.Build()
    law.set_name("torque_law")
    return law
