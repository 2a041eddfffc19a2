"""Tests of PPO's settings and presets (cc_drake.planners.ppo.config): plain data, no torch."""

import subprocess
import sys

import pytest

from cc_drake.planners import CEMConfig, PPOConfig
from cc_drake.planners.ppo.config import PPO_PRESETS, ppo_preset


def test_importing_the_config_imports_neither_torch_nor_pydrake():
    code = ("import sys; from cc_drake.planners import PPOConfig, PPO_PRESETS, ppo_preset; "
            "PPOConfig(); print(sorted(m for m in ('torch', 'pydrake', 'stable_baselines3') "
            "if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_paper_preset_is_the_paper_and_default_the_learning_configuration():
    kwargs = PPO_PRESETS["paper"].sb3_kwargs()
    assert PPO_PRESETS["paper"].n_iterations == 500 and PPO_PRESETS["paper"].n_updates == 500
    assert (kwargs["gamma"], kwargs["ent_coef"], kwargs["learning_rate"]) == (0.9995, 0.0, 5e-5)
    assert (kwargs["vf_coef"], kwargs["max_grad_norm"], kwargs["n_epochs"]) == (0.5, 10.0, 4)
    assert kwargs["policy_kwargs"] == {"net_arch": {"pi": [256, 128], "vf": [256, 128]},
                                       "log_std_init": 0.0}  # SB3's std 1
    assert (kwargs["n_steps"], kwargs["batch_size"], kwargs["normalize_advantage"]) == (6, 6, False)
    assert (PPO_PRESETS["paper"].observation, PPO_PRESETS["paper"].report) == ("batch", "policy")
    default = PPO_PRESETS["default"]
    assert default == PPOConfig()
    assert (default.n_iterations, default.episodes_per_update, default.n_updates) == (50, 5, 10)
    assert default.sb3_kwargs()["n_steps"] == 30 and default.sb3_kwargs()["normalize_advantage"]
    assert (default.observation, default.report) == ("knot", "best")


def test_presets_are_copied_and_matching_cem_sets_the_budget_and_seed():
    copy = ppo_preset("default")
    copy.net_arch.append(7)
    assert PPO_PRESETS["default"].net_arch == [256, 128]
    matched = PPOConfig.matching_cem(CEMConfig(n_plans=5, n_iterations=100, seed=3),
                                     PPO_PRESETS["paper"])
    assert (matched.n_iterations, matched.seed, matched.learning_rate) == (500, 3, 5e-5)


@pytest.mark.parametrize("preset", ["paper", "default"])
def test_round_trips_through_drakes_typed_yaml(preset):
    from pydrake.common.yaml import yaml_dump_typed, yaml_load_typed

    config = ppo_preset(preset, seed=17)
    loaded = yaml_load_typed(schema=PPOConfig, data=yaml_dump_typed(config))
    loaded.validate()
    assert loaded == config and isinstance(loaded.net_arch, list)


@pytest.mark.parametrize(("field", "value", "message"), [
    ("learning_rate", -1, "PPOConfig.learning_rate must be > 0, got -1"),
    ("learning_rate", 0.0, "PPOConfig.learning_rate must be > 0, got 0.0"),
    ("learning_rate", float("nan"), "PPOConfig.learning_rate must be a finite number, got nan"),
    ("learning_rate", "fast", "PPOConfig.learning_rate must be a finite number, got 'fast'"),
    ("ent_coef", -0.1, "PPOConfig.ent_coef must be >= 0, got -0.1"),
    ("n_iterations", 0, "PPOConfig.n_iterations must be an int >= 1, got 0"),
    ("n_iterations", 7, "PPOConfig.n_iterations must be a multiple of episodes_per_update"),
    ("gamma", 1.5, "PPOConfig.gamma must be in (0, 1]"),
    ("net_arch", [], "PPOConfig.net_arch must be a non-empty list"),
    ("net_arch", (64, 64), "PPOConfig.net_arch must be a non-empty list"),
    ("observation", "pixels", "PPOConfig.observation must be one of batch, knot"),
    ("report", "last", "PPOConfig.report must be one of policy, best"),
    ("normalize_advantage", 1, "PPOConfig.normalize_advantage must be a bool"),
    ("seed", -1, "PPOConfig.seed must be an int >= 0"),
])
def test_bad_values_are_refused_naming_the_field(field, value, message):
    with pytest.raises(ValueError, match=f"^{message.replace('(', '.').replace(')', '.')}"):
        PPOConfig(**{field: value})
    config = PPOConfig()  # as yaml_load_typed does: fields set after construction
    setattr(config, field, value)
    with pytest.raises(ValueError, match=f"PPOConfig.{field} must be"):
        config.validate()
