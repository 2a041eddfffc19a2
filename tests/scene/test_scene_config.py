"""SceneConfig is checked wherever it is made: the constructor, a field set, typed YAML."""

import pytest
from pydrake.common.yaml import yaml_dump_typed, yaml_load_typed

from cc_drake.scene import SceneConfig


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("spinning_model: bogus\n", "spinning_model = 'bogus' is unknown"),
        ("link_drag: viscous\n", "link_drag = 'viscous' is unknown"),
        ("plant:\n  time_step: 0.003\n", "plant.time_step = 0.003 must divide"),
        ("plant:\n  contact_model: bogus\n",
         "scene.plant.contact_model = 'bogus' is unknown to Drake"),
        ("plant:\n  discrete_contact_approximation: bogus\n",
         "scene.plant.discrete_contact_approximation = 'bogus' is unknown to Drake"),
    ],
)
def test_a_bad_value_from_typed_yaml_is_refused_naming_the_key(text, message):
    with pytest.raises(ValueError, match=message):
        yaml_load_typed(schema=SceneConfig, data=text)


def test_a_good_yaml_round_trips():
    config = yaml_load_typed(schema=SceneConfig,
                             data="spinning_model: per_contact\nplant:\n  time_step: 0.001\n")
    assert (config.spinning_model, config.plant.time_step) == ("per_contact", 0.001)
    assert yaml_dump_typed(yaml_load_typed(schema=SceneConfig,
                                           data=yaml_dump_typed(config))) == yaml_dump_typed(config)


def test_a_field_set_later_is_checked_and_the_old_value_kept():
    config = SceneConfig()
    with pytest.raises(ValueError, match="spinning_friction = 'no' must be true or false"):
        config.spinning_friction = "no"
    with pytest.raises(ValueError, match="plant must be a MultibodyPlantConfig"):
        SceneConfig(plant={"time_step": 0.002})
    assert config.spinning_friction is True
