"""Tests of CEM's settings (cc_drake.planners.cem.config)."""

import math

import pytest

from cc_drake.planners import CEMConfig


def test_defaults_are_the_paper_settings():
    config = CEMConfig()
    assert (config.n_plans, config.n_iterations, config.elite_fraction) == (5, 100, 0.4)
    assert config.plan_shape == (6, 9)
    assert config.n_elite == 2
    assert config.sampler == "gaussian"


@pytest.mark.parametrize(
    ("n_plans", "fraction", "n_elite"),
    [(2, 1.0, 2), (3, 1.0, 3), (5, 0.4, 2), (5, 0.5, 3), (10, 0.25, 3), (20, 0.1, 2)],
)
def test_elite_count_rounds_half_up_within_two_and_n_plans(n_plans, fraction, n_elite):
    assert CEMConfig(n_plans=n_plans, elite_fraction=fraction).n_elite == n_elite


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("n_plans", 1),
        ("n_plans", 2.5),
        ("n_iterations", 0),
        ("elite_fraction", 0.0),
        ("elite_fraction", 1.5),
        ("elite_fraction", math.nan),
        ("sampler", "normal"),
        ("smoothing", 0.0),
        ("smoothing", 1.1),
        ("init_std", 0.0),
        ("min_std", -0.1),
        ("min_std", 0.9),
        ("horizon", 0),
        ("action_dim", 0),
        ("seed", -1),
        ("seed", True),
    ],
)
def test_config_validation_names_the_field_and_value(field, value):
    with pytest.raises(ValueError, match=rf"CEMConfig\.{field} .*got {value!r}"):
        CEMConfig(**{field: value})
