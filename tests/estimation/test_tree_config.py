"""A tree's config is Drake's typed YAML with the scene in it: a resumed build refuses
another scene, naming it, and the tree's episodes are simulated in its own scene
(the synthetic simulator)."""

import pytest
import yaml
from pydrake.common.yaml import yaml_dump_typed

import cc_drake.rollout
from cc_drake.estimation import (
    PlanTree,
    TreeConfig,
    build_tree,
    read_tree_config,
    resolve_tree_config,
)
from cc_drake.estimation.synthetic import SyntheticEngines
from cc_drake.factors import Factors
from cc_drake.scene import SceneConfig
from cc_drake.typed_yaml import load_typed


def _config(**changes):
    return resolve_tree_config(factor="mass", depth=1, profile="quick", n_iterations=1,
                               n_plans=2, objects=2, references=0, **changes)


def _scene(time_step):
    scene = SceneConfig()
    scene.plant.time_step = time_step
    scene.validate()
    return scene


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    out = tmp_path_factory.mktemp("tree")
    return build_tree(config=_config(), out=out, engines=SyntheticEngines("mass"), quiet=True)


def test_the_config_round_trips_through_drakes_typed_yaml(built, tmp_path):
    saved = (built.directory / "config.yaml").read_text()
    assert yaml.safe_load(saved)["scene"]["plant"]["time_step"] == SceneConfig().plant.time_step
    assert read_tree_config(built.directory).to_yaml() == saved == _config().to_yaml()
    config = _config(nuisance={"size": (0.06, 0.08)}, interval=(0.1, 0.3),
                     scene=_scene(0.002))
    again = load_typed(config.to_yaml(), schema=TreeConfig)
    assert (again.interval, again.nuisance) == ([0.1, 0.3], {"size": [0.06, 0.08]})
    assert again.scene.plant.time_step == 0.002 and again.to_dict() == config.to_dict()


def test_the_profiles_scene_is_the_default_and_a_given_scene_is_copied():
    assert yaml_dump_typed(_config().scene) == yaml_dump_typed(SceneConfig())
    scene = _scene(0.002)
    config = _config(scene=scene)
    scene.plant.time_step = 0.001
    assert config.scene.plant.time_step == 0.002


def test_a_resumed_build_in_another_scene_is_refused_naming_it(built):
    before = (built.directory / "config.yaml").read_text()
    with pytest.raises(ValueError, match=r"different config \(scene\.plant\.time_step: "
                                         r"0\.004 \(folder\) vs 0\.002 \(now\)\)"):
        build_tree(config=_config(scene=_scene(0.002)), out=built.directory,
                   engines=SyntheticEngines("mass"), quiet=True)
    assert (built.directory / "config.yaml").read_text() == before


def test_a_folder_without_a_recorded_scene_loads_but_is_not_resumed(built, tmp_path):
    import shutil

    legacy = tmp_path / "legacy"
    shutil.copytree(built.directory, legacy)
    data = yaml.safe_load((legacy / "config.yaml").read_text())
    del data["scene"]
    (legacy / "config.yaml").write_text(yaml.safe_dump(data, sort_keys=False))
    assert PlanTree.load(legacy).config.to_dict() == _config().to_dict()  # default scene
    with pytest.raises(ValueError, match=r"scene: not recorded \(folder: built before trees "
                                         r"recorded their scene\)"):
        build_tree(config=_config(), out=legacy, engines=SyntheticEngines("mass"), quiet=True)


def test_the_default_engines_simulate_in_the_trees_scene(built, tmp_path, monkeypatch):
    """build_tree and PlanTree.estimate without engines: Drake's engine, the tree's scene."""
    scenes = []

    def engine(factor_sets, *, backend, workers, config):
        scenes.append(yaml_dump_typed(config))
        return SyntheticEngines("mass")(factor_sets)

    monkeypatch.setattr(cc_drake.rollout, "RolloutEngine", engine)
    config = _config(scene=_scene(0.002))
    tree = build_tree(config=config, out=tmp_path / "tree", quiet=True)
    tree.estimate(Factors(mass=0.3))
    PlanTree.load(tmp_path / "tree").estimate(Factors(mass=0.3))
    assert scenes and set(scenes) == {yaml_dump_typed(config.scene)}
