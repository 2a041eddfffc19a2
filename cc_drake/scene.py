"""The diagram factory: one Drake diagram per factor variation (SPEC §3–§5).

A :class:`Variation` is the scene of one cube, a ``Diagram`` of

- the ``MultibodyPlant`` and ``SceneGraph`` with the TriFinger, the stage and
  the cube loaded from SDF (``package://cc_drake/...``),
- the open-loop ``plan_source`` (a ``TrajectorySource``) feeding the
  plant's built-in joint PD,
- the ``spinning_friction`` system (torsional friction, SPEC §4),
- two ``VectorLogSink`` loggers sampling the cube's and the robot's state
  every 4 ms frame,

with its own ``Simulator`` and Context. Mass (with the inertia), spinning
friction and the start height are applied through that Context; gravity is a
plant-wide setting, applied at build time; the cube's edge and friction are
written into its SDF before parsing (see docs/rollout.md for why, and for
the drake crash met on the way). The start state is saved; :meth:`reset`
restores it (~0.05 ms), so a variation is built once and runs any number of
plans.
"""

from __future__ import annotations

import dataclasses
import re

import numpy as np
from pydrake.geometry import Role
from pydrake.math import RigidTransform
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlantConfig
from pydrake.multibody.tree import SpatialInertia
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput

from cc_drake.factors import Factors
from cc_drake.models import STAGE_URL, TRIFINGER_URL, configure_parser, model_path
from cc_drake.systems.plan_source import (
    ACTION_DIM,
    EPISODE_DURATION,
    FRAME_PERIOD,
    FRAMES_PER_KNOT,
    HORIZON,
    NUM_FRAMES,
    START_POSITIONS,
    PlanSource,
)
from cc_drake.systems.spinning_friction import SpinningFriction

SURFACE_FRICTION = 1.0
"""Coulomb coefficient of the table and the fingertips. The cube's own
coefficient is chosen so that each pair's combined value equals the factor."""


def default_plant_config() -> MultibodyPlantConfig:
    """The plant settings chosen by the time-step study (docs/time_step_study.md)."""
    return MultibodyPlantConfig(
        time_step=FRAME_PERIOD,
        contact_model="hydroelastic_with_fallback",
        discrete_contact_approximation="lagged",
    )


@dataclasses.dataclass
class SceneConfig:
    """How a variation is simulated (not what it is: that is :class:`Factors`).

    Attributes:
        plant: Drake's own plant settings; ``time_step`` must divide the 4 ms
            frame.
        spinning_friction: add the spinning-friction system (SPEC §4). Off, the
            ``spinning_friction`` factor has no effect.
    """

    plant: MultibodyPlantConfig = dataclasses.field(default_factory=default_plant_config)
    spinning_friction: bool = True

    def __post_init__(self) -> None:
        step = self.plant.time_step
        if not (step > 0 and np.isfinite(step)):
            raise ValueError(f"SceneConfig: plant.time_step = {step!r} must be > 0")
        ratio = FRAME_PERIOD / step
        if abs(ratio - round(ratio)) > 1e-9:
            raise ValueError(
                f"SceneConfig: plant.time_step = {step!r} must divide the "
                f"{FRAME_PERIOD * 1e3:g} ms frame (e.g. 0.004, 0.002, 0.001)"
            )


def cube_friction(lateral_friction: float) -> float:
    """The cube's coefficient mu_c such that 2·mu_c·mu_s/(mu_c + mu_s) = ``lateral_friction``.

    Drake combines two surfaces' coefficients as 2·mu1·mu2/(mu1 + mu2); the
    table and fingertips have mu_s = ``SURFACE_FRICTION`` = 1.

    >>> round(cube_friction(1.0), 12), round(cube_friction(0.5), 6)
    (1.0, 0.333333)
    """
    mu, surface = float(lateral_friction), SURFACE_FRICTION
    if not 0.0 <= mu < 2.0 * surface:
        raise ValueError(
            f"lateral_friction = {mu} can not be reached against surfaces of "
            f"friction {surface}: must be in [0, {2 * surface})"
        )
    return mu * surface / (2.0 * surface - mu)


def cube_model_text(*, size: float, friction: float) -> str:
    """The cube's SDF (``cube.sdf``) with another edge length (m) and friction coefficient.

    The mass in the file stays the default; :class:`Variation` sets mass and
    inertia on its Context.

    >>> "0.05 0.05 0.05" in cube_model_text(size=0.05, friction=0.5)
    True
    """
    text = model_path("cube.sdf").read_text()
    text, boxes = re.subn(r"<size>[^<]*</size>", f"<size>{size!r} {size!r} {size!r}</size>", text)
    text, mus = re.subn(
        r"<drake:(mu_dynamic|mu_static)>[^<]*</drake:\1>",
        lambda match: f"<drake:{match[1]}>{friction!r}</drake:{match[1]}>",
        text,
    )
    if boxes != 2 or mus != 2:
        raise RuntimeError(f"cube.sdf: expected 2 box sizes and 2 friction values, found {boxes}, {mus}")
    return text


class Variation:
    """The scene of one cube with fixed factors: a diagram, its Simulator and Context.

    Args:
        factors: the causal factors of this copy of the scene.
        config: simulation settings; ``None`` for the defaults.
    """

    def __init__(self, factors: Factors, config: SceneConfig | None = None):
        if not isinstance(factors, Factors):
            raise TypeError(f"factors must be a cc_drake.Factors, not {type(factors).__name__}")
        self.factors = factors
        self.config = config if config is not None else SceneConfig()
        self._Build()
        self.simulator = Simulator(self.diagram)
        self.context = self.simulator.get_mutable_context()
        self._ApplyFactors()
        # Keep copies of the start state only: the parameters never change, and
        # copying them copies the SceneGraph's proximity engine for nothing.
        self._initial_discrete_state = self.context.get_discrete_state().Clone()
        self._initial_abstract_state = self.context.get_abstract_state().Clone()

    def _Build(self) -> None:
        builder = DiagramBuilder()
        plant, scene_graph = AddMultibodyPlant(self.config.plant, builder)
        parser = Parser(plant)
        configure_parser(parser)
        (self.robot,) = parser.AddModels(url=TRIFINGER_URL)
        (self.stage,) = parser.AddModels(url=STAGE_URL)
        # Size and friction are written into the cube's SDF text before it is
        # parsed: one diagram is built per variation anyway (docs/rollout.md).
        (self.cube,) = parser.AddModelsFromString(
            cube_model_text(size=self.factors.size, friction=cube_friction(
                self.factors.lateral_friction)), "sdf"
        )
        plant.mutable_gravity_field().set_gravity_vector([0.0, 0.0, self.factors.gravity])
        plant.Finalize()
        self.plant, self.scene_graph = plant, scene_graph
        self.cube_body = plant.GetBodyByName("cube", self.cube)
        self.plan_source = PlanSource(builder, plant, self.robot)
        if self.config.spinning_friction:
            spin = builder.AddSystem(SpinningFriction(plant, scene_graph, self.cube_body))
            spin.set_name("spinning_friction")
            builder.Connect(plant.get_contact_results_output_port(), spin.get_input_port(0))
            builder.Connect(plant.get_state_output_port(self.cube), spin.get_input_port(1))
            builder.Connect(
                spin.get_output_port(), plant.get_applied_generalized_force_input_port()
            )
            self.spinning_friction = spin
        else:
            self.spinning_friction = None
        self.cube_logger = LogVectorOutput(
            plant.get_state_output_port(self.cube), builder, publish_period=FRAME_PERIOD
        )
        self.cube_logger.set_name("cube_logger")
        self.robot_logger = LogVectorOutput(
            plant.get_state_output_port(self.robot), builder, publish_period=FRAME_PERIOD
        )
        self.robot_logger.set_name("robot_logger")
        plant.set_name("plant")
        scene_graph.set_name("scene_graph")
        self.diagram = builder.Build()
        self.diagram.set_name("cc_drake_variation")

    def _CubeGeometries(self, role: Role) -> list:
        inspector = self.scene_graph.model_inspector()
        frame_id = self.plant.GetBodyFrameIdOrThrow(self.cube_body.index())
        return list(inspector.GetGeometries(frame_id, role))

    def _ApplyFactors(self) -> None:
        """Writes mass and inertia, spinning friction and the start pose into the Context."""
        f = self.factors
        plant_context = self.plant.GetMyMutableContextFromRoot(self.context)
        self.cube_body.SetSpatialInertiaInBodyFrame(
            plant_context, SpatialInertia.SolidBoxWithMass(f.mass, f.size, f.size, f.size)
        )
        if self.spinning_friction is not None:
            self.spinning_friction.SetParameters(
                self.spinning_friction.GetMyMutableContextFromRoot(self.context),
                mu_spin=f.spinning_friction,
                inertia=f.mass * f.size**2 / 6.0,
            )
        self.plant.SetPositions(plant_context, self.robot, START_POSITIONS)
        self.plant.SetFreeBodyPose(
            plant_context, self.cube_body, RigidTransform([0.0, 0.0, f.size / 2.0])
        )

    def reset(self) -> None:
        """Restores the start state (time 0, start pose) and clears the logs.

        Only time and state are restored: the parameters (the factors) never
        change during an episode, so nothing copies the SceneGraph's proximity
        engine at each reset (``SetTimeStateAndParametersFrom`` would).
        """
        self.context.SetTime(0.0)
        self.context.get_mutable_discrete_state().SetFrom(self._initial_discrete_state)
        self.context.get_mutable_abstract_state().SetFrom(self._initial_abstract_state)
        self.cube_logger.FindMutableLog(self.context).Clear()
        self.robot_logger.FindMutableLog(self.context).Clear()

    # ---- Running plans ---------------------------------------------------

    def begin(self) -> None:
        """Resets to the start state, ready to run a plan knot by knot."""
        self.reset()
        self._plan_so_far = np.zeros((HORIZON, ACTION_DIM))
        self._failure = None
        self.plan_source.set_plan(self._plan_so_far)
        self.simulator.Initialize()

    def step_knot(self, knot: int, action: np.ndarray) -> None:
        """Holds ``action`` (9,) for knot ``knot`` (33 frames) and simulates it.

        Knots must come in order 0, 1, ..., 5 after :meth:`begin`. The knots
        after ``knot`` are unknown yet; the trajectory holds ``action`` over
        them, which is exact for a zero-order hold: the result equals running
        the whole plan at once (tested).
        """
        if self._failure is not None:
            return
        self._plan_so_far[knot:] = action
        self.plan_source.set_plan(self._plan_so_far)
        # The source's trajectory is not part of the Context: touch the time so
        # that no output computed from the old trajectory stays cached.
        self.context.SetTime(self.context.get_time())
        self._AdvanceTo((knot + 1) * FRAMES_PER_KNOT * FRAME_PERIOD)

    def run(self, plan: np.ndarray) -> Episode:
        """Runs a whole (6, 9) plan (validated by the caller) from the start state."""
        self.begin()
        self.plan_source.set_plan(plan)
        self._AdvanceTo(EPISODE_DURATION)
        return self.episode()

    def _AdvanceTo(self, time: float) -> None:
        """Simulates up to ``time`` (s); a solver error becomes this episode's failure."""
        try:
            self.simulator.AdvanceTo(time)
        except RuntimeError as error:
            first_line = str(error).strip().splitlines()[0] if str(error).strip() else "?"
            self._failure = f"solver error at t = {self.context.get_time():.3f} s: {first_line}"

    def current_cube_state(self) -> np.ndarray:
        """The cube's state now: (13,) [quaternion wxyz, p_WC xyz (m), w_WC (rad/s), v_WC (m/s)]."""
        plant_context = self.plant.GetMyContextFromRoot(self.context)
        return np.concatenate(
            [self.plant.GetPositions(plant_context, self.cube),
             self.plant.GetVelocities(plant_context, self.cube)]
        )

    def episode(self) -> Episode:
        """The logged episode so far, padded with NaN to 198 frames, and its failure."""
        cube = _Frames(self.cube_logger.FindLog(self.context), 13)
        robot = _Frames(self.robot_logger.FindLog(self.context), 18)
        failure = self._failure or _CheckCube(cube)
        return Episode(cube_states=cube, robot_states=robot, failure=failure)


@dataclasses.dataclass(frozen=True)
class Episode:
    """One variation's logged episode.

    Attributes:
        cube_states: (198, 13) cube state at the end of each 4 ms frame:
            [quaternion wxyz, p_WC (m), w_WC (rad/s), v_WC (m/s)]; NaN after
            a solver failure.
        robot_states: (198, 18) [q (rad), v (rad/s)] of the 9 joints, actuator order.
        failure: why the episode failed, or ``None``.
    """

    cube_states: np.ndarray
    robot_states: np.ndarray
    failure: str | None


ARENA_RADIUS = 0.242
"""Inner radius of the arena wall, m."""
ARENA_TOP = 1.0
"""Height (m) above which the cube has left the arena (the wall is 0.25 m high;
a light cube flung by a finger was seen to rise to 0.5 m and fall back)."""


def _Frames(log, size: int) -> np.ndarray:
    """The log's samples at t = 4 ms ... 792 ms as (198, size), NaN where missing."""
    frames = np.full((NUM_FRAMES, size), np.nan)
    times, data = log.sample_times(), log.data()
    index = np.rint(times / FRAME_PERIOD).astype(int) - 1  # the t = 0 sample -> -1
    keep = (index >= 0) & (index < NUM_FRAMES)
    frames[index[keep]] = data[:, keep].T  # copies: the log's buffer is reused
    return frames


def _CheckCube(cube_states: np.ndarray) -> str | None:
    """Why a logged cube trajectory is physically invalid, or ``None``."""
    if not np.all(np.isfinite(cube_states)):
        frame = int(np.argwhere(~np.isfinite(cube_states))[0, 0])
        return f"non-finite state at t = {(frame + 1) * FRAME_PERIOD:.3f} s"
    p_WC = cube_states[:, 4:7]
    below = np.flatnonzero(p_WC[:, 2] < 0.0)
    if below.size:
        frame = int(below[0])
        return (
            f"cube fell through the table at t = {(frame + 1) * FRAME_PERIOD:.3f} s "
            f"(z = {p_WC[frame, 2]:.4f} m)"
        )
    radius = np.hypot(p_WC[:, 0], p_WC[:, 1])
    outside = np.flatnonzero((radius > ARENA_RADIUS + 0.05) | (p_WC[:, 2] > ARENA_TOP))
    if outside.size:
        frame = int(outside[0])
        return (
            f"cube left the arena at t = {(frame + 1) * FRAME_PERIOD:.3f} s "
            f"(at {np.round(p_WC[frame], 3).tolist()} m)"
        )
    return None
