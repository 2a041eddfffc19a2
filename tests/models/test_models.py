"""The SDF models load (with the package and with a plain Parser) and match docs/design.md#scene."""

import numpy as np
import pytest
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlantConfig
from pydrake.systems.framework import DiagramBuilder

from cc_drake.episode import START_POSITIONS
from cc_drake.models import (
    CUBE_URL,
    STAGE_URL,
    TRIFINGER_URL,
    configure_parser,
    model_path,
)

# docs/design.md#scene: fingertip centres at q = [0, pi/4, -pi/4] per finger.
EXPECTED_TIPS = {
    "finger_0": (-0.0595, 0.1586, 0.0559),
    "finger_120": (0.1671, -0.0278, 0.0559),
    "finger_240": (-0.1077, -0.1308, 0.0559),
}


def _plant(load):
    builder = DiagramBuilder()
    plant, _ = AddMultibodyPlant(MultibodyPlantConfig(time_step=0.004), builder)
    instances = load(Parser(plant))
    plant.Finalize()
    return plant, instances


def test_package_urls_load_and_tips_are_where_the_spec_says():
    def load(parser):
        configure_parser(parser)
        return [parser.AddModels(url=url)[0] for url in (TRIFINGER_URL, STAGE_URL, CUBE_URL)]

    plant, (robot, _, cube) = _plant(load)
    assert plant.num_actuators() == 9
    assert plant.num_positions(robot) == 9 and plant.num_positions(cube) == 7
    names = [plant.get_joint_actuator(i).name() for i in plant.GetJointActuatorIndices(robot)]
    assert names == [
        f"finger_{f}_{j}" for f in (0, 120, 240) for j in ("upper", "middle", "lower")
    ]
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, robot, START_POSITIONS)
    for finger, expected in EXPECTED_TIPS.items():
        p_WTip = plant.GetBodyByName(f"{finger}_tip_link").EvalPoseInWorld(context).translation()
        np.testing.assert_allclose(p_WTip, expected, atol=2e-3)


def test_files_load_with_a_plain_parser():
    def load(parser):
        return [parser.AddModels(str(model_path(name)))[0]
                for name in ("trifinger_edu.sdf", "stage.sdf", "cube.sdf")]

    plant, _ = _plant(load)
    cube = plant.GetBodyByName("cube")
    assert cube.default_mass() == pytest.approx(0.25)
    assert cube.is_floating_base_body()


def test_effort_limits_come_from_the_sdf_and_the_torque_law_replaces_the_pd():
    def load(parser):
        configure_parser(parser)
        return parser.AddModels(url=TRIFINGER_URL)

    plant, _ = _plant(load)
    for index in plant.GetJointActuatorIndices():
        actuator = plant.get_joint_actuator(index)
        assert actuator.effort_limit() == pytest.approx(0.36)
        assert not actuator.has_controller()  # cc_drake.systems.torque_law instead


def test_link_inertias_are_bullets():
    """Bullet computes the link inertias from the collision shapes (read with pybullet's
    getDynamicsInfo); ours are those, not the URDF's."""
    def load(parser):
        configure_parser(parser)
        return parser.AddModels(url=TRIFINGER_URL)

    plant, _ = _plant(load)
    principal = {"upper": [9.43e-05, 5.7442e-04, 6.0436e-04],
                 "middle": [9.279e-05, 5.6358e-04, 5.9349e-04],
                 "lower": [4.94e-06, 9.385e-05, 9.482e-05]}
    for link, expected in principal.items():
        inertia = plant.GetBodyByName(f"finger_0_{link}_link").default_rotational_inertia()
        com = plant.GetBodyByName(f"finger_0_{link}_link").default_com()
        about_com = inertia.ShiftToCenterOfMass(
            plant.GetBodyByName(f"finger_0_{link}_link").default_mass(), com)
        np.testing.assert_allclose(np.sort(about_com.CalcPrincipalMomentsOfInertia()),
                                   expected, rtol=2e-3)


def test_unknown_model_is_a_clear_error():
    with pytest.raises(FileNotFoundError, match="no model 'table.sdf'"):
        model_path("table.sdf")
