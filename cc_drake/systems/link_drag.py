"""Bullet's velocity damping of the finger links, which Drake has no model for.

Bullet's ``btMultiBody`` adds to every link, at its centre of mass, the drag

    f = -m v (d + d |v|),      tau = -I w (d + d |w|)

(``m``, ``I``: the link's mass and rotational inertia about its centre of mass; ``v``,
``w``: its absolute velocity and angular velocity), with d = 0.5 for the TriFinger in
CausalWorld (``changeDynamics(linearDamping=0.5, angularDamping=0.5)``, one value for
the whole multibody). This system computes the generalized forces of that drag on the
robot's joints from the robot's state, explicitly (as Bullet applies it: from the
velocity at the start of the step). It holds a private Context of the plant to
evaluate the links' velocities.
"""

from __future__ import annotations

import numpy as np
from pydrake.multibody.math import SpatialForce
from pydrake.multibody.tree import MultibodyForces
from pydrake.systems.framework import LeafSystem

BULLET_LINK_DAMPING = 0.5
"""CausalWorld's linear and angular damping of the robot."""


class LinkDrag(LeafSystem):
    """Generalized drag forces on the robot's joints.

    .. pydrake_system::

        name: LinkDrag
        input_ports:
        - robot_state
        output_ports:
        - generalized_force

    ``robot_state``: [q (n); v (n)] of ``robot_instance``. ``generalized_force``: the
    plant's applied generalized force (size ``plant.num_velocities()``), non-zero in
    the robot's entries only.
    """

    def __init__(self, plant, robot_instance, *, damping: float = BULLET_LINK_DAMPING):
        super().__init__()
        self._plant = plant
        self._robot = robot_instance
        self._damping = float(damping)
        self._plant_context = plant.CreateDefaultContext()
        self._forces = MultibodyForces(plant)
        self._bodies = []
        for index in plant.GetBodyIndices(robot_instance):
            body = plant.get_body(index)
            if body.default_mass() <= 0 or body.is_floating_base_body():
                continue
            inertia = body.default_spatial_inertia()
            p_BoBcm_B = inertia.get_com()
            I_Bcm_B = inertia.Shift(p_BoBcm_B).CalcRotationalInertia().CopyToFullMatrix3()
            self._bodies.append((body, inertia.get_mass(), p_BoBcm_B, I_Bcm_B))
        n = plant.num_positions(robot_instance) + plant.num_velocities(robot_instance)
        self.DeclareVectorInputPort("robot_state", n)
        self.DeclareVectorOutputPort("generalized_force", plant.num_velocities(), self._Calc)

    def _Calc(self, context, output):
        plant, plant_context, d = self._plant, self._plant_context, self._damping
        plant.SetPositionsAndVelocities(plant_context, self._robot,
                                        self.get_input_port().Eval(context))
        forces = self._forces
        forces.SetZero()
        world = plant.world_frame()
        for body, mass, p_BoBcm_B, I_Bcm_B in self._bodies:
            R_WB = plant.EvalBodyPoseInWorld(plant_context, body).rotation().matrix()
            V_WBo = plant.EvalBodySpatialVelocityInWorld(plant_context, body)
            w = V_WBo.rotational()
            p_BoBcm_W = R_WB @ p_BoBcm_B
            v = V_WBo.translational() + np.cross(w, p_BoBcm_W)
            torque = -(R_WB @ (I_Bcm_B @ (R_WB.T @ w))) * d * (1.0 + np.linalg.norm(w))
            force = -mass * v * d * (1.0 + np.linalg.norm(v))
            body.AddInForce(plant_context, p_BoBcm_W, SpatialForce(torque, force), world, forces)
        output.SetFromVector(plant.CalcGeneralizedForces(plant_context, forces))
