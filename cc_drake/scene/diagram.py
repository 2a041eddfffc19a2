"""One variation's scene as a composable Drake piece: :class:`CubeScene`.

A ``CubeScene`` builds a ``Diagram`` (its ``diagram``) holding the ``MultibodyPlant``
and ``SceneGraph`` with the TriFinger, the stage and the cube loaded from SDF
(``package://cc_drake/...``), the original's torque law
(:func:`~cc_drake.systems.torque_law.MakeFingerTorqueLaw`) and
spinning friction (:mod:`cc_drake.systems.table_spinning_friction`, or the per-contact
:class:`~cc_drake.systems.spinning_friction.SpinningFriction`), for
one set of :class:`~cc_drake.Factors`. Add it to any ``DiagramBuilder``
(:func:`add_cube_scene`) and connect it by port name:

.. pydrake_system::

    name: CubeScene
    input_ports:
    - joint_targets
    output_ports:
    - cube_state
    - robot_state
    - joint_torques
    - contact_results
    - query_object

``joint_targets``: q* (9, rad), actuator order. ``cube_state``: (13,) [quaternion
wxyz, p_WC (m), w_WC (rad/s), v_WC (m/s)] (:mod:`cc_drake.episode` names the
slices). ``robot_state``: [q (9, rad); v (9, rad/s)]. ``joint_torques``: the motors'
torques (9, N·m). ``contact_results``: the plant's. ``query_object``: the SceneGraph's,
for a visualizer.

Which factor goes where: the cube's edge is written into its SDF before parsing;
gravity is set on the plant (plant-wide, so one plant per gravity value); the
lateral friction coefficients of every geometry are assigned before any Context
exists (:mod:`cc_drake.scene.friction`); spinning friction is built into the table
model's gains; mass with its inertia, the per-contact model's coefficients and the
start pose are Context values, applied by :meth:`CubeScene.SetFactors`.

The scene is a plain ``Diagram`` made with ``DiagramBuilder.Build`` and a Python object
beside it (the plant, the model instances, ``SetFactors``), not a Python subclass of
``Diagram``: on drake 1.51.1 a subclass built with ``BuildInto`` is never freed, nor is
the diagram it is added to, so building variations in a loop (the estimation's sbi
baseline builds thousands) grew without bound (~4.7 MB a variation, measured; docs/rollout.md).
"""

from __future__ import annotations

import re

import numpy as np
from pydrake.geometry import (
    CollisionFilterDeclaration,
    GeometrySet,
    ProximityProperties,
    Role,
    RoleAssign,
)
from pydrake.math import RigidTransform
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import AddMultibodyPlant, CoulombFriction
from pydrake.multibody.tree import SpatialInertia
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import Adder

from cc_drake.episode import FRAME_PERIOD, START_POSITIONS
from cc_drake.factors import Factors
from cc_drake.models import STAGE_URL, TRIFINGER_URL, configure_parser, model_path
from cc_drake.scene.config import SceneConfig
from cc_drake.scene.friction import drake_coefficients, spinning_pairs
from cc_drake.systems.link_drag import LinkDrag
from cc_drake.systems.spinning_friction import SpinningFriction
from cc_drake.systems.table_spinning_friction import MakeTableSpinningFriction
from cc_drake.systems.torque_hold import TorqueHold
from cc_drake.systems.torque_law import MakeFingerTorqueLaw, TorqueLawGains

START_HEIGHT = 0.0325
"""Height (m) of the cube's centre at the start. The original starts every cube where
CausalWorld's default 0.065 m cube rests, whatever its size: a smaller cube drops
onto the table (0.05 m: 7.5 mm, ~40 ms); see :func:`start_height` for larger ones."""

CUBE_SPHERE_RADIUS = 0.001
"""Radius (m) of the contact spheres of ``SceneConfig(cube_contact="spheres")``."""
CUBE_FACE_PROUD = 0.0002
"""How far (m) a face-centre sphere stands out of the face."""
CUBE_SPHERE_DISSIPATION = 10.0
"""Hunt–Crossley dissipation (s/m) of the cube's spheres (the box's)."""

STAGE_COPY_SUFFIX = "::stage"
"""Name suffix of the finger collision geometries that touch only the stage."""


def resting_sink(weight: float, stiffness: float) -> float:
    """How far (m) the cube's spheres sink into the table at rest under ``weight`` (N):
    the face-centre sphere alone while that is within ``CUBE_FACE_PROUD``, else with the
    four bottom corners (five equal point-contact springs of ``stiffness``, N/m).

    >>> round(resting_sink(0.2, 1000.0), 6), round(resting_sink(2.0, 1000.0), 6)
    (0.0002, 0.00056)
    """
    alone = weight / stiffness
    if alone <= CUBE_FACE_PROUD:
        return alone
    return (weight + 4.0 * stiffness * CUBE_FACE_PROUD) / (5.0 * stiffness)


def start_height(size: float) -> float:
    """The cube centre's start height (m): the original's 0.0325 m, or ``size / 2``.

    A cube larger than the default would start inside the table there; Bullet pushes
    it out over ~150 ms, a stiff Drake contact in one step, so it starts resting.

    >>> start_height(0.05), start_height(0.1)
    (0.0325, 0.05)
    """
    return max(START_HEIGHT, size / 2.0)


def cube_model_text(*, size: float, contact: str = "hydroelastic") -> str:
    """The cube's SDF (``cube.sdf``) with another edge length (m).

    >>> "0.05 0.05 0.05" in cube_model_text(size=0.05)
    True
    """
    text = model_path("cube.sdf").read_text()
    text, boxes = re.subn(r"<size>[^<]*</size>", f"<size>{size!r} {size!r} {size!r}</size>", text)
    if boxes != 2:
        raise RuntimeError(f"cube.sdf: expected 2 box sizes, found {boxes}")
    if contact in ("point", "spheres"):
        text, tags = re.subn(r"\s*<drake:(compliant_hydroelastic/|hydroelastic_modulus>[^<]*"
                             r"</drake:hydroelastic_modulus)>", "", text)
        if tags != 2:
            raise RuntimeError(f"cube.sdf: expected 2 hydroelastic tags, found {tags}")
    return text


class CubeScene:
    """The plant, scene graph, torque law and spinning friction of one variation.

    Args:
        factors: the causal factors of this copy of the scene.
        config: simulation settings (``None``: :class:`SceneConfig` defaults).

    Attributes:
        diagram: the scene's ``Diagram`` (named ``cube_scene``; the ports above): add it
            to a builder with :func:`add_cube_scene` (or ``builder.AddSystem``).
        plant, scene_graph: the plant (named ``plant``) and its SceneGraph.
        robot, stage, cube: their model instances; ``cube_body`` the cube's body.
        spinning_friction: the system, or ``None`` when the config turns it off.
    """

    def __init__(self, factors: Factors, config: SceneConfig | None = None):
        if not isinstance(factors, Factors):
            raise TypeError(f"factors must be a cc_drake.Factors, not {type(factors).__name__}")
        self.factors = factors
        self.config = SceneConfig() if config is None else config
        builder = DiagramBuilder()
        plant, scene_graph = AddMultibodyPlant(self.config.plant, builder)
        plant.set_name("plant")
        scene_graph.set_name("scene_graph")
        parser = Parser(plant)
        configure_parser(parser)
        (self.robot,) = parser.AddModels(url=TRIFINGER_URL)
        (self.stage,) = parser.AddModels(url=STAGE_URL)
        (self.cube,) = parser.AddModelsFromString(cube_model_text(
            size=factors.size, contact=self.config.cube_contact), "sdf")
        self.plant, self.scene_graph = plant, scene_graph
        stage_copies = self._CopyFingerGeometries()
        self._cube_spheres = (self._AddCubeSpheres(factors)
                              if self.config.cube_contact == "spheres" else [])
        plant.mutable_gravity_field().set_gravity_vector([0.0, 0.0, factors.gravity])
        plant.Finalize()
        self.cube_body = plant.GetBodyByName("cube", self.cube)
        self._AssignFriction(stage_copies)

        joint_drag = self.config.link_drag == "joint"
        gains = TorqueLawGains() if joint_drag else TorqueLawGains(link_drag=(0.0, 0.0, 0.0))
        torque_law = builder.AddSystem(MakeFingerTorqueLaw(gains))
        builder.Connect(plant.get_state_output_port(self.robot),
                        torque_law.GetInputPort("robot_state"))
        torque = torque_law.GetOutputPort("torque")
        if self.config.hold_torque and plant.time_step() < FRAME_PERIOD * (1.0 - 1e-9):
            hold = builder.AddSystem(TorqueHold(plant.num_actuated_dofs(self.robot), FRAME_PERIOD,
                                                 plant.time_step()))
            hold.set_name("torque_hold")
            builder.Connect(torque, hold.GetInputPort("torque"))
            torque = hold.GetOutputPort("held_torque")
        builder.Connect(torque, plant.get_actuation_input_port(self.robot))
        builder.ExportInput(torque_law.GetInputPort("joint_targets"), "joint_targets")
        generalized_forces = self._AddForceSystems(builder)
        self._ConnectGeneralizedForces(builder, generalized_forces)
        builder.ExportOutput(plant.get_state_output_port(self.cube), "cube_state")
        builder.ExportOutput(plant.get_state_output_port(self.robot), "robot_state")
        builder.ExportOutput(torque, "joint_torques")
        builder.ExportOutput(plant.get_contact_results_output_port(), "contact_results")
        builder.ExportOutput(scene_graph.get_query_output_port(), "query_object")
        self.diagram = builder.Build()
        self.diagram.set_name("cube_scene")

    def GetInputPort(self, name: str):
        """The diagram's input port ``name`` (``joint_targets``)."""
        return self.diagram.GetInputPort(name)

    def GetOutputPort(self, name: str):
        """The diagram's output port ``name`` (``cube_state``, ``robot_state``, ...)."""
        return self.diagram.GetOutputPort(name)

    def GetMyContextFromRoot(self, root_context):
        """The scene diagram's Context inside ``root_context``."""
        return self.diagram.GetMyContextFromRoot(root_context)

    def _AddForceSystems(self, builder) -> list:
        """Adds spinning friction and the exact link drag (as configured); returns their
        generalized-force output ports."""
        plant, config = self.plant, self.config
        self.spinning_friction, ports = None, []
        if config.spinning_friction:
            if config.spinning_model == "table":
                spin = MakeTableSpinningFriction(
                    plant, self.cube_body, mu_spin=self._SpinningPairs()["cube_stage"],
                    inertia=self.factors.mass * self.factors.size**2 / 6.0)
                contacts = (plant.get_generalized_contact_forces_output_port(self.cube),
                            "contact_force")
            else:
                spin = SpinningFriction(plant, self.scene_graph, self.cube_body, self.robot)
                contacts = (plant.get_contact_results_output_port(), "contact_results")
            self.spinning_friction = builder.AddSystem(spin)
            spin.set_name("spinning_friction")
            builder.Connect(plant.get_state_output_port(self.cube), spin.GetInputPort("cube_state"))
            builder.Connect(contacts[0], spin.GetInputPort(contacts[1]))
            ports.append(spin.GetOutputPort("generalized_force"))
        if config.link_drag == "exact":
            link_drag = builder.AddSystem(LinkDrag(plant, self.robot))
            link_drag.set_name("link_drag")
            builder.Connect(plant.get_state_output_port(self.robot),
                            link_drag.GetInputPort("robot_state"))
            ports.append(link_drag.GetOutputPort("generalized_force"))
        return ports

    def _ConnectGeneralizedForces(self, builder, ports: list) -> None:
        """Feeds the sum of ``ports`` to the plant's applied generalized force."""
        target = self.plant.get_applied_generalized_force_input_port()
        if len(ports) == 1:
            builder.Connect(ports[0], target)
        elif len(ports) > 1:
            adder = builder.AddSystem(Adder(len(ports), self.plant.num_velocities()))
            adder.set_name("generalized_forces")
            for index, port in enumerate(ports):
                builder.Connect(port, adder.get_input_port(index))
            builder.Connect(adder.get_output_port(), target)

    def _ProximityIds(self, instance) -> list:
        inspector = self.scene_graph.model_inspector()
        ids = []
        for body_index in self.plant.GetBodyIndices(instance):
            frame_id = self.plant.GetBodyFrameIdOrThrow(body_index)
            ids += list(inspector.GetGeometries(frame_id, Role.kProximity))
        return ids

    def _CopyFingerGeometries(self) -> list:
        """Registers a stage-only copy of every finger collision geometry (before Finalize)."""
        inspector = self.scene_graph.model_inspector()
        copies = []
        if self.config.finger_stage == "none":
            return copies
        for geometry_id in self._ProximityIds(self.robot):
            if self.config.finger_stage == "lower" and "_lower_" not in inspector.GetName(geometry_id):
                continue
            body = self.plant.GetBodyFromFrameId(inspector.GetFrameId(geometry_id))
            copies.append(self.plant.RegisterCollisionGeometry(
                body, inspector.GetPoseInFrame(geometry_id), inspector.GetShape(geometry_id),
                inspector.GetName(geometry_id).split("::")[-1] + STAGE_COPY_SUFFIX,
                ProximityProperties(inspector.GetProximityProperties(geometry_id))))
        return copies

    def _AddCubeSpheres(self, factors: Factors) -> list:
        """The cube's contact with the stage as point contacts of small spheres (before
        Finalize): one at each corner and one at each face centre, the face spheres
        standing ``CUBE_FACE_PROUD`` out of the face (a cube lying flat rests on its face
        centre first, as Bullet's rests on one central point, then on its corners too).
        Every sphere stands a further :func:`resting_sink` out, so that the cube at rest
        sits at the same height whatever its weight, as the original's does (Bullet's
        resting depth is 10.9 um for every mass and gravity of the shared recording): a
        soft contact must not tell a resting light cube from a heavy one."""
        from pydrake.geometry import Sphere

        size = factors.size
        sink = resting_sink(max(-factors.mass * factors.gravity, 0.0),
                            float(self.config.cube_stiffness))

        properties = ProximityProperties()
        properties.AddProperty("material", "point_contact_stiffness",
                              float(self.config.cube_stiffness))
        properties.AddProperty("material", "hunt_crossley_dissipation", CUBE_SPHERE_DISSIPATION)
        properties.AddProperty("material", "coulomb_friction", CoulombFriction(1.0, 1.0))
        r, half = CUBE_SPHERE_RADIUS, size / 2.0
        centres = [np.array([x, y, z]) * (half - r + sink)
                   for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]
        for axis in range(3):
            for sign in (-1.0, 1.0):
                centre = np.zeros(3)
                centre[axis] = sign * (half - r + CUBE_FACE_PROUD + sink)
                centres.append(centre)
        return [self.plant.RegisterCollisionGeometry(
            self.plant.GetBodyByName("cube", self.cube), RigidTransform(centre), Sphere(r),
            f"cube_sphere_{index}", ProximityProperties(properties))
            for index, centre in enumerate(centres)]

    def _AssignFriction(self, stage_copies: list) -> None:
        """Every geometry's Coulomb coefficient and the filters that make each pair exact."""
        mu = drake_coefficients(self.factors.lateral_friction)
        finger_ids = [g for g in self._ProximityIds(self.robot) if g not in set(stage_copies)]
        spheres = set(self._cube_spheres)
        cube_spheres = [g for g in self._ProximityIds(self.cube) if g in spheres]
        cube_ids = [g for g in self._ProximityIds(self.cube) if g not in spheres]
        stage_ids = self._ProximityIds(self.stage)
        for ids, value in ((cube_ids + cube_spheres, mu.cube), (stage_ids, mu.stage),
                           (finger_ids, mu.finger_cube), (stage_copies, mu.finger_stage)):
            for geometry_id in ids:
                self._SetFriction(geometry_id, value)
        filters = (CollisionFilterDeclaration()
                   .ExcludeBetween(GeometrySet(finger_ids), GeometrySet(stage_ids + stage_copies))
                   .ExcludeWithin(GeometrySet(finger_ids))
                   .ExcludeBetween(GeometrySet(stage_copies), GeometrySet(cube_ids + cube_spheres)))
        if cube_spheres:
            filters.ExcludeBetween(GeometrySet(cube_ids), GeometrySet(stage_ids))
            filters.ExcludeBetween(GeometrySet(cube_spheres), GeometrySet(finger_ids))
            filters.ExcludeWithin(GeometrySet(cube_ids + cube_spheres))
        self.scene_graph.collision_filter_manager().Apply(filters)

    def _SetFriction(self, geometry_id, mu: float) -> None:
        inspector = self.scene_graph.model_inspector()
        properties = ProximityProperties(inspector.GetProximityProperties(geometry_id))
        properties.UpdateProperty("material", "coulomb_friction", CoulombFriction(mu, mu))
        self.scene_graph.AssignRole(self.plant.get_source_id(), geometry_id, properties,
                                    RoleAssign.kReplace)

    def _SpinningPairs(self) -> dict[str, float]:
        return spinning_pairs(lateral_friction=self.factors.lateral_friction,
                              spinning_friction=self.factors.spinning_friction)

    def SetFactors(self, root_context) -> None:
        """Writes mass and inertia, spinning friction and the start pose into a Context.

        Args:
            root_context: the Context of the diagram holding this scene (or its own).
        """
        f = self.factors
        plant_context = self.plant.GetMyMutableContextFromRoot(root_context)
        self.cube_body.SetSpatialInertiaInBodyFrame(
            plant_context, SpatialInertia.SolidBoxWithMass(f.mass, f.size, f.size, f.size))
        if isinstance(self.spinning_friction, SpinningFriction):
            pairs = self._SpinningPairs()
            self.spinning_friction.SetParameters(
                self.spinning_friction.GetMyMutableContextFromRoot(root_context),
                mu_stage=pairs["cube_stage"], mu_finger=pairs["cube_finger"],
                inertia=f.mass * f.size**2 / 6.0)
        self.plant.SetPositions(plant_context, self.robot, START_POSITIONS)
        self.plant.SetFreeBodyPose(
            plant_context, self.cube_body, RigidTransform([0.0, 0.0, self.StartHeight()]))

    def StartHeight(self) -> float:
        """The cube centre's start height (m): :func:`start_height`, raised by the face
        spheres' ``CUBE_FACE_PROUD`` when the cube rests on them (its resting height)."""
        proud = CUBE_FACE_PROUD if self.config.cube_contact == "spheres" else 0.0
        return start_height(self.factors.size) + proud


def add_cube_scene(builder, factors: Factors, config: SceneConfig | None = None, *,
                   name: str = "cube_scene") -> CubeScene:
    """Adds one variation's :class:`CubeScene` (its ``diagram``) to ``builder``; returns it.

    Connect by name, e.g. ``builder.Connect(source.get_output_port(),
    scene.GetInputPort("joint_targets"))``; after building, call
    ``scene.SetFactors(root_context)`` on every new Context.
    """
    scene = CubeScene(factors, config)
    builder.AddSystem(scene.diagram)
    scene.diagram.set_name(name)
    return scene

