"""One variation, ready to run plans: a :class:`CubeScene`, its plan source and loggers.

A :class:`Variation` is the diagram of one cube: the systems of the
:class:`~cc_drake.scene.diagram.CubeScene` of its factors, the open-loop
``plan_source`` (a ``TrajectorySource``) feeding the scene's ``joint_targets``, and
two ``VectorLogSink`` loggers sampling the cube's and the robot's state every 4 ms
frame, with its own ``Simulator`` and Context. The start state is saved; :meth:`reset`
restores it (~0.05 ms), so a variation is built once and runs any number of plans.
:meth:`Variation.set_factors` makes it another cube's in place (the episodes are bitwise
those of a variation built for that cube, tested), so one diagram serves any number of
cubes.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput

from cc_drake.episode import (
    ACTION_DIM,
    CUBE_POSITION,
    CUBE_STATE_SIZE,
    EPISODE_DURATION,
    FRAME_PERIOD,
    FRAMES_PER_KNOT,
    HORIZON,
    NUM_FRAMES,
    ROBOT_STATE_SIZE,
)
from cc_drake.factors import Factors
from cc_drake.scene.config import SceneConfig
from cc_drake.scene.diagram import add_cube_scene
from cc_drake.systems.plan_source import PlanSource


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
        # The diagram's default Context is the variation (factors and start pose).
        self.simulator = Simulator(self.diagram)
        self.context = self.simulator.get_mutable_context()
        self._SaveStartState()

    def _SaveStartState(self) -> None:
        """Keeps copies of the start state only: the parameters do not change between
        episodes, and copying them copies the SceneGraph's proximity engine for nothing."""
        self._initial_discrete_state = self.context.get_discrete_state().Clone()
        self._initial_abstract_state = self.context.get_abstract_state().Clone()

    def set_factors(self, factors: Factors) -> None:
        """Makes this variation the cube of ``factors`` without building a diagram:
        its episodes are then bitwise those of ``Variation(factors, config)`` (tested).
        Costs ~10 ms against ~0.2 s for a new variation (docs/rollout.md).

        The Context gets the cube's mass, edge, friction and start pose, the plant its
        gravity and the table spinning friction its gains
        (:meth:`~cc_drake.scene.diagram.CubeScene.SetFactors`); the start state is saved
        anew for :meth:`reset`. TypeError (the scene's) for what is not a Factors.
        """
        self.reset()
        self.scene.SetFactors(self.context, factors)
        self.factors = factors
        self._SaveStartState()

    def _Build(self) -> None:
        builder = DiagramBuilder()
        self.scene = add_cube_scene(builder, self.factors, self.config)
        self.plant, self.scene_graph = self.scene.plant, self.scene.scene_graph
        self.robot, self.cube, self.cube_body = (
            self.scene.robot, self.scene.cube, self.scene.cube_body)
        self.spinning_friction = self.scene.spinning_friction
        # The scene's ports first, then the plan source and the loggers connected to them.
        joint_targets = self.scene.GetInputPort("joint_targets")
        cube_state = self.scene.GetOutputPort("cube_state")
        robot_state = self.scene.GetOutputPort("robot_state")
        self.plan_source = PlanSource(builder, joint_targets)
        self.cube_logger = LogVectorOutput(cube_state, builder, publish_period=FRAME_PERIOD)
        self.cube_logger.set_name("cube_logger")
        self.robot_logger = LogVectorOutput(robot_state, builder, publish_period=FRAME_PERIOD)
        self.robot_logger.set_name("robot_logger")
        self.diagram = builder.Build()
        self.diagram.set_name("cc_drake_variation")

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
        cube = _Frames(self.cube_logger.FindLog(self.context), CUBE_STATE_SIZE)
        robot = _Frames(self.robot_logger.FindLog(self.context), ROBOT_STATE_SIZE)
        failure = self._failure or check_cube_states(cube)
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


def check_cube_states(cube_states: np.ndarray) -> str | None:
    """Why a logged cube trajectory is physically invalid, or ``None``."""
    if not np.all(np.isfinite(cube_states)):
        frame = int(np.argwhere(~np.isfinite(cube_states))[0, 0])
        return f"non-finite state at t = {(frame + 1) * FRAME_PERIOD:.3f} s"
    p_WC = cube_states[:, CUBE_POSITION]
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
