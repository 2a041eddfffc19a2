"""The identifier's config: the budget split between design and training, bad values."""

import pytest

from cc_drake.identify import IdentifyConfig, resolve_identify_config


def test_equal_budget_split_between_design_and_training():
    random = resolve_identify_config(pushes=3, design="random", profile="default")
    cem = resolve_identify_config(pushes=3, design="cem", profile="default")
    assert random.budget == cem.budget == 900
    assert random.design_episodes == 0 and random.train_cubes == 300
    # three searches of 2 iterations x 3 plans on 12 objects, plus the best plan's rerun
    assert cem.searched_factors == ("mass", "size", "lateral_friction")
    assert cem.design_episodes == 3 * (2 * 3 * 12 + 12)
    assert cem.design_episodes + cem.pushes * cem.train_cubes <= cem.budget


@pytest.mark.parametrize(("fields", "named"), [
    ({"pushes": 0}, "pushes"), ({"pushes": 6}, "pushes"), ({"design": "info"}, "design"),
    ({"estimator": "mdn"}, "estimator"), ({"seed": -1}, "seed"), ({"budget": 30}, "budget"),
])
def test_bad_values_refused_naming_the_field(fields, named):
    with pytest.raises(ValueError, match=named):
        IdentifyConfig(**fields)


def test_unknown_profile_and_round_trip():
    with pytest.raises(ValueError, match="profile 'huge'"):
        resolve_identify_config(profile="huge")
    config = resolve_identify_config(pushes=2, design="cem", profile="quick", seed=3)
    assert IdentifyConfig.from_dict(config.to_dict()) == config
    with pytest.raises(ValueError, match="unknown field"):
        IdentifyConfig.from_dict({**config.to_dict(), "extra": 1})
