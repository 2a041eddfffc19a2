"""Each contact choice of the scene, loaded by a pose that uses it."""

import numpy as np
import pytest

from cc_drake.factors import Factors
from cc_drake.scene import SceneConfig, Variation
from cc_drake.scene.diagram import CUBE_FACE_PROUD

RESTING = Factors(mass=0.1, size=0.065)


def _resting_contacts(config: SceneConfig, factors=RESTING):
    """The cube after 0.3 s on the table with the fingers away: (z, contact results)."""
    from cc_drake.episode import JOINT_HIGH, JOINT_LOW, START_POSITIONS

    hold = np.tile(2.0 * (START_POSITIONS - JOINT_LOW) / (JOINT_HIGH - JOINT_LOW) - 1.0, (6, 1))
    variation = Variation(factors, config)
    variation.begin()
    variation.plan_source.set_plan(hold)
    variation.simulator.AdvanceTo(0.3)
    plant_context = variation.plant.GetMyContextFromRoot(variation.context)
    results = variation.plant.get_contact_results_output_port().Eval(plant_context)
    return variation, variation.current_cube_state()[6], results


def _names(variation, results) -> list[tuple[str, str]]:
    inspector = variation.scene_graph.model_inspector()
    pairs = []
    for i in range(results.num_point_pair_contacts()):
        info = results.point_pair_contact_info(i).point_pair()
        pairs.append((inspector.GetName(info.id_A), inspector.GetName(info.id_B)))
    return pairs


def test_the_default_cube_rests_on_its_spheres_by_point_contact():
    variation, z, results = _resting_contacts(SceneConfig())
    assert results.num_hydroelastic_contacts() == 0
    names = [name for pair in _names(variation, results) for name in pair]
    spheres = [name for name in names if "cube_sphere_" in name]
    assert spheres and not any(name.endswith("cube_collision") for name in names)
    # Bottom face centre (index 12: -z) carries the cube, with the bottom corners.
    assert any(name.endswith("cube_sphere_12") for name in spheres)
    assert z == pytest.approx(0.0325 + CUBE_FACE_PROUD, abs=5e-6)


@pytest.mark.parametrize("factors", [Factors(mass=0.01), Factors(mass=0.5, gravity=-11.5),
                                     Factors(mass=0.1, gravity=-1.0), Factors(size=0.1)])
@pytest.mark.parametrize("stiffness", [1500.0, 500.0])
def test_a_resting_cube_sits_at_one_height_whatever_its_weight(factors, stiffness):
    """The soft spheres stand out by the cube's own resting sink: no weight (mass x
    gravity) shows in the height of a cube that nothing touches, as in the original."""
    _, z, _ = _resting_contacts(SceneConfig(cube_stiffness=stiffness), factors)
    assert z - factors.size / 2 == pytest.approx(CUBE_FACE_PROUD, abs=5e-6)


def test_the_hydroelastic_cube_rests_on_a_pressure_patch():
    _, z, results = _resting_contacts(SceneConfig(cube_contact="hydroelastic"))
    assert results.num_hydroelastic_contacts() >= 1
    assert z == pytest.approx(0.0325, abs=1e-4)


def test_the_point_cube_rests_on_the_box_itself():
    variation, z, results = _resting_contacts(SceneConfig(cube_contact="point"))
    names = [name for pair in _names(variation, results) for name in pair]
    assert any(name.endswith("cube_collision") for name in names)
    assert results.num_hydroelastic_contacts() == 0


def test_finger_stage_copies_follow_the_choice():
    def copies(choice):
        variation = Variation(Factors(), SceneConfig(finger_stage=choice))
        inspector = variation.scene_graph.model_inspector()
        return sorted(inspector.GetName(g) for g in inspector.GetAllGeometryIds()
                      if inspector.GetName(g).endswith("::stage"))

    assert len(copies("hulls")) == 9
    lower = copies("lower")
    assert len(lower) == 3 and all("_lower_" in name for name in lower)
    assert copies("none") == []


@pytest.mark.parametrize("field, value, message", [
    ("cube_contact", "mesh", "cube_contact = 'mesh' is unknown"),
    ("finger_stage", "tips", "finger_stage = 'tips' is unknown"),
    ("cube_stiffness", 0.0, "cube_stiffness = 0.0 must be"),
])
def test_bad_contact_settings_are_refused(field, value, message):
    with pytest.raises(ValueError, match=message):
        SceneConfig(**{field: value})
