import math

import pytest

from cc_drake import FACTOR_NAMES, FACTOR_RANGES, Factors


def test_defaults_follow_the_spec():
    assert Factors().as_dict() == {
        "mass": 0.25,
        "size": 0.075,
        "lateral_friction": 1.0,
        "spinning_friction": 0.001,
        "gravity": -9.81,
    }


def test_every_full_range_end_is_valid():
    for name in FACTOR_NAMES:
        for value in FACTOR_RANGES[name]:
            assert getattr(Factors(**{name: value}), name) == value


@pytest.mark.parametrize(
    ("name", "value"),
    [
        ("mass", 0.0),
        ("mass", -1.0),
        ("mass", math.nan),
        ("size", 0.0),
        ("size", 0.5),
        ("lateral_friction", -0.1),
        ("spinning_friction", -1e-3),
        ("spinning_friction", math.inf),
        ("gravity", 0.0),
        ("gravity", 1.0),
        ("gravity", -100.0),
        ("mass", "heavy"),
        ("mass", True),
    ],
)
def test_invalid_values_name_the_factor_and_value(name, value):
    with pytest.raises(ValueError, match=rf"Factors: {name} = .* is invalid"):
        Factors(**{name: value})


def test_replace_validates_and_rejects_unknown_factors():
    assert Factors().replace(mass=0.1).mass == 0.1
    with pytest.raises(ValueError, match="mass"):
        Factors().replace(mass=-1.0)
    with pytest.raises(ValueError, match="unknown factor"):
        Factors().replace(colour=1.0)


def test_integers_become_floats_and_factors_are_hashable():
    factors = Factors(mass=1)
    assert isinstance(factors.mass, float)
    assert len({factors, Factors(mass=1.0)}) == 1
