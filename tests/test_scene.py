"""Each factor changes the cube's trajectory the way physics says (real simulations)."""

import numpy as np
import pytest
from pydrake.multibody.plant import MultibodyPlantConfig

from cc_drake import Factors
from cc_drake.rollout import RolloutEngine
from cc_drake.scene import SceneConfig, Variation, cube_friction, cube_model_text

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


def test_a_bigger_cube_starts_higher(pushed):
    assert pushed["small"][0, 2] == pytest.approx(0.025, abs=5e-4)
    assert pushed["big"][0, 2] == pytest.approx(0.05, abs=5e-4)


def test_weaker_gravity_changes_the_trajectory(pushed):
    assert np.abs(pushed["moon"] - pushed["earth"]).max() > 0.005


def test_friction_pairs_combine_to_the_factor():
    for mu in (0.0, 0.1, 0.55, 1.0):
        mu_c = cube_friction(mu)
        combined = 0.0 if mu == 0 else 2 * mu_c * 1.0 / (mu_c + 1.0)
        assert combined == pytest.approx(mu)
    with pytest.raises(ValueError, match="lateral_friction = 2.5"):
        cube_friction(2.5)


def test_factors_reach_the_context_and_the_model():
    factors = Factors(mass=0.1, size=0.06, lateral_friction=0.4, spinning_friction=0.2,
                      gravity=-3.0)
    variation = Variation(factors)
    plant_context = variation.plant.GetMyContextFromRoot(variation.context)
    assert variation.cube_body.get_mass(plant_context) == pytest.approx(0.1)
    assert variation.plant.gravity_field().gravity_vector()[2] == pytest.approx(-3.0)
    assert "0.06 0.06 0.06" in cube_model_text(size=0.06, friction=cube_friction(0.4))
    spin_context = variation.spinning_friction.GetMyContextFromRoot(variation.context)
    mu_spin, inertia = spin_context.get_numeric_parameter(0).value()
    assert mu_spin == pytest.approx(0.2)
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
