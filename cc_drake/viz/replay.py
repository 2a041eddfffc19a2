"""A self-contained HTML replay of a result's best plan (``cc-drake replay``).

The best plan of one seed of one cell is run again (with
:func:`cc_drake.simulate`) on ``K`` test objects of each group, and the logged
robot and cube states are played back into a display diagram: one
``MultibodyPlant`` + ``SceneGraph`` + ``MeshcatVisualizer`` per object, each
under its own Meshcat path (``/drake/object_<i>``) moved to its place on a
2 x K grid: group 0 in the back row, group 1 in the front row, objects left to
right in test-set order. Each cube has its own size and its group's colour
(:data:`cc_drake.viz.GROUP_COLOURS`: group 0 blue, group 1 orange). Meshcat
records every 4 ms frame (``StartRecording`` / ``PublishRecording``), the
animation loops in slow motion, and ``Meshcat.StaticHtml()`` gives one HTML
file with everything inlined (no network access needed). A legend naming the
groups, the colours and each object's factors is added on top.

Which objects: ``test_factors.npy`` when the run saved it; otherwise the test
objects are drawn again from ``scenario.yaml`` (``sample_object_sets``, group
sizes from ``test_labels.npy``), trying the runner's derived objects seed of
(seed k, cell), the scenario's seed and k, and the first seed whose simulated
paths reproduce ``test_trajectories.npy`` is used. The legend says whether
they did.
"""

from __future__ import annotations

import dataclasses
import html
import os
from pathlib import Path

import numpy as np

from cc_drake.factors import FACTOR_NAMES, FACTOR_UNITS, Factors
from cc_drake.viz import GROUP_COLOUR_NAMES, GROUP_COLOURS, hex_to_rgb
from cc_drake.viz.results import SeedRun, group_descriptions, score_summary, select_run

ARENA_SPACING = (0.8, 0.9)
"""Distance between neighbouring scenes along x (columns) and y (rows), m."""
DEFAULT_SLOW_MOTION = 5.0
"""Replay time per simulated time: 0.792 s episodes play in ~4 s."""


@dataclasses.dataclass(frozen=True)
class ReplayObjects:
    """The objects a replay shows.

    Attributes:
        factors: the objects' factors, group 0 first.
        labels: (K0 + K1,) their groups.
        test_indices: their rows in the run's test set.
        note: where they came from and whether they reproduce the recorded
            test trajectories.
    """

    factors: tuple[Factors, ...]
    labels: np.ndarray
    test_indices: np.ndarray
    note: str


def _FirstOfEachGroup(labels: np.ndarray, count: int) -> np.ndarray:
    indices = [np.flatnonzero(labels == group)[:count] for group in (0, 1)]
    return np.concatenate(indices)


def _Reproduces(recorded: np.ndarray, simulated: np.ndarray) -> bool:
    return recorded.shape == simulated.shape and np.allclose(
        recorded, simulated, atol=1e-6, equal_nan=True
    )


def _SeedsToTry(run: SeedRun, scenario) -> list[int]:
    """Object seeds the run may have used: the experiment runner's derived seed of
    (seed k, cell), then the scenario's own seed, then k itself."""
    seeds = []
    try:
        from cc_drake.experiment.config import derived_seeds
    except ImportError:  # an installation without the experiment runner
        pass
    else:
        seeds.append(derived_seeds(run.seed, scenario.name)[0])
    return seeds + [scenario.seed, run.seed]


def _Candidates(run: SeedRun, labels: np.ndarray, indices: np.ndarray) -> list:
    """``[(source text, objects at indices), ...]``: where the test objects may come from."""
    from cc_drake.scenarios import sample_object_sets

    if run.files.test_factors.is_file():
        values = run.test_factors()
        factors = tuple(Factors(**dict(zip(FACTOR_NAMES, values[i], strict=True))) for i in indices)
        return [(run.files.TEST_FACTORS, factors)]
    scenario = run.scenario()
    counts = (int(np.sum(labels == 0)), int(np.sum(labels == 1)))
    candidates = []
    for seed in dict.fromkeys(_SeedsToTry(run, scenario)):
        test = sample_object_sets(scenario, seed=seed, test=counts).test
        if np.array_equal(test.labels, labels):
            drawn = tuple(test.factors[i] for i in indices)
            candidates.append((f"scenario.yaml drawn with seed {seed}", drawn))
    if not candidates:
        raise ValueError(
            f"{run.path}: test_labels.npy is not in the scenario's order (group 0 first)"
        )
    return candidates


def choose_objects(run: SeedRun, objects_per_group: int, plan: np.ndarray, scene_config=None):
    """The first ``objects_per_group`` test objects of each group and their rollout.

    Args:
        run: the seed's folder.
        objects_per_group: K, at most the group's test objects are taken.
        plan: (6, 9) the plan to run.
        scene_config: passed to :func:`cc_drake.simulate` (``None``: defaults).
    Returns:
        ``(ReplayObjects, RolloutResult)``.
    Raises:
        ValueError: ``objects_per_group`` < 1, or a group has no test object.
    """
    from cc_drake.rollout import simulate

    if (
        isinstance(objects_per_group, bool)
        or not isinstance(objects_per_group, int)
        or objects_per_group < 1
    ):
        raise ValueError(f"--objects {objects_per_group!r} is invalid: must be an integer >= 1")
    labels = run.test_labels()
    if np.sum(labels == 0) == 0 or np.sum(labels == 1) == 0:
        raise ValueError(f"{run.path}: test_labels.npy does not hold both groups")
    indices = _FirstOfEachGroup(labels, objects_per_group)
    recorded = run.test_trajectories()[indices] if run.files.test_trajectories.is_file() else None
    rollouts = []
    for source, factors in _Candidates(run, labels, indices):
        rollout = simulate(plan, list(factors), config=scene_config)
        if recorded is None:
            note = f"objects from {source}; no recorded test trajectories to check them against"
            return ReplayObjects(factors, labels[indices], indices, note), rollout
        if _Reproduces(recorded, rollout.trajectories):
            note = f"objects from {source}; their paths reproduce the recorded test trajectories"
            return ReplayObjects(factors, labels[indices], indices, note), rollout
        rollouts.append((source, factors, rollout))
    source, factors, rollout = rollouts[0]
    note = f"objects from {source}; WARNING: their paths differ from the recorded test trajectories"
    return ReplayObjects(factors, labels[indices], indices, note), rollout


class DisplayScene:
    """One visual-only copy of the scene per object, under ``/drake/object_<i>``.

    Args:
        meshcat: the Meshcat to draw into.
        factors: the objects (cube sizes).
        labels: their groups (cube colours).
        offsets: (N, 3) where each scene is placed, m.
    """

    def __init__(self, meshcat, factors, labels, offsets):
        from pydrake.geometry import MeshcatVisualizer, MeshcatVisualizerParams
        from pydrake.math import RigidTransform
        from pydrake.systems.framework import DiagramBuilder

        from cc_drake.scene import add_cube_scene

        builder = DiagramBuilder()
        self._copies = []
        for index, (factors_i, label) in enumerate(zip(factors, labels, strict=True)):
            # The simulation's own scene (models, sizes), only drawn: no plan is run.
            scene = add_cube_scene(builder, factors_i, name=f"cube_scene_{index}")
            self._ColourCube(scene, int(label))
            MeshcatVisualizer.AddToBuilder(
                builder, scene.GetOutputPort("query_object"), meshcat,
                MeshcatVisualizerParams(prefix=f"object_{index}"))
            self._copies.append((scene.plant, scene.robot, scene.cube))
        self.diagram = builder.Build()
        self.diagram.set_name("cc_drake_replay")
        self.context = self.diagram.CreateDefaultContext()
        for index, offset in enumerate(offsets):
            meshcat.SetTransform(f"/drake/object_{index}", RigidTransform(np.asarray(offset)))

    @staticmethod
    def _ColourCube(scene, label: int) -> None:
        from pydrake.geometry import IllustrationProperties, Rgba, Role, RoleAssign

        inspector = scene.scene_graph.model_inspector()
        frame_id = scene.plant.GetBodyFrameIdOrThrow(scene.cube_body.index())
        for geometry_id in inspector.GetGeometries(frame_id, Role.kIllustration):
            properties = IllustrationProperties(inspector.GetIllustrationProperties(geometry_id))
            properties.UpdateProperty("phong", "diffuse", Rgba(*hex_to_rgb(GROUP_COLOURS[label])))
            scene.scene_graph.AssignRole(
                scene.plant.get_source_id(), geometry_id, properties, RoleAssign.kReplace)

    def publish(self, time: float, robot_positions, cube_positions) -> None:
        """Shows every copy at ``time``: robot q (9,) and cube [quat wxyz, p] (7,) each."""
        self.context.SetTime(time)
        for (plant, robot, cube), q_robot, q_cube in zip(
            self._copies, robot_positions, cube_positions, strict=True
        ):
            plant_context = plant.GetMyMutableContextFromRoot(self.context)
            plant.SetPositions(plant_context, robot, q_robot)
            plant.SetPositions(plant_context, cube, q_cube)
        self.diagram.ForcedPublish(self.context)


def _Frames(rollout, factors) -> tuple[np.ndarray, np.ndarray]:
    """(N, 199, 9) robot and (N, 199, 7) cube positions from t = 0, holding the
    last finite frame after a failure."""
    from cc_drake.episode import START_POSITIONS

    count = len(factors)
    robot = np.concatenate(
        [np.tile(START_POSITIONS, (count, 1, 1)), rollout.robot_states[:, :, :9]], axis=1
    )
    from cc_drake.episode import start_height

    cube_start = np.array([[1.0, 0, 0, 0, 0, 0, start_height(f.size)] for f in factors])[:, None]
    cube = np.concatenate([cube_start, rollout.cube_states[:, :, :7]], axis=1)
    for states in (robot, cube):
        for episode in states:
            for frame in range(1, len(episode)):
                if not np.all(np.isfinite(episode[frame])):
                    episode[frame] = episode[frame - 1]
    return robot, cube


def grid_offsets(objects_per_group: int) -> np.ndarray:
    """(2K, 3) scene positions: group 0 in the back row (+y), group 1 in front.

    >>> grid_offsets(2).round(2).tolist()
    [[-0.4, 0.45, 0.0], [0.4, 0.45, 0.0], [-0.4, -0.45, 0.0], [0.4, -0.45, 0.0]]
    """
    dx, dy = ARENA_SPACING
    columns = (np.arange(objects_per_group) - (objects_per_group - 1) / 2.0) * dx
    rows = (dy / 2.0, -dy / 2.0)
    return np.array([[x, y, 0.0] for y in rows for x in columns])


def camera_pose(objects_per_group: int) -> tuple[list[float], list[float]]:
    """(camera, target) in W framing a :func:`grid_offsets` grid from the front, above."""
    width = max(objects_per_group, 1.5) * ARENA_SPACING[0]
    return [0.0, -0.1 - 0.42 * width, 0.45 + 0.5 * width], [0.0, 0.2, -0.1]


def _ObjectText(factors: Factors, names: list[str]) -> str:
    values = []
    for name in names:
        unit = f" {FACTOR_UNITS[name]}" if FACTOR_UNITS[name] else ""
        values.append(f"{name.replace('_', ' ')} {getattr(factors, name):.4g}{unit}")
    return ", ".join(values)


def legend_html(
    *, title: str, subtitle: str, groups: list[tuple[str, list[str]]], note: str
) -> str:
    """The legend box put over the Meshcat view (plain HTML and inline CSS).

    Args:
        groups: per group, its description and one text per object shown.
    """
    rows = []
    for label, (description, objects) in enumerate(groups):
        swatch = (
            f'<span style="display:inline-block;width:14px;height:14px;'
            f'background:{GROUP_COLOURS[label]};margin-right:6px;vertical-align:middle">'
            "</span>"
        )
        row = "back row" if label == 0 else "front row"
        items = "; ".join(
            f"{number}. {html.escape(text)}" for number, text in enumerate(objects, start=1)
        )
        rows.append(
            f'<div class="cc-drake-group" data-group="{label}">{swatch}<b>group {label}</b> '
            f"({GROUP_COLOUR_NAMES[label]} cubes, {row}): {html.escape(description)}"
            f'<div style="margin:1px 0 4px 20px;font-size:11px">{items}</div></div>'
        )
    return (
        '<div id="cc-drake-legend" style="position:fixed;top:8px;left:8px;z-index:10;'
        "max-width:38vw;background:rgba(255,255,255,0.88);padding:8px 10px;border-radius:6px;"
        'font:12px/1.3 sans-serif;color:#222">'
        f'<div style="font-size:14px;font-weight:bold">{html.escape(title)}</div>'
        f"<div>{html.escape(subtitle)}</div>{''.join(rows)}"
        f'<div style="color:#555;font-size:11px">{html.escape(note)}</div></div>'
    )


def add_legend(page: str, *, legend: str, title: str) -> str:
    """Puts ``legend`` right after ``<body>`` and ``title`` as the page title."""
    start = page.find("<body")
    if start < 0:
        raise ValueError("Meshcat's StaticHtml has no <body>: cannot add the legend")
    end = page.index(">", start) + 1
    page = page[:end] + "\n" + legend + page[end:]
    return page.replace("<title>Drake MeshCat</title>", f"<title>{html.escape(title)}</title>", 1)


def record_replay(
    meshcat, objects: ReplayObjects, rollout, *, offsets, slow_motion: float = DEFAULT_SLOW_MOTION
) -> DisplayScene:
    """Records the rollout into ``meshcat``'s animation (looping) and publishes it."""
    from pydrake.geometry import MeshcatAnimation

    from cc_drake.episode import FRAME_PERIOD

    if not (np.isfinite(slow_motion) and slow_motion > 0):
        raise ValueError(f"slow_motion = {slow_motion!r} is invalid: must be > 0")
    scene = DisplayScene(meshcat, objects.factors, objects.labels, offsets)
    robot, cube = _Frames(rollout, objects.factors)
    frames_per_second = 1.0 / (FRAME_PERIOD * slow_motion)
    meshcat.StartRecording(
        frames_per_second=frames_per_second, set_visualizations_while_recording=False
    )
    for frame in range(robot.shape[1]):
        scene.publish(frame / frames_per_second, robot[:, frame], cube[:, frame])
    meshcat.StopRecording()
    recording = meshcat.get_mutable_recording()
    recording.set_loop_mode(MeshcatAnimation.LoopMode.kLoopRepeat)
    recording.set_repetitions(1_000_000)
    meshcat.PublishRecording()
    return scene


def _Legend(run: SeedRun, scenario, objects: ReplayObjects, rollout, slow_motion: float):
    """``(title, legend html)`` of a replay."""
    from cc_drake.scenarios import varying_factors

    names = varying_factors(scenario) or list(FACTOR_NAMES)
    descriptions = group_descriptions(scenario)
    groups = [
        (
            descriptions[label],
            [
                _ObjectText(f, names)
                for f, group in zip(objects.factors, objects.labels, strict=True)
                if group == label
            ],
        )
        for label in (0, 1)
    ]
    scores = score_summary(run.test_scores()) if run.files.test_scores.is_file() else ""
    title = f"cc-drake replay: {scenario.name}, cell {run.cell}, seed {run.seed}"
    subtitle = (
        f"The best plan{f' (test {scores})' if scores else ''} on {len(objects.labels)} "
        f"test objects, left to right; slow motion x{slow_motion:g}, looping."
    )
    failed = [
        f"group {label} no. {int(np.sum(objects.labels[: i + 1] == label))}"
        for i, (label, reason) in enumerate(zip(objects.labels, rollout.failures, strict=True))
        if reason is not None
    ]
    note = objects.note + (
        f"; failed episodes, held at their last state: {', '.join(failed)}" if failed else ""
    )
    return title, legend_html(title=title, subtitle=subtitle, groups=groups, note=note)


def write_replay(
    result_dir: str | os.PathLike,
    *,
    out: str | os.PathLike,
    cell: str | None = None,
    seed: int | None = None,
    objects_per_group: int = 3,
    slow_motion: float = DEFAULT_SLOW_MOTION,
    meshcat=None,
    scene_config=None,
) -> Path:
    """Writes the HTML replay of one seed's best plan (see the module docstring).

    Args:
        result_dir: a results folder (``DIR/cells/<cell>/seed_<k>/...``).
        out: the HTML file to write (parent folders are created).
        cell, seed: which run (default: the first cell, its lowest seed).
        objects_per_group: K objects of each group (fewer if the test set has fewer).
        slow_motion: replay seconds per simulated second.
        meshcat: a ``pydrake.geometry.Meshcat`` to draw into (its ``/drake``
            tree and recording are replaced); default: a new one on localhost,
            whose server stops when it is garbage-collected.
        scene_config: the :class:`cc_drake.scene.SceneConfig` the run used
            (``None``: the defaults).
    Returns:
        ``out``.
    """
    from pydrake.geometry import Meshcat, MeshcatParams

    run = select_run(result_dir, cell=cell, seed=seed)
    objects, rollout = choose_objects(run, objects_per_group, run.best_plan(), scene_config)
    scenario = run.scenario()
    if meshcat is None:
        meshcat = Meshcat(MeshcatParams(host="localhost"))
    else:
        meshcat.Delete("/drake")
        meshcat.DeleteRecording()
    meshcat.SetProperty("/Grid", "visible", False)
    meshcat.SetProperty("/Axes", "visible", False)
    counts = [int(np.sum(objects.labels == group)) for group in (0, 1)]
    per_group = max(counts)
    grid = grid_offsets(per_group)
    offsets = np.concatenate([grid[: counts[0]], grid[per_group : per_group + counts[1]]])
    record_replay(meshcat, objects, rollout, offsets=offsets, slow_motion=slow_motion)
    meshcat.SetCameraPose(*camera_pose(per_group))
    title, legend = _Legend(run, scenario, objects, rollout, slow_motion)
    page = add_legend(meshcat.StaticHtml(), legend=legend, title=title)
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(page, encoding="utf-8")
    return out
