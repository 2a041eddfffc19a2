"""The plan tree on the synthetic simulator (no Drake episodes): recovery, save/load,
resume, bad input; and one tiny real build + estimate through the CLI (slow)."""

import json
import shutil

import numpy as np
import pytest

from cc_drake.estimation import PlanTree, build_tree, node_ids, resolve_tree_config
from cc_drake.estimation.synthetic import SyntheticEngines
from cc_drake.factors import Factors


def _config(**changes):
    settings = {"factor": "mass", "depth": 3, "profile": "quick", "n_iterations": 2,
                "n_plans": 4, "objects": 5}
    return resolve_tree_config(**{**settings, **changes})


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """A depth-3 mass tree on the synthetic simulator, and its engines."""
    out = tmp_path_factory.mktemp("tree")
    engines = SyntheticEngines("mass")
    return build_tree(config=_config(), out=out, engines=engines, quiet=True), engines


def _test_values(tree):
    """Per leaf interval: its midpoint and the points a quarter width inside its ends."""
    values = []
    for low, high in tree.leaf_intervals():
        width = high - low
        values += [low + 0.25 * width, low + 0.5 * width, high - 0.25 * width]
    return values


def test_tree_recovers_every_leaf_at_depth_3(built):
    """The calibrated rule recovers values a quarter width from a leaf's ends; the
    nearest-reference rule at least every leaf's midpoint: its boundary is
    off by the gap between the references nearest a split."""
    tree, engines = built
    assert tree.depth == 3 and sorted(tree.nodes) == sorted(node_ids(3))
    assert len(tree.leaf_intervals()) == 8
    for low, high in tree.leaf_intervals():
        mid = 0.5 * (low + high)
        assert tree.estimate(Factors(mass=mid), engines=engines).interval == (low, high)
    for value in _test_values(tree):
        estimate = tree.estimate(Factors(mass=value), engines=engines, assignment="threshold")
        assert estimate.interval[0] <= value <= estimate.interval[1], (value, estimate)
        assert len(estimate.path) == 3 and estimate.path[0] == "r"
        assert all(0.0 <= d.margin <= 1.0 for d in estimate.decisions)
        assert estimate.interval[1] - estimate.interval[0] == pytest.approx(0.49 / 8)


def test_auto_rule_is_chosen_on_the_references_and_recovers_the_leaves(built):
    """On the synthetic simulator the contrast is linear, so the calibrated threshold is
    exact: leave-one-out on the references must rank it at least as high as nearest,
    and "auto" then recovers the values a quarter width inside every leaf."""
    tree, engines = built
    for node in tree.nodes.values():
        accuracy = node.classifier.rule_accuracy
        assert set(accuracy) == {"nearest", "threshold", "medoids"}
        assert accuracy[node.classifier.auto_rule] == max(accuracy.values())
        assert accuracy["threshold"] >= accuracy["nearest"]
    for value in _test_values(tree):
        estimate = tree.estimate(Factors(mass=value), engines=engines, assignment="auto")
        assert estimate.interval[0] <= value <= estimate.interval[1], (value, estimate)


def test_leave_one_out_counts_each_rule_by_hand():
    """Four references at 0, 1.9, 2, 3 (halves 0 0 1 1), divergence = squared distance.
    Nearest: left out, 1.9 is nearest to 2 (half 1) and 2 to 1.9 (half 0): two misses,
    0 and 3 hit. Without a calibration the threshold rule is the medoids' rule."""
    from cc_drake.estimation.node import _leave_one_out

    position = np.array([0.0, 1.9, 2.0, 3.0])
    divergence = (position[:, None] - position[None, :]) ** 2
    labels = np.array([0, 0, 1, 1])
    accuracy = _leave_one_out(divergence, labels, None)
    assert accuracy["nearest"] == pytest.approx(0.5)  # 0 and 3 hit; 1 and 2 miss
    assert accuracy["medoids"] == accuracy["threshold"]  # no calibration: threshold 0


def test_early_stop_gives_the_coarser_interval(built):
    tree, engines = built
    full = tree.estimate(Factors(mass=0.3), engines=engines)
    one = tree.estimate(Factors(mass=0.3), engines=engines, depth=1)
    assert one.interval == (0.255, 0.5) and one.halves == full.halves[:1]


def test_episode_budget_is_counted_exactly(tmp_path):
    engines = SyntheticEngines("mass")
    config = _config(depth=2)
    build_tree(config=config, out=tmp_path, engines=engines, quiet=True)
    summary = json.loads((tmp_path / "build.json").read_text())
    assert summary["episodes"] == engines.episodes == 3 * (2 * 4 * 20 + 20 + 20)


def test_save_and_load_give_identical_estimates(built, tmp_path):
    tree, engines = built
    copy = tmp_path / "copy"
    shutil.copytree(tree.directory, copy)
    loaded = PlanTree.load(copy)
    assert np.array_equal(loaded.plans(), tree.plans())
    for value in np.linspace(0.0101, 0.4999, 25):
        a = tree.estimate(Factors(mass=value), engines=engines).to_dict()
        b = loaded.estimate(Factors(mass=value), engines=engines).to_dict()
        assert a == b


class _Interrupt(Exception):
    pass


def test_resumed_build_equals_uninterrupted(built, tmp_path):
    tree, _ = built
    calls = []

    def stop_in_node_r0(node, row):
        calls.append(node)
        if node == "r0" and row.iteration == 0:
            raise _Interrupt

    with pytest.raises(_Interrupt):
        build_tree(config=_config(), out=tmp_path, engines=SyntheticEngines("mass"),
                   quiet=True, callback=stop_in_node_r0)
    assert (tmp_path / "nodes" / "r" / "node.json").is_file()
    assert not (tmp_path / "nodes" / "r0" / "node.json").is_file()
    resumed = build_tree(config=_config(), out=tmp_path, engines=SyntheticEngines("mass"),
                         quiet=True)
    for node in node_ids(3):
        for name in ("plan.npy", "references.npy", "reference_factors.npy"):
            assert np.array_equal(np.load(tmp_path / "nodes" / node / name),
                                  np.load(tree.directory / "nodes" / node / name)), (node, name)
    engines = SyntheticEngines("mass")
    for value in (0.02, 0.2, 0.4):
        assert (resumed.estimate(Factors(mass=value), engines=engines).to_dict()
                == tree.estimate(Factors(mass=value), engines=engines).to_dict())


def test_bad_depth_and_values_are_named():
    with pytest.raises(ValueError, match="depth 0 is invalid"):
        _config(depth=0)
    with pytest.raises(ValueError, match="factor 'weight' is unknown"):
        _config(factor="weight")


def test_value_outside_the_range_fails_before_simulating(built):
    tree, engines = built
    before = engines.episodes
    with pytest.raises(ValueError, match=r"mass = 0.7 kg is outside the range \[0.01, 0.5\]"):
        tree.estimate(Factors(mass=0.7), engines=engines)
    assert engines.episodes == before


def test_missing_files_are_named(built, tmp_path):
    tree, _ = built
    copy = tmp_path / "broken"
    shutil.copytree(tree.directory, copy)
    (copy / "nodes" / "r01" / "plan.npy").unlink()
    with pytest.raises(FileNotFoundError, match="missing nodes/r01/plan.npy"):
        PlanTree.load(copy)
    (copy / "config.yaml").unlink()
    with pytest.raises(FileNotFoundError, match="has no config.yaml"):
        PlanTree.load(copy)
    with pytest.raises(FileNotFoundError, match="does not exist"):
        PlanTree.load(tmp_path / "nowhere")


def test_folder_of_another_tree_is_refused(built):
    tree, engines = built
    with pytest.raises(ValueError, match="different config.*depth"):
        build_tree(config=_config(depth=2), out=tree.directory, engines=engines, quiet=True)


def test_nuisance_objects_vary_the_other_factors(tmp_path):
    from cc_drake.estimation import node_scenario
    from cc_drake.scenarios import sample_object_sets

    config = _config(nuisance=True)
    assert sorted(config.nuisance) == ["lateral_friction", "size", "spinning_friction"]
    sets = sample_object_sets(node_scenario(config, "r", config.interval))
    sizes = [f.size for f in sets.fit.factors]
    assert min(sizes) >= 0.05 and max(sizes) <= 0.1 and len(set(sizes)) == len(sizes)
    assert {f.gravity for f in sets.fit.factors} == {-9.81}


def test_evaluation_without_baseline(built):
    from cc_drake.estimation.evaluate import evaluate_tree

    tree, engines = built
    report = evaluate_tree(directory=tree.directory, cubes=20, baseline="none",
                           engines=engines, quiet=True)
    rows = {(r["method"], r["depth"]): r for r in report.rows}
    assert rows[("tree (nearest)", 3)]["coverage"] >= 0.8
    widths = [rows[("tree (nearest)", d)]["mean_width"] for d in (1, 2, 3)]
    assert widths == pytest.approx([0.245, 0.1225, 0.06125])
    for name in ("results.json", "table.md", "per_cube.csv", "intervals.png", "depth.png"):
        assert (report.out / name).is_file()


def test_bad_evaluation_options_are_named(built):
    from cc_drake.estimation.evaluate import evaluate_tree

    tree, engines = built
    with pytest.raises(ValueError, match="baseline 'abc' is unknown"):
        evaluate_tree(directory=tree.directory, baseline="abc", engines=engines)
    with pytest.raises(ValueError, match="cubes 1 is invalid"):
        evaluate_tree(directory=tree.directory, cubes=1, engines=engines)


@pytest.mark.slow
def test_sbi_baseline_on_the_synthetic_simulator(tmp_path):
    pytest.importorskip("sbi")
    from cc_drake.estimation.evaluate import evaluate_tree

    engines = SyntheticEngines("mass")
    build_tree(config=_config(depth=1, n_iterations=1), out=tmp_path, engines=engines,
               quiet=True)
    report = evaluate_tree(directory=tmp_path, cubes=10, engines=engines, quiet=True)
    sbi_rows = [r for r in report.rows if r["method"].startswith("sbi")]
    assert [r["train_episodes"] for r in sbi_rows] == [4 * 20 + 20 + 20] * 2
    assert all(0.0 <= r["coverage"] <= 1.0 and r["mean_width"] > 0 for r in sbi_rows)
    assert not (tmp_path / "sbi-logs").exists()


@pytest.mark.slow
def test_tiny_real_build_and_estimate_through_the_cli(tmp_path, capsys):
    from cc_drake.cli import main

    out = tmp_path / "tree"
    assert main(["estimate", "build", "--factor", "mass", "--depth", "1", "--iterations", "1",
                 "--plans", "2", "--objects", "2", "--out", str(out), "--quiet"]) == 0
    assert main(["estimate", "cube", str(out), "--mass", "0.4", "--json", "--quiet"]) == 0
    estimate = json.loads(capsys.readouterr().out)
    assert estimate["path"] == ["r"] and len(estimate["interval"]) == 2
    assert estimate["interval"] in ([0.01, 0.255], [0.255, 0.5])
    assert main(["estimate", "cube", str(out), "--mass", "0.9"]) == 2
    assert "outside the range" in capsys.readouterr().err


def test_cli_bad_input_fails_before_any_work(tmp_path, capsys):
    from cc_drake.cli import main

    out = tmp_path / "tree"
    assert main(["estimate", "build", "--factor", "mass", "--depth", "0", "--out", str(out)]) == 2
    assert "depth 0 is invalid" in capsys.readouterr().err and not out.exists()
    assert main(["estimate", "build", "--factor", "colour", "--depth", "2",
                 "--out", str(out)]) == 2
    assert "factor 'colour' is unknown" in capsys.readouterr().err
    assert main(["estimate", "cube", str(out), "--mass", "0.2"]) == 2
    assert "does not exist" in capsys.readouterr().err
    assert main(["estimate", "evaluate", str(out)]) == 2
    assert "does not exist" in capsys.readouterr().err


def test_cli_cube_needs_the_trees_factor(built, capsys):
    from cc_drake.cli import main

    tree, _ = built
    assert main(["estimate", "cube", str(tree.directory), "--size", "0.06"]) == 2
    assert "--mass is required" in capsys.readouterr().err


def test_missing_sbi_is_a_clear_error_before_simulating(built, monkeypatch):
    import sys

    from cc_drake.estimation.evaluate import evaluate_tree

    tree, engines = built
    monkeypatch.setitem(sys.modules, "sbi", None)
    before = engines.episodes
    with pytest.raises(ValueError, match=r"needs the package 'sbi'.*\[sbi\]"):
        evaluate_tree(directory=tree.directory, baseline="sbi", engines=engines)
    assert engines.episodes == before


def test_npe_on_a_summary_that_never_varies_returns_the_prior():
    pytest.importorskip("sbi")
    from cc_drake.estimation.baseline import train_and_infer

    result = train_and_infer(np.linspace(0.01, 0.5, 20), np.zeros((20, 54)), np.zeros((3, 54)),
                             interval=(0.01, 0.5), seed=0)
    assert result.uninformative and result.epochs == 0
    assert result.mean.tolist() == pytest.approx([0.255] * 3)
    assert result.low[0] == pytest.approx(0.01 + 0.05 * 0.49)
