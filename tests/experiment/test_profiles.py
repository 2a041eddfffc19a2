"""The profiles are data (``cc_drake/experiment/profiles/*.yaml``, Drake's typed YAML) and
hold the values the code held before they moved there; every config committed under
docs/ still loads."""

from importlib import resources
from pathlib import Path

import pytest

from cc_drake.experiment import PROFILES, load_config, profile_config
from cc_drake.planners.ppo.config import PPO_PRESETS, PPOConfig
from cc_drake.scoring import ScorerConfig

ROOT = Path(__file__).resolve().parents[2]
PROFILE_FOLDER = resources.files("cc_drake.experiment") / "profiles"


def test_every_profile_is_one_yaml_file_shipped_with_the_package():
    shipped = sorted(p.name for p in PROFILE_FOLDER.iterdir() if p.name.endswith(".yaml"))
    assert shipped == sorted(f"{name}.yaml" for name in PROFILES)
    # a non-editable install has them: pyproject.toml lists them as package data
    lines = (ROOT / "pyproject.toml").read_text().splitlines()
    assert any(line.startswith('"cc_drake.experiment" = [') and '"profiles/*.yaml"' in line
               for line in lines)


@pytest.mark.parametrize("profile", PROFILES)
def test_every_profile_loads_and_names_itself(profile):
    config = profile_config(profile, rq="rq3")
    assert (config.profile, config.rq) == (profile, "rq3")
    # PPO gets CEM's simulation budget, from the preset of the profile's PPO settings
    preset = PPO_PRESETS["paper" if profile == "paper" else "default"]
    assert config.ppo == PPOConfig.matching_cem(config.cem, preset)


# The values profile_config built in code before the profiles became data.
BEFORE = {
    "quick": dict(seeds=1, cem=(4, 4, 0.4, "gaussian"), objects=([5, 5], [5, 5], [5, 5]),
                  ppo=(16, 4), scorer=ScorerConfig()),
    "default": dict(seeds=3, cem=(5, 10, 0.4, "gaussian"),
                    objects=([10, 10], [10, 10], [10, 10]), ppo=(50, 5), scorer=ScorerConfig()),
    "paper": dict(seeds=5, cem=(5, 100, 0.4, "uniform"), objects=([5, 5], [5, 5], [10, 10]),
                  ppo=(500, 1), scorer=ScorerConfig.original()),
}


@pytest.mark.parametrize("profile", PROFILES)
def test_the_profiles_hold_the_values_the_code_had(profile):
    config, before = profile_config(profile), BEFORE[profile]
    cem = config.cem
    assert config.seeds == before["seeds"]
    assert (cem.n_plans, cem.n_iterations, cem.elite_fraction, cem.sampler) == before["cem"]
    assert (config.objects.fit, config.objects.eval, config.objects.test) == before["objects"]
    assert (config.ppo.n_iterations, config.ppo.episodes_per_update) == before["ppo"]
    assert config.scorer == before["scorer"]


def test_a_profile_is_a_fresh_config_each_time():
    first = profile_config("quick")
    first.cem.n_plans = 9
    assert profile_config("quick").cem.n_plans == 4


@pytest.mark.parametrize("path", sorted((ROOT / "docs").rglob("config.yaml")),
                         ids=lambda p: str(p.relative_to(ROOT)))
def test_every_committed_config_still_loads(path):
    """Results folders, plan trees, identifier builds and fidelity diagnostics (a scene
    section for `cc-drake fidelity --config`) each with its own reader."""
    from cc_drake.estimation.tree import read_tree_config
    from cc_drake.identify.build import read_config

    text = path.read_text()
    if text.startswith("rq:"):
        assert load_config(path).rq in path.parent.name
    elif text.startswith("scene:"):  # read as `cc-drake fidelity --config` reads it
        assert load_config(path).scene.plant.time_step > 0
    elif "depth:" in text:
        assert read_tree_config(path.parent).factor in path.parent.name
    else:
        config = read_config(path.parent)
        assert path.parent.name == f"{config.design}_k{config.pushes}_b{config.budget}"
