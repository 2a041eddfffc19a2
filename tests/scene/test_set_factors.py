"""A variation given another cube in place runs the episodes of one built for it."""

import dataclasses

import numpy as np
import pytest

from cc_drake import Factors
from cc_drake.scene import SceneConfig, Variation

PLAN = np.random.default_rng(3).uniform(-1, 1, (6, 9))
OTHER = Factors(mass=0.4, size=0.06, lateral_friction=0.5, spinning_friction=0.05, gravity=-5.0)


@pytest.fixture(scope="module")
def used():
    """A default-cube variation that has already run a plan."""
    variation = Variation(Factors())
    variation.run(PLAN)
    return variation


@pytest.mark.parametrize("field", ["mass", "size", "lateral_friction", "spinning_friction",
                                   "gravity"])
def test_each_factor_set_in_place_equals_a_new_build(used, field):
    """Bitwise: each factor alone (the size one also checks that the cube's collision
    filters survive ChangeShape, which drake 1.51 drops in a Context)."""
    factors = dataclasses.replace(Factors(), **{field: getattr(OTHER, field)})
    used.set_factors(factors)
    assert used.factors == factors
    assert np.array_equal(used.run(PLAN).cube_states, Variation(factors).run(PLAN).cube_states)


def test_back_to_the_first_cube_gives_its_episode_again(used):
    used.set_factors(OTHER)
    used.run(PLAN)
    used.set_factors(Factors())
    assert np.array_equal(used.run(PLAN).robot_states, Variation(Factors()).run(PLAN).robot_states)


@pytest.mark.slow
@pytest.mark.parametrize(("contact", "spinning"), [("hydroelastic", "per_contact"),
                                                   ("point", "table")])
def test_set_factors_in_the_other_contact_models(contact, spinning):
    config = SceneConfig(cube_contact=contact, spinning_model=spinning)
    variation = Variation(Factors(), config)
    variation.run(PLAN)
    variation.set_factors(OTHER)
    assert np.array_equal(variation.run(PLAN).cube_states,
                          Variation(OTHER, config).run(PLAN).cube_states)


def test_set_factors_refuses_what_is_not_factors(used):
    with pytest.raises(TypeError, match="cc_drake.Factors"):
        used.set_factors({"mass": 0.1})
