"""The scores are f1, silhouette and reward in every file and progress bar (no c, s, r,
clust_*, r_*, best_c, best_s), the committed results folders included."""

import csv
import json
from pathlib import Path
from types import SimpleNamespace

import pytest

from cc_drake.experiment.results import SUMMARY_COLUMNS
from cc_drake.experiment.seed_job import iteration_bar
from cc_drake.planners.protocol import IterationRow
from cc_drake.viz.results import read_results_folder

DOCS = Path(__file__).resolve().parents[2] / "docs" / "results"
OLD_KEYS = {"c", "s", "r", "clust_mean", "clust_std", "r_mean", "r_std", "paper_clust",
            "best_c", "best_s"}
COMMITTED = sorted(path.parent for path in DOCS.glob("rq*/config.yaml"))


def test_summary_columns_name_the_scores_by_their_new_names():
    assert {"f1_mean", "silhouette_mean", "reward_mean", "paper_silhouette"} <= set(SUMMARY_COLUMNS)
    assert not OLD_KEYS & set(SUMMARY_COLUMNS)


@pytest.mark.parametrize("folder", COMMITTED, ids=lambda path: path.name)
def test_a_committed_results_folder_loads_and_uses_the_new_names(folder):
    with open(folder / "summary.csv", newline="") as stream:
        assert tuple(next(csv.reader(stream))) == SUMMARY_COLUMNS
    results = read_results_folder(folder)
    assert results.rows and not OLD_KEYS & set(results.rows[0])
    assert {"silhouette_mean", "reward_mean"} <= set(results.summary()[0])


def test_committed_tree_nodes_name_their_search_scores_best_f1_and_best_silhouette():
    nodes = sorted(DOCS.glob("estimation*/**/node.json"))
    assert nodes
    for path in nodes:
        node = json.loads(path.read_text())
        assert {"best_f1", "best_silhouette"} <= node.keys() and not OLD_KEYS & node.keys(), path


def test_the_iteration_bar_shows_reward_f1_and_silhouette(capsys):
    item = SimpleNamespace(cell="rq1/mass", seed=0)
    planner = SimpleNamespace(n_iterations=2)
    store = SimpleNamespace(rows=[])
    bar, callback = iteration_bar(item, planner, store, quiet=False)
    with bar:
        callback(IterationRow(iteration=0, best_reward=1.05, mean_reward=1.0,
                              elite_rewards=(1.05,), f1=1.0, silhouette=0.5, best_so_far=1.05,
                              n_failed=0, seconds=0.1))
        bar.refresh()
    shown = capsys.readouterr().err
    assert "reward=1.050" in shown and "f1=1.00" in shown and "silhouette=0.500" in shown
    assert " c=" not in shown and " s=" not in shown
