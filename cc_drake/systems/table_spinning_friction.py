"""Spinning friction of the cube on the table, with no Python in the simulation loop.

Bullet resists the cube's spin about each contact normal with a torque of at most
``mu_spin_pair · f_n`` (``mu_spin_pair`` = 0.5 · the cube's coefficient against the
table, :mod:`cc_drake.scene.friction`). On the table the normal is +z and the normal
forces add up to the table's push on the cube; this system takes that as the
vertical component of the cube's net contact force (the plant's generalized contact
forces of the cube: exact for a cube resting or sliding on the table, the weight of a
cube a finger presses down is not counted) and applies

    tau_z = -sign(w_z) · min(mu_spin_pair · max(f_z, 0), I · |w_z| / h)

about z (the second term stops a spin within a step, never reverses it). Spin about
a finger's contact normal is not resisted: the per-contact Python system
(:class:`~cc_drake.systems.spinning_friction.SpinningFriction`) does that, at ~25 us a
step (docs/fidelity.md compares the two).

The coefficient and the inertia are built into the gains. With F = mu_spin_pair ·
relu(f_z) and k = I / h, the law is

    tau_z = relu(F - k · relu(w_z)) - relu(F - k · relu(-w_z)),

a ``SparseMatrixGain`` (``select``, holding the coefficient and k), two ``MatrixGain``
and two ``Saturation(0, inf)`` systems (relu), all C++: measured ~1 ms an episode
against ~11 ms for the same law as a ``SymbolicVectorSystem`` and ~45 ms for the
per-contact Python system. :func:`SetTableSpinningFriction` gives a built system
another cube (``select``'s matrix is replaced: the system changes, for every Context).
"""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import MatrixGain, Multiplexer, Saturation, SparseMatrixGain
from scipy.sparse import csc_matrix

from cc_drake.episode import CUBE_STATE_SIZE

_W_Z = 9
"""The cube's angular velocity about z in a cube state."""
_TAU_Z = CUBE_STATE_SIZE + 2
"""The contact torque about z (at the cube's centre, in W) in the same vector."""
_F_Z = CUBE_STATE_SIZE + 5
"""The vertical contact force in [cube state; generalized contact force (torque, force)]."""


def MakeTableSpinningFriction(plant, cube_body, *, mu_spin: float, inertia: float) -> Diagram:
    """The spinning-friction torque of the table on the cube, as a plain ``Diagram``.

    .. pydrake_system::

        name: TableSpinningFriction
        input_ports:
        - cube_state
        - contact_force
        output_ports:
        - generalized_force

    ``cube_state``: the plant's state of the cube (13). ``contact_force``: the plant's
    generalized contact forces of the cube (6: torque, force in W).
    ``generalized_force``: the plant's applied generalized force (``num_velocities``),
    non-zero at the cube's angular velocity about z only.

    Args:
        plant: the finalized plant; ``cube_body`` its free cube.
        mu_spin: the pair coefficient (m).
        inertia: the cube's moment of inertia about z (kg·m²).

    The diagram is named ``spinning_friction``; its ``select`` gain holds ``mu_spin`` at
    (2, f_z) and ``inertia / h`` at (0, w_z). A function, not a ``Diagram`` subclass:
    drake 1.51.1 never frees a Python subclass built with ``BuildInto`` (nor the diagram
    holding it; docs/rollout.md).
    """
    compare = np.array([[-1.0, 0.0, 1.0], [0.0, -1.0, 1.0]])  # F - relu(±x)
    place = np.zeros((plant.num_velocities(), 2))
    place[cube_body.floating_velocities_start_in_v() + 2] = [1.0, -1.0]
    builder = DiagramBuilder()

    def add(system, name):
        system.set_name(name)
        return builder.AddSystem(system)

    join = add(Multiplexer([CUBE_STATE_SIZE, 6]), "join")
    select = _SelectMatrix(mu_spin=mu_spin, inertia=inertia, time_step=plant.time_step())
    chain = [add(SparseMatrixGain(select), "select"),
             add(Saturation(np.zeros(3), np.full(3, np.inf)), "relu_spin_and_force"),
             add(MatrixGain(compare), "compare"),
             add(Saturation(np.zeros(2), np.full(2, np.inf)), "relu_margin"),
             add(MatrixGain(place), "place")]
    builder.ExportInput(join.get_input_port(0), "cube_state")
    builder.ExportInput(join.get_input_port(1), "contact_force")
    builder.Connect(join.get_output_port(), chain[0].get_input_port())
    for upstream, downstream in zip(chain[:-1], chain[1:], strict=True):
        builder.Connect(upstream.get_output_port(), downstream.get_input_port())
    builder.ExportOutput(chain[-1].get_output_port(), "generalized_force")
    friction = builder.Build()
    friction.set_name("spinning_friction")
    return friction


def SetTableSpinningFriction(friction: Diagram, *, mu_spin: float, inertia: float,
                             time_step: float) -> None:
    """Gives a built :func:`MakeTableSpinningFriction` system another cube: the pair
    coefficient ``mu_spin`` (m) and the moment of inertia (kg·m²), with the plant's
    ``time_step`` (s). The ``select`` gain's matrix is replaced, so the change holds
    for every Context of the system (as the plant's gravity does); the outputs of a
    Context are recomputed once its state or inputs change (a reset does)."""
    friction.GetSubsystemByName("select").set_D(
        _SelectMatrix(mu_spin=mu_spin, inertia=inertia, time_step=time_step))


def _SelectMatrix(*, mu_spin: float, inertia: float, time_step: float) -> csc_matrix:
    """``select``'s (3, 19) matrix: [x; -x; mu · f_z] with x = k·w_z + tau_z (k = I / h),
    the torque that would stop the spin within this step against the other contact
    torques (those of the last step)."""
    k = inertia / time_step
    select = np.zeros((3, CUBE_STATE_SIZE + 6))
    select[0, _W_Z], select[0, _TAU_Z] = k, 1.0
    select[1] = -select[0]
    select[2, _F_Z] = float(mu_spin)
    return csc_matrix(select)
