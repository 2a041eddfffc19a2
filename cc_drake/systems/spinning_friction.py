"""Spinning (torsional) friction of the cube, which Drake does not model (docs/design.md#factors).

Bullet's ``spinningFriction`` resists the relative spin of two bodies about
their contact normal. Here, at every contact on the cube (hydroelastic
patches and point pairs alike), a torque about the contact normal ``n``
opposes the cube's spin ``s = w_WC . n``, with magnitude
``min(mu_spin * f_n, I * |s| / (h * k))``: ``f_n`` is that contact's normal
force, ``I`` the cube's moment of inertia (a cube's is the same about every
axis through its centre), ``h`` the time step and ``k`` the number of
contacts. The second term keeps the explicit torque from reversing the spin
within one step: it can stop a spin, never flip it.

Choices, for speed (this system runs at every step, and a Python system in
the loop costs the GIL and ~25 us per call):

- the torque goes to the cube as a generalized force (the plant's
  applied-generalized-force input: for a free body, [torque; force] in W),
  not as a list of ``ExternallyAppliedSpatialForce`` (measured: the list
  alone cost +40 us per step);
- the other body's own spin is taken as zero. That is exact for the table
  and the wall, which dominate the normal forces; for a fingertip, whose
  normal force is small, the finger's spin about the normal is neglected
  and the reaction torque on the finger is not applied.

The contact results are those of the previous step (the plant's output ports
are sampled), so the torque lags by one step; no algebraic loop arises. It
cannot hold perfect stiction: under a steady external torque below
``mu_spin * f_n`` the cube still creeps.
"""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.multibody.plant import ContactResults
from pydrake.systems.framework import BasicVector, LeafSystem

_MU_STAGE, _MU_FINGER, _INERTIA = 0, 1, 2


class SpinningFriction(LeafSystem):
    """Applies spinning friction to the cube at each of its contacts.

    .. pydrake_system::

        name: SpinningFriction
        input_ports:
        - contact_results
        - cube_state
        output_ports:
        - generalized_force

    Connect ``contact_results`` to the plant's contact-results output,
    ``cube_state`` to the cube model's state output ([q (7); v (6)], v's first
    three entries the angular velocity w_WC in W), and ``generalized_force``
    (size ``plant.num_velocities()``) to the plant's applied-generalized-force
    input.

    Parameters (per Context, :meth:`SetParameters`): the pair coefficients (m) of
    the cube against the stage (``mu_stage``: every body not of ``robot_instance``)
    and against the fingers (``mu_finger``), and the cube's moment of inertia about
    any axis through its centre (kg·m²).
    """

    def __init__(self, plant, scene_graph, cube_body, robot_instance, *,
                 mu_stage: float = 0.0005, mu_finger: float = 0.1001,
                 inertia: float = 2.34375e-4):
        super().__init__()
        self._cube = cube_body.index()
        self._time_step = plant.time_step()
        if not cube_body.is_floating_base_body():
            raise ValueError("SpinningFriction: the cube must be a free (floating) body")
        # The cube's angular velocity's entries in the plant's generalized velocities.
        start = cube_body.floating_velocities_start_in_v()
        self._w_slice = slice(start, start + 3)
        self._num_velocities = plant.num_velocities()
        # Geometry id -> body index, for every geometry of the plant.
        inspector = scene_graph.model_inspector()
        self._body_of_geometry = {
            geometry_id: plant.GetBodyFromFrameId(inspector.GetFrameId(geometry_id)).index()
            for geometry_id in inspector.GetAllGeometryIds()
        }
        self._finger_bodies = frozenset(plant.GetBodyIndices(robot_instance))
        self.DeclareNumericParameter(BasicVector([mu_stage, mu_finger, inertia]))
        self._contact_results_port = self.DeclareAbstractInputPort(
            "contact_results", AbstractValue.Make(ContactResults())
        )
        self._cube_state_port = self.DeclareVectorInputPort("cube_state", 13)
        self.DeclareVectorOutputPort(
            "generalized_force", self._num_velocities, self._CalcGeneralizedForce
        )

    def SetParameters(self, context, *, mu_stage: float, mu_finger: float,
                      inertia: float) -> None:
        """Sets the pair coefficients (>= 0, m) and the cube's inertia (> 0) on a Context."""
        parameters = context.get_mutable_numeric_parameter(0)
        parameters.SetAtIndex(_MU_STAGE, float(mu_stage))
        parameters.SetAtIndex(_MU_FINGER, float(mu_finger))
        parameters.SetAtIndex(_INERTIA, float(inertia))

    def _CalcGeneralizedForce(self, context, output):
        results = self._contact_results_port.Eval(context)
        cube, body_of, fingers = self._cube, self._body_of_geometry, self._finger_bodies
        # (unit normal n (3,), force on one of the two bodies (3,), partner is a finger)
        contacts = []
        for i in range(results.num_hydroelastic_contacts()):
            info = results.hydroelastic_contact_info(i)
            surface = info.contact_surface()
            body_m, body_n = body_of[surface.id_M()], body_of[surface.id_N()]
            if cube in (body_m, body_n):
                # A cube patch lies in one plane (the table, a wall face): any
                # face's normal is the patch's.
                other = body_n if body_m == cube else body_m
                contacts.append((surface.face_normal(0), info.F_Ac_W().translational(),
                                 other in fingers))
        for i in range(results.num_point_pair_contacts()):
            info = results.point_pair_contact_info(i)
            body_a, body_b = info.bodyA_index(), info.bodyB_index()
            if cube in (body_a, body_b):
                other = body_b if body_a == cube else body_a
                contacts.append((info.point_pair().nhat_BA_W, info.contact_force(),
                                 other in fingers))
        tau = np.zeros(self._num_velocities)
        if contacts:
            mu_stage, mu_finger, inertia = context.get_numeric_parameter(0).value()
            w_WC = self._cube_state_port.Eval(context)[7:10]
            cap_per_spin = inertia / (self._time_step * len(contacts))
            torque = np.zeros(3)
            for normal, force, with_finger in contacts:
                spin = float(w_WC @ normal)
                mu_spin = mu_finger if with_finger else mu_stage
                magnitude = min(mu_spin * abs(float(force @ normal)), cap_per_spin * abs(spin))
                torque -= np.copysign(magnitude, spin) * normal
            tau[self._w_slice] = torque
        output.SetFromVector(tau)
