"""Like with like (cc_drake.experiment.rescore): a tiny run's best plan scored again with
the paper's recipe, on trajectories that reproduce the run's own scores."""

import json
import shutil

import numpy as np
import pytest

from cc_drake import rollout
from cc_drake.cli import main
from cc_drake.experiment.rescore import RESCORED_NAME, like_with_like_markdown, rescore_folder
from cc_drake.viz.results import read_results_folder

TINY = ["experiment", "rq1", "--factor", "mass", "--iterations", "1", "--plans", "2",
        "--objects", "2", "--seeds", "1", "--quiet", "--backend", "serial"]


def _refuse_engine(*args, **kwargs):
    raise AssertionError("a rollout engine was built")


@pytest.mark.slow
def test_rescoring_reproduces_our_scores_and_adds_the_papers_recipe(tmp_path, monkeypatch):
    run = tmp_path / "run"
    assert main([*TINY, "--out", str(run)]) == 0
    published = tmp_path / "published"  # as docs/results holds it: no trajectories
    shutil.copytree(run, published)
    (published / "cells/rq1_mass/seed_0/test_trajectories.npy").unlink()
    recorded = json.loads((run / "cells/rq1_mass/seed_0/test_scores.json").read_text())
    results = {}
    for folder in (run, published):
        (result,) = rescore_folder(folder, workers=1, backend="serial")
        assert result["reproduced"] is True
        assert result["ours"] == {"f1": recorded["f1"], "silhouette": recorded["silhouette"]}
        assert -1.0 <= result["original"]["silhouette"] <= 1.0
        assert (folder / "cells/rq1_mass/seed_0" / RESCORED_NAME).is_file()
        results[folder.name] = result
    assert results["run"]["test_trajectories"] == "saved"
    assert results["published"]["test_trajectories"] == "simulated again"
    # The same trajectories, saved or simulated again: the paper's recipe agrees too.
    assert np.isclose(results["run"]["original"]["silhouette"],
                      results["published"]["original"]["silhouette"], rtol=0, atol=1e-12)
    monkeypatch.setattr(rollout, "RolloutEngine", _refuse_engine)
    assert rescore_folder(published) == [results["published"]]  # read back, not simulated
    page = like_with_like_markdown([read_results_folder(published)])
    assert page.startswith("## Like with like: the paper's recipe on our best plans")
    line = next(line for line in page.splitlines() if line.startswith("| `rq1/mass` |"))
    assert line.startswith(f"| `rq1/mass` | CEM | 1 (1) | {recorded['silhouette']:.3f} | "
                           f"{results['published']['original']['silhouette']:.3f} [—] |")
    assert line.endswith("| 0.909 | — |")
    # a second folder holding the same cell (RQ3's copy of RQ1's F row) adds no row
    twice = like_with_like_markdown([read_results_folder(published)] * 2)
    assert sum(line.startswith("| `rq1/mass` |") for line in twice.splitlines()) == 1


def test_no_rescored_seed_no_section(tmp_path):
    from test_tables import write_results_folder

    write_results_folder(tmp_path / "f", rq="rq1", planner="cem", cells={"rq1/mass": 0.9})
    assert like_with_like_markdown([read_results_folder(tmp_path / "f")]) == ""
