"""A tree's files and progress bar name the scores f1 and silhouette (synthetic engines)."""

import json

from cc_drake.estimation import build_tree, resolve_tree_config
from cc_drake.estimation.synthetic import SyntheticEngines


def test_node_json_build_json_and_the_progress_bar_use_f1_and_silhouette(tmp_path, capsys):
    config = resolve_tree_config(factor="mass", depth=1, profile="quick", n_iterations=2,
                                 n_plans=4, objects=5)
    build_tree(config=config, out=tmp_path, engines=SyntheticEngines("mass"), quiet=False)
    node = json.loads((tmp_path / "nodes" / "r" / "node.json").read_text())
    assert {"best_f1", "best_silhouette"} <= node.keys()
    assert not {"best_c", "best_s"} & node.keys()
    scores = json.loads((tmp_path / "build.json").read_text())["node_scores"]["r"]
    assert scores["f1"] == node["best_f1"] and scores["silhouette"] == node["best_silhouette"]
    bar = capsys.readouterr().err
    assert "f1=" in bar and " c=" not in bar and ", c=" not in bar
