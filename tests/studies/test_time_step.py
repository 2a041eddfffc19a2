"""The transfer check of the time-step study on a tiny real results folder."""

import json

import pytest

from cc_drake.studies.time_step import format_transfer_rows, run_transfer_check


@pytest.mark.slow
def test_transfer_check_at_the_runs_own_step_gives_the_runs_test_score(tiny_run):
    scores = json.loads((tiny_run / "cells" / "rq1_mass" / "seed_0" / "test_scores.json").read_text())
    (row,) = run_transfer_check(tiny_run, steps=(0.004,))  # the default step, the run's own
    assert (row["cell"], row["seed"], row["step_ms"]) == ("rq1_mass", "seed_0", 4.0)
    assert (row["f1"], row["silhouette"]) == pytest.approx((scores["f1"], scores["silhouette"]))
    assert (row["recorded_f1"], row["recorded_silhouette"]) == (scores["f1"], scores["silhouette"])
    assert "| rq1_mass | seed_0 | 4 ms |" in format_transfer_rows([row])


def test_transfer_check_refuses_a_folder_that_is_not_a_results_folder(tmp_path):
    with pytest.raises(ValueError, match="is not a results folder"):
        run_transfer_check(tmp_path)
