"""The scene in a user's own diagram: default Context, own models, Drake's visualizers."""

import numpy as np
import pytest
from pydrake.geometry import Meshcat, MeshcatVisualizer, MeshcatVisualizerParams, Role
from pydrake.multibody.meshcat import ContactVisualizer
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource
from pydrake.visualization import AddDefaultVisualization

from cc_drake import Factors
from cc_drake.episode import START_POSITIONS, start_height
from cc_drake.scene import SceneConfig, add_cube_scene
from cc_drake.scene.diagram import CUBE_FACE_PROUD
from cc_drake.scene.friction import spinning_pairs

OBSTACLE = """<?xml version="1.0"?>
<sdf version="1.9">
  <model name="obstacle">
    <pose>0.12 0 0.04 0 0 0</pose>
    <link name="obstacle">
      <inertial><mass>0.1</mass>
        <inertia><ixx>1e-4</ixx><iyy>1e-4</iyy><izz>1e-4</izz>
                 <ixy>0</ixy><ixz>0</ixz><iyz>0</iyz></inertia></inertial>
      <collision name="box"><geometry><box><size>0.04 0.04 0.04</size></box></geometry>
      </collision>
      <visual name="box"><geometry><box><size>0.04 0.04 0.04</size></box></geometry></visual>
    </link>
  </model>
</sdf>
"""
"""A user's own free box, 4 cm, starting 2 cm above the table beside the cube."""


def _Holding(builder, scene):
    """Feeds the start pose to the scene's joint targets (the fingers hold still)."""
    source = builder.AddSystem(ConstantVectorSource(START_POSITIONS))
    builder.Connect(source.get_output_port(), scene.GetInputPort("joint_targets"))


def _Cube(scene, root_context) -> tuple[float, np.ndarray]:
    plant_context = scene.plant.GetMyContextFromRoot(root_context)
    mass = scene.cube_body.get_mass(plant_context)
    return mass, scene.plant.GetPositions(plant_context, scene.cube)


@pytest.mark.parametrize("model", ["table", "per_contact"])
def test_the_default_context_simulates_the_variation(model):
    """Nothing to call: the factors and the start pose are the plant's defaults."""
    factors = Factors(mass=0.1, size=0.06, lateral_friction=0.4, spinning_friction=0.2)
    builder = DiagramBuilder()
    scene = add_cube_scene(builder, factors, SceneConfig(spinning_model=model))
    _Holding(builder, scene)
    simulator = Simulator(builder.Build())
    context = simulator.get_context()
    mass, q_cube = _Cube(scene, context)
    assert mass == pytest.approx(0.1)
    inertia = scene.cube_body.CalcSpatialInertiaInBodyFrame(
        scene.plant.GetMyContextFromRoot(context)).CalcRotationalInertia()
    np.testing.assert_allclose(inertia.get_moments(), [0.1 * 0.06**2 / 6] * 3)
    np.testing.assert_allclose(q_cube, [1, 0, 0, 0, 0, 0, scene.StartHeight()])
    assert scene.StartHeight() == pytest.approx(start_height(0.06) + CUBE_FACE_PROUD)
    np.testing.assert_allclose(
        scene.plant.GetPositions(scene.plant.GetMyContextFromRoot(context), scene.robot),
        START_POSITIONS)
    if model == "per_contact":
        pairs = spinning_pairs(lateral_friction=0.4, spinning_friction=0.2)
        parameters = scene.spinning_friction.GetMyContextFromRoot(context)
        np.testing.assert_allclose(parameters.get_numeric_parameter(0).value(),
                                   [pairs["cube_stage"], pairs["cube_finger"], 0.1 * 0.06**2 / 6])
    simulator.AdvanceTo(0.2)
    # The 6 cm cube dropped from 3.25 cm onto the table and rests there.
    assert _Cube(scene, context)[1][6] == pytest.approx(0.03, abs=5e-4)


def test_set_factors_in_a_users_diagram_with_its_own_model_equals_a_new_build():
    """A user's scene with an own model, given another cube on its new Context: the
    state after 0.3 s (the cube resting, the user's box fallen beside it) is bitwise
    that of a diagram built for the new cube. (SetFactors leaves the user's own model
    where it is: after a run, put it back yourself.)"""
    other = Factors(mass=0.4, size=0.06, lateral_friction=0.5, gravity=-5.0)

    def run(factors, then=None):
        builder = DiagramBuilder()
        scene = add_cube_scene(builder, factors, prefinalize=lambda parser:
                               parser.AddModelsFromString(OBSTACLE, "sdf"))
        _Holding(builder, scene)
        simulator = Simulator(builder.Build())
        if then is not None:
            scene.SetFactors(simulator.get_mutable_context(), then)
        simulator.AdvanceTo(0.3)
        plant_context = scene.plant.GetMyContextFromRoot(simulator.get_context())
        return scene, scene.plant.GetPositionsAndVelocities(plant_context)

    scene, changed = run(Factors(), then=other)
    assert scene.factors == other
    assert np.array_equal(changed, run(other)[1])


def test_a_users_model_is_added_before_finalize_and_touches_each_finger_link_once():
    added = []

    def add_obstacle(parser):
        added.extend(parser.AddModelsFromString(OBSTACLE, "sdf"))
        added.append(parser.builder().AddSystem(ConstantVectorSource([0.0])))
        added[-1].set_name("my_source")

    builder = DiagramBuilder()
    scene = add_cube_scene(builder, Factors(), name="mine", prefinalize=add_obstacle)
    _Holding(builder, scene)
    diagram = builder.Build()
    plant, inspector = scene.plant, scene.scene_graph.model_inspector()
    assert plant.is_finalized() and plant.GetModelInstanceName(added[0]) == "obstacle"
    # The scene's systems are prefixed with the name; the user's own keep theirs.
    assert {"mine.plant", "mine.scene_graph", "mine.torque_law", "my_source"} <= {
        s.get_name() for s in diagram.GetSystems()}
    (box,) = inspector.GetGeometries(
        plant.GetBodyFrameIdOrThrow(plant.GetBodyByName("obstacle").index()), Role.kProximity)
    upper = plant.GetBodyFrameIdOrThrow(plant.GetBodyByName("finger_0_upper_link").index())
    copies = inspector.GetGeometries(upper, Role.kProximity)
    stage_copies = [g for g in copies if inspector.GetName(g).endswith("::stage")]
    cube_copies = [g for g in copies if g not in stage_copies]
    assert len(stage_copies) == len(cube_copies) == 1
    assert not inspector.CollisionFiltered(box, stage_copies[0])
    assert inspector.CollisionFiltered(box, cube_copies[0])
    simulator = Simulator(diagram)
    simulator.AdvanceTo(0.3)
    plant_context = plant.GetMyContextFromRoot(simulator.get_context())
    p_WO = plant.GetPositions(plant_context, added[0])[4:]
    # Fell onto the table (a box of Drake's default point-contact stiffness at the 4 ms
    # step settles ~1 mm low and slides ~1 mm).
    assert p_WO == pytest.approx([0.12, 0.0, 0.02], abs=2e-3)


def test_drakes_default_visualization_meshcat_and_contact_visualizers_attach():
    meshcat = Meshcat()  # localhost only: works offline
    builder = DiagramBuilder()
    scene = add_cube_scene(builder, Factors(mass=0.1))
    _Holding(builder, scene)
    AddDefaultVisualization(builder, meshcat=meshcat)
    MeshcatVisualizer.AddToBuilder(builder, scene.GetOutputPort("query_object"), meshcat,
                                   MeshcatVisualizerParams(prefix="mine"))
    ContactVisualizer.AddToBuilder(builder, scene.plant, meshcat)
    simulator = Simulator(builder.Build())
    simulator.AdvanceTo(0.05)
    for path in ("/drake/illustration/cube/cube", "/drake/illustration/trifinger",
                 "/drake/proximity/cube/cube", "/drake/mine/cube/cube", "/drake/contact_forces"):
        assert meshcat.HasPath(path), path


def test_a_second_scene_needs_a_name_and_two_named_scenes_run():
    builder = DiagramBuilder()
    first = add_cube_scene(builder, Factors(mass=0.05))
    with pytest.raises(ValueError, match="already has a system named 'plant'.*name="):
        add_cube_scene(builder, Factors(mass=0.5))
    second = add_cube_scene(builder, Factors(mass=0.5), name="heavy")
    for scene in (first, second):
        _Holding(builder, scene)
    simulator = Simulator(builder.Build())
    simulator.AdvanceTo(0.02)
    masses = [_Cube(scene, simulator.get_context())[0] for scene in (first, second)]
    assert masses == [pytest.approx(0.05), pytest.approx(0.5)]
    assert second.plant.get_name() == "heavy.plant"


def test_bad_arguments_are_refused_before_anything_is_added():
    builder = DiagramBuilder()
    with pytest.raises(TypeError, match="factors must be a cc_drake.Factors"):
        add_cube_scene(builder, {"mass": 0.1})
    config = SceneConfig()
    config.plant.time_step = 0.003  # changed in place: caught when the scene is built
    with pytest.raises(ValueError, match=r"plant.time_step = 0.003 must divide"):
        add_cube_scene(builder, Factors(), config)
    with pytest.raises(ValueError, match="name = '' is invalid"):
        add_cube_scene(builder, Factors(), name="")
    with pytest.raises(TypeError, match="prefinalize must be callable"):
        add_cube_scene(builder, Factors(), prefinalize="wall.sdf")
    assert builder.GetSystems() == []
    scene = add_cube_scene(builder, Factors())
    with pytest.raises(ValueError, match="no output port 'cube_pose'.*cube_state"):
        scene.GetOutputPort("cube_pose")
