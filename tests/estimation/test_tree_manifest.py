"""A tree folder checks itself: node manifests, damaged nodes rebuilt to the same node,
a damaged tree refused on load, one build per folder (the synthetic simulator)."""

import shutil

import numpy as np
import pytest

from cc_drake.estimation import PlanTree, build_tree, node_ids, resolve_tree_config
from cc_drake.estimation.synthetic import SyntheticEngines
from cc_drake.experiment.lock import FolderInUse, FolderLock
from cc_drake.experiment.manifest import check_manifest, verify_folder

NODE_ARRAYS = ("plan.npy", "references.npy", "reference_factors.npy", "reference_labels.npy")


def _config():
    return resolve_tree_config(factor="mass", depth=2, profile="quick", n_iterations=2,
                               n_plans=3, objects=3, references=2)


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    out = tmp_path_factory.mktemp("tree")
    return build_tree(config=_config(), out=out, engines=SyntheticEngines("mass"), quiet=True)


def _same_nodes(folder, reference):
    for node in node_ids(2):
        assert check_manifest(folder / "nodes" / node) == []
        for name in NODE_ARRAYS:
            assert (folder / "nodes" / node / name).read_bytes() == \
                (reference / "nodes" / node / name).read_bytes(), (node, name)


def test_every_finished_node_has_an_intact_manifest(built):
    report = verify_folder(built.directory)
    assert report.ok and sorted(p.name for p in report.intact) == node_ids(2)


@pytest.mark.parametrize(("damage", "how"), [
    (lambda n: (n / "plan.npy").unlink(), "from its search checkpoint"),
    (lambda n: np.save(n / "references.npy", np.zeros((2, 198, 3))), "from its search checkpoint"),
    (lambda n: (n / "search" / "checkpoint.json").write_text("{"), "from the start"),
])
def test_a_damaged_node_is_rebuilt_to_the_same_node(damage, how, built, tmp_path, capsys):
    copy = tmp_path / "copy"
    shutil.copytree(built.directory, copy)
    damage(copy / "nodes" / "r1")
    with pytest.raises((ValueError, FileNotFoundError), match=r"tree folder .* is "
                       r"(damaged|incomplete): (missing )?nodes/r1/"):
        PlanTree.load(copy)
    engines = SyntheticEngines("mass")
    build_tree(config=_config(), out=copy, engines=engines, quiet=False)
    error = capsys.readouterr().err
    assert "node r1: damaged (" in error and f"rebuilding it {how}" in error
    _same_nodes(copy, built.directory)


def test_a_node_without_a_manifest_is_loaded_and_adopted(built, tmp_path, capsys):
    copy = tmp_path / "copy"
    shutil.copytree(built.directory, copy)
    (copy / "nodes" / "r" / "manifest.json").unlink()
    engines = SyntheticEngines("mass")
    build_tree(config=_config(), out=copy, engines=engines, quiet=False)
    assert engines.episodes == 0
    assert "node r: finished before manifests were written" in capsys.readouterr().err
    _same_nodes(copy, built.directory)


def test_a_second_build_into_a_held_folder_is_refused(built):
    with FolderLock(built.directory):
        with pytest.raises(FolderInUse, match="is in use by another run"):
            build_tree(config=_config(), out=built.directory,
                       engines=SyntheticEngines("mass"), quiet=True)
