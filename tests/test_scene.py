"""Each factor changes the cube's trajectory the way physics says (real simulations)."""

import gc
import weakref

import numpy as np
import pytest
from pydrake.multibody.plant import MultibodyPlantConfig

from cc_drake import Factors
from cc_drake.episode import CUBE_STATE_SIZE, start_height
from cc_drake.rollout import RolloutEngine
from cc_drake.scene import SceneConfig, Variation, cube_model_text
from cc_drake.scene.friction import bullet_lateral_pairs, drake_coefficients, drake_pair

CASES = {
    "light": Factors(mass=0.05),
    "heavy": Factors(mass=0.5),
    "slippery": Factors(lateral_friction=0.1),
    "grippy": Factors(lateral_friction=1.0),
    "small": Factors(size=0.05),
    "big": Factors(size=0.1),
    "moon": Factors(gravity=-2.0),
    "earth": Factors(),
}


@pytest.fixture(scope="module")
def pushed(push_plan):
    """name -> (198, 3) trajectory under the pushing plan."""
    with RolloutEngine(list(CASES.values()), backend="threads", workers=2) as engine:
        (result,) = engine.run(push_plan)
    assert result.num_failed == 0, result.failures
    return dict(zip(CASES, result.trajectories, strict=True))


def _travel(trajectory: np.ndarray) -> float:
    return float(np.linalg.norm(trajectory[-1, :2] - trajectory[0, :2]))


def test_a_light_cube_moves_farther_than_a_heavy_one(pushed):
    assert _travel(pushed["light"]) > 3 * _travel(pushed["heavy"])


def test_larger_lateral_friction_slides_less(pushed):
    assert _travel(pushed["slippery"]) > 1.5 * _travel(pushed["grippy"])


def test_cubes_start_where_the_original_starts_them(pushed):
    """The original starts every cube at the default cube's 0.0325 m: a small one drops
    to rest on the table; a big one starts resting (docs/fidelity.md)."""
    assert start_height(0.05) == 0.0325
    assert pushed["small"][0, 2] == pytest.approx(0.0325, abs=5e-4)
    assert pushed["small"][40, 2] == pytest.approx(0.025, abs=5e-4)
    assert pushed["big"][0, 2] == pytest.approx(0.05, abs=5e-4)


def test_weaker_gravity_changes_the_trajectory(pushed):
    assert np.abs(pushed["moon"] - pushed["earth"]).max() > 0.005


@pytest.mark.parametrize("mu", [0.0, 0.1, 0.55, 1.0, 3.0])
def test_friction_pairs_equal_bullets_products(mu):
    """Cube-stage and cube-finger 0.5 mu, finger-stage 0.25, as Bullet multiplies them."""
    c = drake_coefficients(mu)
    bullet = bullet_lateral_pairs(mu)
    assert bullet["cube_stage"] == pytest.approx(0.5 * mu)
    assert drake_pair(c.cube, c.stage) == pytest.approx(bullet["cube_stage"])
    assert drake_pair(c.cube, c.finger_cube) == pytest.approx(bullet["cube_finger"])
    assert drake_pair(c.finger_stage, c.stage) == pytest.approx(bullet["finger_stage"])


def test_the_scene_gives_each_pair_its_bullet_value():
    """Read back from the SceneGraph: each geometry's coefficient and the collision filters."""
    variation = Variation(Factors(lateral_friction=0.4))
    inspector = variation.scene_graph.model_inspector()
    expected = drake_coefficients(0.4)

    def mu(geometry_id):
        return inspector.GetProximityProperties(geometry_id).GetProperty(
            "material", "coulomb_friction").dynamic_friction()

    cube = variation.scene._ProximityIds(variation.cube)
    fingers = variation.scene._ProximityIds(variation.robot)
    assert [mu(g) for g in cube] == [pytest.approx(expected.cube)] * 15  # box + 14 spheres
    stage_copies = [g for g in fingers if inspector.GetName(g).endswith("::stage")]
    cube_copies = [g for g in fingers if g not in stage_copies]
    assert len(stage_copies) == len(cube_copies) == 9  # upper, middle, lower x 3 fingers
    assert [mu(g) for g in cube_copies] == [pytest.approx(expected.finger_cube)] * 9
    assert [mu(g) for g in stage_copies] == [pytest.approx(expected.finger_stage)] * 9
    assert inspector.CollisionFiltered(stage_copies[0], cube[0])
    assert not inspector.CollisionFiltered(cube_copies[0], cube[0])
    table = variation.scene._ProximityIds(variation.scene.stage)[0]
    assert inspector.CollisionFiltered(cube_copies[0], table)
    assert not inspector.CollisionFiltered(stage_copies[0], table)
    assert mu(table) == pytest.approx(expected.stage)


def test_factors_reach_the_context_and_the_model():
    factors = Factors(mass=0.1, size=0.06, lateral_friction=0.4, spinning_friction=0.2,
                      gravity=-3.0)
    variation = Variation(factors)
    plant_context = variation.plant.GetMyContextFromRoot(variation.context)
    assert variation.cube_body.get_mass(plant_context) == pytest.approx(0.1)
    assert variation.plant.gravity_field().gravity_vector()[2] == pytest.approx(-3.0)
    assert "0.06 0.06 0.06" in cube_model_text(size=0.06)
    # The default, C++ table model: the values are built into its "select" gain.
    select = variation.spinning_friction.GetSubsystemByName("select").D()
    f_z, w_z = CUBE_STATE_SIZE + 5, 9
    assert select[2, f_z] == pytest.approx(0.5 * 0.2)  # Bullet: the cube's 0.2 x the partner's 0.5
    time_step = variation.plant.time_step()
    assert select[0, w_z] * time_step == pytest.approx(0.1 * 0.06**2 / 6)
    per_contact = Variation(factors, SceneConfig(spinning_model="per_contact"))
    spin_context = per_contact.spinning_friction.GetMyContextFromRoot(per_contact.context)
    mu_stage, mu_finger, inertia = spin_context.get_numeric_parameter(0).value()
    assert mu_stage == pytest.approx(0.5 * 0.2)
    assert mu_finger == pytest.approx(0.5 * 0.2)
    assert inertia == pytest.approx(0.1 * 0.06**2 / 6)


def test_knot_by_knot_equals_the_whole_plan(push_plan):
    variation = Variation(Factors(mass=0.05))
    whole = variation.run(push_plan)
    variation.begin()
    for knot in range(6):
        variation.step_knot(knot, push_plan[knot])
    stepped = variation.episode()
    np.testing.assert_array_equal(whole.cube_states, stepped.cube_states)
    np.testing.assert_array_equal(whole.robot_states, stepped.robot_states)


def test_reset_gives_the_same_episode_again(push_plan, hold_plan):
    variation = Variation(Factors())
    first = variation.run(push_plan)
    variation.run(hold_plan)
    again = variation.run(push_plan)
    np.testing.assert_array_equal(first.cube_states, again.cube_states)


def test_scene_config_rejects_a_step_that_does_not_divide_the_frame():
    with pytest.raises(ValueError, match="must divide"):
        SceneConfig(plant=MultibodyPlantConfig(time_step=0.003))


def test_scene_config_rejects_unknown_models():
    with pytest.raises(ValueError, match="spinning_model = 'bullet' is unknown"):
        SceneConfig(spinning_model="bullet")
    with pytest.raises(ValueError, match="link_drag = 'viscous' is unknown"):
        SceneConfig(link_drag="viscous")


def test_the_default_step_is_the_time_step_studys_choice():
    assert SceneConfig().plant.time_step == pytest.approx(0.004)  # docs/time_step_study.md


def test_scene_config_pickles_for_process_and_ray_workers():
    import pickle

    config = SceneConfig(link_drag="none")
    config.plant.time_step = 0.001
    again = pickle.loads(pickle.dumps(config))
    assert (again.plant.time_step, again.link_drag) == (0.001, "none")
    assert again.plant.discrete_contact_approximation == "lagged"


def test_a_variation_is_freed_when_dropped():
    """Building variations in a loop must not grow memory (the sbi baseline builds
    thousands): on drake 1.51.1 a Python ``Diagram`` subclass was never freed. (The
    study options with Python systems, per-contact spinning friction and exact link
    drag, are still not freed: docs/rollout.md.)"""
    variation = Variation(Factors())
    variation.run(np.zeros((6, 9)))
    alive = [weakref.ref(x) for x in (variation.diagram, variation.scene.torque_law,
                                      variation.plant, variation.scene)]
    del variation
    gc.collect()
    assert [ref() is None for ref in alive] == [True] * len(alive)
