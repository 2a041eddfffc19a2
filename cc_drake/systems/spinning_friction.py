"""Spinning (torsional) friction of the cube, which Drake does not model (SPEC §4).

Bullet's ``spinningFriction`` resists the relative spin of two bodies about
their contact normal. Here, at every contact on the cube (hydroelastic
surfaces and point pairs alike), a torque about the contact normal ``n``
opposes the relative spin ``s = (w_cube - w_other) . n``, with magnitude
``min(mu_spin * f_n, I_n * |s| / (h * k))``: ``f_n`` is that contact's normal
force, ``I_n`` the cube's moment of inertia about ``n`` (a cube's is the same
about every axis), ``h`` the time step and ``k`` the number of contacts. The
second term keeps the explicit torque from reversing the spin within one
step. The reaction goes to the other body unless it is the world.

The contact results are those of the previous step (the plant's output ports
are sampled), so the torque lags by one step; no algebraic loop arises.
It cannot hold perfect stiction: under a steady external torque below
``mu_spin * f_n`` the cube still creeps.
"""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.multibody.math import SpatialForce
from pydrake.multibody.plant import ContactResults, ExternallyAppliedSpatialForce
from pydrake.systems.framework import BasicVector, LeafSystem

_MU_SPIN, _INERTIA = 0, 1
_NO_TORQUE_BELOW = 1e-12  # |s| in rad/s under which no torque is applied


class SpinningFriction(LeafSystem):
    """Applies spinning friction on one body (the cube) at each of its contacts.

    .. pydrake_system::

        name: SpinningFriction
        input_ports:
        - contact_results
        - body_spatial_velocities
        - cube_state
        output_ports:
        - spatial_forces

    Connect ``contact_results`` to the plant's contact-results output,
    ``body_spatial_velocities`` to its body-spatial-velocities output,
    ``cube_state`` to the cube model's state output ([q (7); v (6)], v's first
    three entries the angular velocity in W), and ``spatial_forces`` to the
    plant's applied-spatial-force input.

    Parameters (per Context, :meth:`SetParameters`): ``mu_spin`` (m) and the
    cube's moment of inertia about any axis through its centre (kg·m²).
    """

    def __init__(self, plant, scene_graph, cube_body_index, *, mu_spin: float = 0.001,
                 inertia: float = 2.34375e-4):
        super().__init__()
        self._cube = cube_body_index
        self._world = plant.world_body().index()
        self._time_step = plant.time_step()
        # Geometry id -> body index, for every geometry with a proximity role.
        inspector = scene_graph.model_inspector()
        self._body_of_geometry = {
            geometry_id: plant.GetBodyFromFrameId(inspector.GetFrameId(geometry_id)).index()
            for geometry_id in inspector.GetAllGeometryIds()
        }
        self.DeclareNumericParameter(BasicVector([mu_spin, inertia]))
        self.DeclareAbstractInputPort("contact_results", AbstractValue.Make(ContactResults()))
        self.DeclareAbstractInputPort(
            "body_spatial_velocities",
            plant.get_body_spatial_velocities_output_port().Allocate(),
        )
        self.DeclareVectorInputPort("cube_state", 13)
        self.DeclareAbstractOutputPort(
            "spatial_forces",
            lambda: AbstractValue.Make([ExternallyAppliedSpatialForce()]),
            self._CalcSpatialForces,
        )

    def SetParameters(self, context, *, mu_spin: float, inertia: float) -> None:
        """Sets ``mu_spin`` (>= 0) and the cube's inertia (> 0) on this system's Context."""
        parameters = context.get_mutable_numeric_parameter(0)
        parameters.SetAtIndex(_MU_SPIN, float(mu_spin))
        parameters.SetAtIndex(_INERTIA, float(inertia))

    def _Contacts(self, results):
        """Yields (other body index, unit normal n (3,), normal force f_n) per cube contact."""
        cube = self._cube
        for i in range(results.num_hydroelastic_contacts()):
            info = results.hydroelastic_contact_info(i)
            surface = info.contact_surface()
            body_m = self._body_of_geometry[surface.id_M()]
            body_n = self._body_of_geometry[surface.id_N()]
            if cube not in (body_m, body_n):
                continue
            normal = surface.face_normal(0)
            f_n = abs(float(np.dot(info.F_Ac_W().translational(), normal)))
            yield (body_n if body_m == cube else body_m), normal, f_n
        for i in range(results.num_point_pair_contacts()):
            info = results.point_pair_contact_info(i)
            body_a, body_b = info.bodyA_index(), info.bodyB_index()
            if cube not in (body_a, body_b):
                continue
            normal = info.point_pair().nhat_BA_W
            f_n = abs(float(np.dot(info.contact_force(), normal)))
            yield (body_b if body_a == cube else body_a), normal, f_n

    def _CalcSpatialForces(self, context, output):
        results = self.get_input_port(0).Eval(context)
        contacts = [c for c in self._Contacts(results) if c[2] > 0.0]
        forces = []
        if contacts:
            mu_spin, inertia = context.get_numeric_parameter(0).value()
            w_cube = self.get_input_port(2).Eval(context)[7:10]
            velocities = None
            cap_scale = inertia / (self._time_step * len(contacts))
            for other, normal, f_n in contacts:
                w_other = np.zeros(3)
                if other != self._world:
                    if velocities is None:
                        velocities = self.get_input_port(1).Eval(context)
                    w_other = velocities[int(other)].rotational()
                spin = float(np.dot(w_cube - w_other, normal))
                if abs(spin) < _NO_TORQUE_BELOW:
                    continue
                magnitude = min(mu_spin * f_n, cap_scale * abs(spin))
                torque = -np.sign(spin) * magnitude * normal
                forces.append(_Torque(self._cube, torque))
                if other != self._world:
                    forces.append(_Torque(other, -torque))
        output.set_value(forces)


def _Torque(body_index, torque_W) -> ExternallyAppliedSpatialForce:
    force = ExternallyAppliedSpatialForce()
    force.body_index = body_index
    force.p_BoBq_B = np.zeros(3)
    force.F_Bq_W = SpatialForce(tau=torque_W, f=np.zeros(3))
    return force
