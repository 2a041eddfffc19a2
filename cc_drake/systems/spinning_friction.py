"""Spinning (torsional) friction of the cube, which Drake does not model (SPEC §4).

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

_MU_SPIN, _INERTIA = 0, 1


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

    Parameters (per Context, :meth:`SetParameters`): ``mu_spin`` (m) and the
    cube's moment of inertia about any axis through its centre (kg·m²).
    """

    def __init__(self, plant, scene_graph, cube_body, *, mu_spin: float = 0.001,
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
        self.DeclareNumericParameter(BasicVector([mu_spin, inertia]))
        self._contact_results_port = self.DeclareAbstractInputPort(
            "contact_results", AbstractValue.Make(ContactResults())
        )
        self._cube_state_port = self.DeclareVectorInputPort("cube_state", 13)
        self.DeclareVectorOutputPort(
            "generalized_force", self._num_velocities, self._CalcGeneralizedForce
        )

    def SetParameters(self, context, *, mu_spin: float, inertia: float) -> None:
        """Sets ``mu_spin`` (>= 0) and the cube's inertia (> 0) on this system's Context."""
        parameters = context.get_mutable_numeric_parameter(0)
        parameters.SetAtIndex(_MU_SPIN, float(mu_spin))
        parameters.SetAtIndex(_INERTIA, float(inertia))

    def _CalcGeneralizedForce(self, context, output):
        results = self._contact_results_port.Eval(context)
        cube, body_of = self._cube, self._body_of_geometry
        contacts = []  # (unit normal n (3,), force on one of the two bodies (3,))
        for i in range(results.num_hydroelastic_contacts()):
            info = results.hydroelastic_contact_info(i)
            surface = info.contact_surface()
            if body_of[surface.id_M()] == cube or body_of[surface.id_N()] == cube:
                # A cube patch lies in one plane (the table, a wall face): any
                # face's normal is the patch's.
                contacts.append((surface.face_normal(0), info.F_Ac_W().translational()))
        for i in range(results.num_point_pair_contacts()):
            info = results.point_pair_contact_info(i)
            if info.bodyA_index() == cube or info.bodyB_index() == cube:
                contacts.append((info.point_pair().nhat_BA_W, info.contact_force()))
        tau = np.zeros(self._num_velocities)
        if contacts:
            mu_spin, inertia = context.get_numeric_parameter(0).value()
            w_WC = self._cube_state_port.Eval(context)[7:10]
            cap_per_spin = inertia / (self._time_step * len(contacts))
            torque = np.zeros(3)
            for normal, force in contacts:
                spin = float(w_WC @ normal)
                magnitude = min(mu_spin * abs(float(force @ normal)), cap_per_spin * abs(spin))
                torque -= np.copysign(magnitude, spin) * normal
            tau[self._w_slice] = torque
        output.SetFromVector(tau)
