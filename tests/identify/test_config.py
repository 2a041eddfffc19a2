"""The identifier's config: the budget split between design and training, bad values."""

from importlib import resources

import pytest

from cc_drake.identify import IdentifyConfig, resolve_identify_config
from cc_drake.identify.config import PROFILES
from cc_drake.typed_yaml import load_typed


def test_equal_budget_split_between_design_and_training():
    random = resolve_identify_config(pushes=3, design="random", profile="default")
    cem = resolve_identify_config(pushes=3, design="cem", profile="default")
    assert random.budget == cem.budget == 900
    assert random.design_episodes == 0 and random.train_cubes == 300
    # three searches of 2 iterations x 3 plans on 12 objects, plus the best plan's rerun
    assert cem.searched_factors == ("mass", "size", "lateral_friction")
    assert cem.design_episodes == 3 * (2 * 3 * 12 + 12)
    assert cem.design_episodes + cem.pushes * cem.train_cubes <= cem.budget
    # 8 candidate plans on 32 pool cubes: about what the cem design spends
    info = resolve_identify_config(pushes=3, design="info", profile="default")
    assert (info.info_candidates, info.info_cubes, info.design_episodes) == (8, 32, 256)
    assert info.train_cubes == (900 - 256) // 3


@pytest.mark.parametrize(("fields", "named"), [
    ({"pushes": 0}, "pushes"), ({"pushes": 6}, "pushes"), ({"design": "grid"}, "design"),
    ({"design": "info", "info_candidates": 2}, "info_candidates"),
    ({"info_cubes": 5}, "info_cubes"),
    ({"estimator": "mdn"}, "estimator"), ({"seed": -1}, "seed"), ({"budget": 30}, "budget"),
])
def test_bad_values_refused_naming_the_field(fields, named):
    with pytest.raises(ValueError, match=named):
        IdentifyConfig(**fields)


def test_unknown_profile_and_round_trip():
    with pytest.raises(ValueError, match="profile 'huge'"):
        resolve_identify_config(profile="huge")
    config = resolve_identify_config(pushes=2, design="cem", profile="quick", seed=3)
    assert load_typed(config.to_yaml(), schema=IdentifyConfig) == config
    with pytest.raises(ValueError, match="extra: unknown key"):
        load_typed(config.to_yaml() + "extra: 1\n", schema=IdentifyConfig)


# The values of the profiles when they were a dict in identify/config.py.
BEFORE = {"quick": dict(budget=240, cem_plans=2, cem_iterations=1, cem_objects=2),
          "default": dict(budget=900, cem_plans=3, cem_iterations=2, cem_objects=3)}


@pytest.mark.parametrize("profile", PROFILES)
def test_the_profiles_are_data_with_the_values_the_code_had(profile):
    shipped = resources.files("cc_drake.identify") / "profiles"
    assert sorted(p.name for p in shipped.iterdir() if p.name.endswith(".yaml")) == sorted(
        f"{name}.yaml" for name in PROFILES)
    config = resolve_identify_config(pushes=2, design="cem", profile=profile, seed=4)
    assert {name: getattr(config, name) for name in BEFORE[profile]} == BEFORE[profile]
    assert (config.pushes, config.design, config.profile, config.seed) == (2, "cem", profile, 4)
    assert resolve_identify_config(profile=profile, budget=1000).budget == 1000
