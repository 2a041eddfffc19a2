"""One variation's scene, added straight into a user's ``DiagramBuilder``: :class:`CubeScene`.

:func:`add_cube_scene` adds to a ``DiagramBuilder`` the ``MultibodyPlant`` (named
``plant``) and ``SceneGraph`` (``scene_graph``) with the TriFinger, the stage and the
cube loaded from SDF (``package://cc_drake/...``), the original's torque law
(:func:`~cc_drake.systems.torque_law.MakeFingerTorqueLaw`, ``torque_law``) and spinning
friction (:mod:`cc_drake.systems.table_spinning_friction`, or the per-contact
:class:`~cc_drake.systems.spinning_friction.SpinningFriction`; ``spinning_friction``),
for one set of :class:`~cc_drake.Factors`. The systems sit in the user's builder
itself, as ``RobotDiagramBuilder`` and manipulation's ``MakeHardwareStation`` put
theirs, so Drake's own tools find them: ``AddDefaultVisualization(builder, meshcat)``,
``MeshcatVisualizer``, ``ContactVisualizer``. The returned :class:`CubeScene` names the
ports to connect:

======================  =====================================================  =========
port                    what                                                   system
======================  =====================================================  =========
``joint_targets`` (in)  q* (9, rad), actuator order                            torque_law
``cube_state``          (13,) [quaternion wxyz, p_WC (m), w_WC (rad/s),        plant
                        v_WC (m/s)] (:mod:`cc_drake.episode` names the slices)
``robot_state``         [q (9, rad); v (9, rad/s)]                             plant
``joint_torques``       the motors' torques (9, N·m), as the plant gets them   torque_hold
                        (``torque_law`` at a 4 ms step: no hold needed)
``contact_results``     the plant's contact results                            plant
``query_object``        the SceneGraph's query object, for a visualizer        scene_graph
======================  =====================================================  =========

The default Context of the built diagram *is* the variation; nothing is to be called
on a new Context. The cube's edge, mass and solid-box inertia are written into its
SDF before parsing; gravity is set on the plant (plant-wide, so one plant per gravity
value); the lateral friction coefficients of every geometry are assigned before any
Context exists (:mod:`cc_drake.scene.friction`); spinning friction is built into the
table model's gains, or is the per-contact system's default parameters; the start
pose is the plant's default positions and the cube's default floating-base pose.
``diagram.SetDefaultContext(context)`` puts a used Context back to the variation.
:meth:`CubeScene.SetFactors` makes a built scene another cube's (the Context's mass,
size, friction and start pose; the plant's gravity and the spinning gains), with the
episodes of a scene built for it.

``prefinalize`` adds one's own models before the plant is finalized: it is called
with the scene's ``Parser`` (``parser.plant()``, ``parser.scene_graph()``,
``parser.builder()``; ``package://cc_drake`` registered) after the scene's models are
loaded. The fingers' collision geometries come twice (a copy that touches only the
cube and one that touches only the stage, :mod:`cc_drake.scene.friction`); a model
added this way meets a link's stage copy where ``SceneConfig.finger_stage`` made one
and its cube copy otherwise, so each finger link touches it once.

:class:`CubeScene` is a Python object beside the systems, not a ``Diagram`` subclass:
on drake 1.51.1 a subclass built with ``BuildInto`` is never freed, nor is the diagram
it is added to, so building variations in a loop (the estimation's sbi baseline builds
thousands) grew without bound (~4.7 MB a variation, measured; docs/rollout.md).
"""

from __future__ import annotations

import re
from collections.abc import Callable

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

from cc_drake.episode import FRAME_PERIOD, START_POSITIONS, start_height
from cc_drake.factors import Factors
from cc_drake.models import STAGE_URL, TRIFINGER_URL, configure_parser, model_path
from cc_drake.scene.config import SceneConfig
from cc_drake.scene.friction import drake_coefficients, spinning_pairs
from cc_drake.systems.link_drag import LinkDrag
from cc_drake.systems.spinning_friction import SpinningFriction
from cc_drake.systems.table_spinning_friction import (
    MakeTableSpinningFriction,
    SetTableSpinningFriction,
)
from cc_drake.systems.torque_hold import TorqueHold
from cc_drake.systems.torque_law import MakeFingerTorqueLaw, TorqueLawGains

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


def cube_model_text(*, size: float, mass: float | None = None,
                    contact: str = "hydroelastic") -> str:
    """The cube's SDF (``cube.sdf``) with another edge length (m) and mass (kg).

    With ``mass``, the mass and the solid-box inertia m·a²/6 (kg·m², every axis; Drake's
    ``SpatialInertia.SolidBoxWithMass``) are written too, so the plant's default inertia
    is the variation's.

    >>> text = cube_model_text(size=0.05, mass=0.1)
    >>> "0.05 0.05 0.05" in text, "<mass>0.1</mass>" in text, "<izz>4.1666" in text
    (True, True, True)
    """
    text = model_path("cube.sdf").read_text()
    text, boxes = re.subn(r"<size>[^<]*</size>", f"<size>{size!r} {size!r} {size!r}</size>", text)
    if boxes != 2:
        raise RuntimeError(f"cube.sdf: expected 2 box sizes, found {boxes}")
    if mass is not None:
        text, masses = re.subn(r"<mass>[^<]*</mass>", f"<mass>{mass!r}</mass>", text)
        moment = _BoxMoment(mass, size)
        text, moments = re.subn(r"<(i[xyz]{2})>[^<]*</i[xyz]{2}>",
                                lambda m: f"<{m[1]}>{moment if m[1][1] == m[1][2] else 0.0!r}"
                                          f"</{m[1]}>", text)
        if (masses, moments) != (1, 6):
            raise RuntimeError(f"cube.sdf: expected 1 mass and 6 inertia entries, found "
                               f"{masses} and {moments}")
    if contact in ("point", "spheres"):
        text, tags = re.subn(r"\s*<drake:(compliant_hydroelastic/|hydroelastic_modulus>[^<]*"
                             r"</drake:hydroelastic_modulus)>", "", text)
        if tags != 2:
            raise RuntimeError(f"cube.sdf: expected 2 hydroelastic tags, found {tags}")
    return text


def _BoxMoment(mass: float, size: float) -> float:
    """A solid cube's moment of inertia m·a²/6 (kg·m²) as Drake's
    ``SpatialInertia.SolidBoxWithMass`` computes it."""
    box = SpatialInertia.SolidBoxWithMass(mass, size, size, size)
    return float(box.CalcRotationalInertia().get_moments()[0])


class CubeScene:
    """The plant, scene graph, torque law and spinning friction of one variation, in a
    user's builder (made by :func:`add_cube_scene`).

    Attributes:
        plant, scene_graph: the plant and its SceneGraph (in the builder).
        robot, stage, cube: their model instances; ``cube_body`` the cube's body.
        torque_law: the torque law's system; ``spinning_friction`` the spinning-friction
            system, or ``None`` when the config turns it off.
        factors, config, name: as given.
    """

    def __init__(self, builder, factors: Factors, config: SceneConfig | None = None, *,
                 name: str | None = None,
                 prefinalize: Callable[[Parser], None] | None = None):
        self.factors, self.config, self.name = _CheckArguments(
            builder, factors, config, name, prefinalize)
        own_names = _SystemNames(self.config)
        prefix = "" if name is None else name + "."
        taken = [prefix + n for n in own_names if builder.HasSubsystemNamed(prefix + n)]
        if taken:
            raise ValueError(
                f"add_cube_scene: the builder already has a system named {taken[0]!r} "
                f"(another scene?): give each scene of one builder its own name=")
        before = set(builder.GetSystems())
        plant, scene_graph = AddMultibodyPlant(self.config.plant, builder)
        plant.set_name("plant")
        scene_graph.set_name("scene_graph")
        parser = Parser(builder, plant, scene_graph)
        configure_parser(parser)
        (self.robot,) = parser.AddModels(url=TRIFINGER_URL)
        (self.stage,) = parser.AddModels(url=STAGE_URL)
        (self.cube,) = parser.AddModelsFromString(cube_model_text(
            size=factors.size, mass=factors.mass, contact=self.config.cube_contact), "sdf")
        self.plant, self.scene_graph = plant, scene_graph
        stage_copies = self._CopyFingerGeometries()
        self._cube_spheres = (self._AddCubeSpheres(factors)
                              if self.config.cube_contact == "spheres" else [])
        plant.mutable_gravity_field().set_gravity_vector([0.0, 0.0, factors.gravity])
        users = set(builder.GetSystems())
        if prefinalize is not None:
            prefinalize(parser)
        users = set(builder.GetSystems()) - users
        plant.Finalize()
        self.cube_body = plant.GetBodyByName("cube", self.cube)
        self._AssignFriction(stage_copies)
        self._FilterOwnModels(stage_copies)
        self._SetDefaultPose()
        self.torque_law, torque = self._AddTorqueLaw(builder)
        generalized_forces = self._AddForceSystems(builder)
        self._ConnectGeneralizedForces(builder, generalized_forces)
        self._inputs = {"joint_targets": self.torque_law.GetInputPort("joint_targets")}
        self._outputs = {
            "cube_state": plant.get_state_output_port(self.cube),
            "robot_state": plant.get_state_output_port(self.robot),
            "joint_torques": torque,
            "contact_results": plant.get_contact_results_output_port(),
            "query_object": scene_graph.get_query_output_port(),
        }
        for system in set(builder.GetSystems()) - before - users:
            system.set_name(prefix + system.get_name())

    def GetInputPort(self, name: str):
        """The input port ``name`` (``joint_targets``: the torque law's)."""
        return _Port(self._inputs, name, "input")

    def GetOutputPort(self, name: str):
        """The output port ``name`` (``cube_state``, ``robot_state``, ``joint_torques``,
        ``contact_results``, ``query_object``): the plant's, the torque law's or the
        scene graph's own port."""
        return _Port(self._outputs, name, "output")

    def _SetDefaultPose(self) -> None:
        """The start pose as the plant's defaults: robot q, the cube resting at rest."""
        self.plant.SetDefaultPositions(self.robot, START_POSITIONS)
        self.plant.SetDefaultFloatingBaseBodyPose(
            self.cube_body, RigidTransform([0.0, 0.0, self.StartHeight()]))

    def _AddTorqueLaw(self, builder):
        """The torque law, fed by the robot's state, driving the robot's actuation (held
        for 4 ms when configured); returns it and the torque port that drives the plant."""
        plant = self.plant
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
        return torque_law, torque

    def _FilterOwnModels(self, stage_copies: list) -> None:
        """A model added by ``prefinalize`` meets each finger link once: its stage copy
        where it has one (``SceneConfig.finger_stage``), else its cube copy."""
        inspector = self.scene_graph.model_inspector()
        scene = set(self._ProximityIds(self.robot) + self._ProximityIds(self.cube)
                    + self._ProximityIds(self.stage))
        own = [g for g in inspector.GetAllGeometryIds(Role.kProximity) if g not in scene]
        if own:
            copied = {inspector.GetFrameId(g) for g in stage_copies}
            finger_ids = [g for g in self._ProximityIds(self.robot)
                          if g not in set(stage_copies) and inspector.GetFrameId(g) in copied]
            own_filter = CollisionFilterDeclaration().ExcludeBetween(GeometrySet(finger_ids),
                                                                     GeometrySet(own))
            self._filters.append(own_filter)
            self.scene_graph.collision_filter_manager().Apply(own_filter)

    def _PerContactParameters(self) -> dict[str, float]:
        """The per-contact spinning-friction system's default parameters."""
        f, pairs = self.factors, self._SpinningPairs()
        return {"mu_stage": pairs["cube_stage"], "mu_finger": pairs["cube_finger"],
                "inertia": self._SpinInertia()}

    def _SpinInertia(self) -> float:
        """The cube's moment of inertia m·a²/6 (kg·m²) the spinning friction uses."""
        return self.factors.mass * self.factors.size**2 / 6.0

    def _AddForceSystems(self, builder) -> list:
        """Adds spinning friction and the exact link drag (as configured); returns their
        generalized-force output ports."""
        plant, config = self.plant, self.config
        self.spinning_friction, ports = None, []
        if config.spinning_friction:
            if config.spinning_model == "table":
                spin = MakeTableSpinningFriction(
                    plant, self.cube_body, mu_spin=self._SpinningPairs()["cube_stage"],
                    inertia=self._SpinInertia())
                contacts = (plant.get_generalized_contact_forces_output_port(self.cube),
                            "contact_force")
            else:
                spin = SpinningFriction(plant, self.scene_graph, self.cube_body, self.robot,
                                        **self._PerContactParameters())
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

        properties = ProximityProperties()
        properties.AddProperty("material", "point_contact_stiffness",
                              float(self.config.cube_stiffness))
        properties.AddProperty("material", "hunt_crossley_dissipation", CUBE_SPHERE_DISSIPATION)
        properties.AddProperty("material", "coulomb_friction", CoulombFriction(1.0, 1.0))
        return [self.plant.RegisterCollisionGeometry(
            self.plant.GetBodyByName("cube", self.cube), RigidTransform(centre),
            Sphere(CUBE_SPHERE_RADIUS), f"cube_sphere_{index}", ProximityProperties(properties))
            for index, centre in enumerate(self._SphereCentres(factors))]

    def _SphereCentres(self, factors: Factors) -> list:
        """The centres (m, in the cube's frame) of the 8 corner and 6 face spheres."""
        sink = resting_sink(max(-factors.mass * factors.gravity, 0.0),
                            float(self.config.cube_stiffness))
        r, half = CUBE_SPHERE_RADIUS, factors.size / 2.0
        centres = [np.array([x, y, z]) * (half - r + sink)
                   for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]
        for axis in range(3):
            for sign in (-1.0, 1.0):
                centre = np.zeros(3)
                centre[axis] = sign * (half - r + CUBE_FACE_PROUD + sink)
                centres.append(centre)
        return centres

    def _AssignFriction(self, stage_copies: list) -> None:
        """Every geometry's Coulomb coefficient and the filters that make each pair exact."""
        finger_ids = [g for g in self._ProximityIds(self.robot) if g not in set(stage_copies)]
        spheres = set(self._cube_spheres)
        cube_spheres = [g for g in self._ProximityIds(self.cube) if g in spheres]
        cube_ids = [g for g in self._ProximityIds(self.cube) if g not in spheres]
        stage_ids = self._ProximityIds(self.stage)
        self._friction_groups = {"cube": cube_ids + cube_spheres, "stage": stage_ids,
                                 "finger_cube": finger_ids, "finger_stage": stage_copies}
        self._ApplyFriction()
        filters = (CollisionFilterDeclaration()
                   .ExcludeBetween(GeometrySet(finger_ids), GeometrySet(stage_ids + stage_copies))
                   .ExcludeWithin(GeometrySet(finger_ids))
                   .ExcludeBetween(GeometrySet(stage_copies), GeometrySet(cube_ids + cube_spheres)))
        if cube_spheres:
            filters.ExcludeBetween(GeometrySet(cube_ids), GeometrySet(stage_ids))
            filters.ExcludeBetween(GeometrySet(cube_spheres), GeometrySet(finger_ids))
            filters.ExcludeWithin(GeometrySet(cube_ids + cube_spheres))
        self._filters = [filters]
        self.scene_graph.collision_filter_manager().Apply(filters)

    def _ApplyFriction(self, sg_context=None) -> None:
        """Every geometry's Coulomb coefficient for ``self.factors``: in the model, or in
        the SceneGraph Context ``sg_context``."""
        mu = drake_coefficients(self.factors.lateral_friction)
        for group, ids in self._friction_groups.items():
            for geometry_id in ids:
                self._SetFriction(geometry_id, getattr(mu, group), sg_context)

    def _SetFriction(self, geometry_id, mu: float, sg_context=None) -> None:
        """Gives a geometry the Coulomb coefficient ``mu``: in the model, or in the
        SceneGraph Context ``sg_context``."""
        inspector = self.scene_graph.model_inspector()
        properties = ProximityProperties(inspector.GetProximityProperties(geometry_id))
        properties.UpdateProperty("material", "coulomb_friction", CoulombFriction(mu, mu))
        where = () if sg_context is None else (sg_context,)
        self.scene_graph.AssignRole(*where, self.plant.get_source_id(), geometry_id, properties,
                                    RoleAssign.kReplace)

    def _SpinningPairs(self) -> dict[str, float]:
        return spinning_pairs(lateral_friction=self.factors.lateral_friction,
                              spinning_friction=self.factors.spinning_friction)

    def SetFactors(self, context, factors: Factors) -> None:
        """Makes the scene in ``context`` (the built diagram's root Context) the cube of
        ``factors``, without a new diagram: what a scene built for ``factors`` would
        start from (bitwise the same episodes, tested), the plant put at the start pose.

        The cube's mass and inertia, its edge (its boxes and contact spheres), every
        geometry's friction and the plant's start state are set in ``context``. Gravity
        (plant-wide in drake 1.51: ``UniformGravityFieldElement.set_gravity_vector``
        takes no Context) and the table spinning friction's gains are set on the
        systems, so they hold for every Context of this diagram: run one cube per
        diagram at a time. Only the robot's and the cube's state are set: the state of
        the other systems (the torque hold) and of a user's own models is left as it is
        (``Variation.set_factors`` restores its saved start state first).

        Raises:
            TypeError: ``factors`` is not a :class:`cc_drake.Factors`.
        """
        from pydrake.geometry import Box, Sphere
        from pydrake.multibody.tree import RotationalInertia

        if not isinstance(factors, Factors):
            raise TypeError(f"factors must be a cc_drake.Factors, not {type(factors).__name__}")
        plant, scene_graph = self.plant, self.scene_graph
        plant_context = plant.GetMyMutableContextFromRoot(context)
        sg_context = scene_graph.GetMyMutableContextFromRoot(context)
        source = plant.get_source_id()
        self.factors = factors
        size = factors.size
        inspector = scene_graph.model_inspector()
        for geometry_id in inspector.GetGeometries(plant.GetBodyFrameIdOrThrow(
                self.cube_body.index())):
            if isinstance(inspector.GetShape(geometry_id), Box):
                scene_graph.ChangeShape(sg_context, source, geometry_id, Box(size, size, size))
        centres = self._SphereCentres(factors) if self._cube_spheres else []
        for geometry_id, centre in zip(self._cube_spheres, centres, strict=True):
            scene_graph.ChangeShape(sg_context, source, geometry_id,
                                    Sphere(CUBE_SPHERE_RADIUS), RigidTransform(centre))
        # drake 1.51 drops a geometry's collision filters when ChangeShape changes it in a
        # Context (measured: the box met the table and the fingers' stage copies): the
        # scene's filters go back on.
        filter_manager = scene_graph.collision_filter_manager(sg_context)
        for declaration in self._filters:
            filter_manager.Apply(declaration)
        self._ApplyFriction(sg_context)
        # As the parser makes it from cube_model_text's <mass> and <inertia>.
        moment = _BoxMoment(factors.mass, size)
        self.cube_body.SetSpatialInertiaInBodyFrame(plant_context, SpatialInertia.MakeFromCentralInertia(
            factors.mass, np.zeros(3), RotationalInertia(moment, moment, moment)))
        plant.mutable_gravity_field().set_gravity_vector([0.0, 0.0, factors.gravity])
        if self.spinning_friction is not None:
            if self.config.spinning_model == "table":
                SetTableSpinningFriction(self.spinning_friction,
                                         mu_spin=self._SpinningPairs()["cube_stage"],
                                         inertia=self._SpinInertia(), time_step=plant.time_step())
            else:
                self.spinning_friction.SetParameters(
                    self.spinning_friction.GetMyMutableContextFromRoot(context),
                    **self._PerContactParameters())
        plant.SetPositions(plant_context, self.robot, START_POSITIONS)
        plant.SetVelocities(plant_context, self.robot, np.zeros(len(START_POSITIONS)))
        plant.SetFreeBodyPose(plant_context, self.cube_body,
                              RigidTransform([0.0, 0.0, self.StartHeight()]))
        plant.SetVelocities(plant_context, self.cube, np.zeros(6))

    def StartHeight(self) -> float:
        """The cube centre's start height (m): :func:`cc_drake.episode.start_height`,
        raised by the face spheres' ``CUBE_FACE_PROUD`` when the cube rests on them (its
        resting height)."""
        proud = CUBE_FACE_PROUD if self.config.cube_contact == "spheres" else 0.0
        return start_height(self.factors.size) + proud


def add_cube_scene(builder, factors: Factors, config: SceneConfig | None = None, *,
                   name: str | None = None,
                   prefinalize: Callable[[Parser], None] | None = None) -> CubeScene:
    """Adds one variation's plant, scene graph, torque law and spinning friction to
    ``builder``; returns the :class:`CubeScene` that names their ports.

    Args:
        builder: the user's ``DiagramBuilder`` (not yet built).
        factors: the causal factors of this copy of the scene.
        config: simulation settings (``None``: :class:`SceneConfig` defaults); validated
            here, before anything is added.
        name: ``None``: the systems are named ``plant``, ``scene_graph``,
            ``torque_law``, ``spinning_friction``, ... (the names Drake's
            ``AddDefaultVisualization`` looks for); a name prefixes them
            (``"left"``: ``left.plant``), so that several scenes fit one builder.
        prefinalize: called with the scene's ``Parser`` before the plant is finalized,
            to add one's own models (see the module docstring).

    Connect by name, e.g. ``builder.Connect(source.get_output_port(),
    scene.GetInputPort("joint_targets"))``. The built diagram's default Context is
    the variation: nothing else to call.

    Raises:
        TypeError, ValueError: a bad argument, or a name already in the builder (a
            second scene without ``name=``), before anything is added.
    """
    return CubeScene(builder, factors, config, name=name, prefinalize=prefinalize)


def _CheckArguments(builder, factors, config, name, prefinalize):
    """(factors, config, name) checked, the config validated; TypeError/ValueError."""
    if not isinstance(builder, DiagramBuilder):
        raise TypeError(f"builder must be a pydrake DiagramBuilder, not {type(builder).__name__}")
    if not isinstance(factors, Factors):
        raise TypeError(f"factors must be a cc_drake.Factors, not {type(factors).__name__}")
    config = SceneConfig() if config is None else config
    if not isinstance(config, SceneConfig):
        raise TypeError(f"config must be a cc_drake.scene.SceneConfig, not {type(config).__name__}")
    config.validate()
    if name is not None and not (isinstance(name, str) and name.strip()):
        raise ValueError(f"name = {name!r} is invalid: must be None or a non-empty string")
    if prefinalize is not None and not callable(prefinalize):
        raise TypeError(f"prefinalize must be callable (it gets the Parser), not "
                        f"{type(prefinalize).__name__}")
    return factors, config, name


def _SystemNames(config: SceneConfig) -> list[str]:
    """The names of the systems a scene of ``config`` adds (before a name prefix)."""
    names = ["plant", "scene_graph", "torque_law"]
    if config.hold_torque and config.plant.time_step < FRAME_PERIOD * (1.0 - 1e-9):
        names.append("torque_hold")
    if config.spinning_friction:
        names.append("spinning_friction")
    if config.link_drag == "exact":
        names.append("link_drag")
    if config.spinning_friction and config.link_drag == "exact":
        names.append("generalized_forces")
    return names


def _Port(ports: dict, name: str, kind: str):
    if name not in ports:
        raise ValueError(f"CubeScene has no {kind} port {name!r}; its {kind} ports: "
                         f"{', '.join(ports)}")
    return ports[name]
