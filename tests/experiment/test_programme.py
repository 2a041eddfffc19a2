"""`cc-drake paper`: the programme priced (nothing simulated), run on a tiny budget
restricted to a few cells, killed, priced again (only the rest) and resumed."""

import json
import os
import signal
import subprocess
import sys
import time

import pytest

from cc_drake import rollout
from cc_drake.cli import main
from cc_drake.experiment.config import resolve_config
from cc_drake.experiment.programme import DEFAULT_EPISODE_SECONDS, plan_programme, price

TINY = ["--rq", "rq1,rq3", "--factor", "mass", "--planners", "cem", "--seeds", "1",
        "--iterations", "1", "--plans", "2", "--objects", "2", "--backend", "serial",
        "--quiet"]
# Per cell x seed: 1 iteration x 2 plans on 2 + 2 fit and 2 + 2 eval cubes = 16
# episodes, then the best plan on the 4 fit and 4 test cubes: 24.
PER_ITEM = 24


def _refuse_engine(*args, **kwargs):
    raise AssertionError("a rollout engine was built")


@pytest.fixture
def no_simulation(monkeypatch):
    monkeypatch.setattr(rollout, "RolloutEngine", _refuse_engine)


def test_dry_run_on_a_fresh_folder_prices_the_whole_programme(tmp_path, no_simulation, capsys):
    out = tmp_path / "paper"
    assert main(["paper", "--out", str(out), "--dry-run"]) == 0
    assert not out.exists()
    text = capsys.readouterr().out
    # Default profile: CEM 5 x 10 plans on 20 + 20 cubes + 40 test episodes = 2040; PPO
    # the same 50 batch episodes, one more for its policy: 2080. Paper rows at 3 seeds:
    # RQ1 5 cells, RQ2 10 (level 6; F copied from RQ1), RQ3 5, RQ4 18, RQ5 6; other
    # levels at 1 seed: RQ2 50, RQ3 15. Per planner 3 x 44 + 65 = 197 cells x seeds.
    assert text.startswith("programme: 394 cells x seeds, 0 done, 394 to run: "
                           f"{197 * 2040 + 197 * 2080} episodes, about")
    assert f"{DEFAULT_EPISODE_SECONDS:.3f} s per episode" in text
    assert "  rq2_cem_rows: 30 cells x seeds, 61200 episodes" in text
    assert "  rq4_ppo: 54 cells x seeds, 112320 episodes" in text


def test_the_controls_run_rq1_to_rq3_only(tmp_path):
    base = resolve_config(rq="rq1", profile="quick")
    parts = plan_programme(out=tmp_path, base=base, rqs=["rq5", "rq1", "rq4"],
                           planners=["random", "ppo-frozen"], seeds=2)
    assert [part.out.name for part in parts] == ["rq1_random", "rq1_ppo-frozen"]
    assert price(parts).items == 2 * 5 * 2
    with pytest.raises(ValueError, match="planner grid is not one of"):
        plan_programme(out=tmp_path, base=base, rqs=["rq1"], planners=["grid"], seeds=1)
    with pytest.raises(ValueError, match="seeds 0 is invalid"):
        plan_programme(out=tmp_path, base=base, rqs=["rq1"], planners=["cem"], seeds=0)


@pytest.mark.slow
def test_a_tiny_programme_killed_is_priced_for_the_rest_and_resumes(tmp_path, capsys):
    out = tmp_path / "paper"
    command = [sys.executable, "-m", "cc_drake", "paper", "--out", str(out), *TINY]
    assert main(["paper", "--out", str(out), *TINY, "--dry-run"]) == 0
    # rq1/mass; rq3/mass/4 (its F row copied from RQ1); rq3/mass/1-3 at one seed.
    assert capsys.readouterr().out.startswith(
        f"programme: 5 cells x seeds, 0 done, 5 to run: {5 * PER_ITEM} episodes")
    first = out / "rq1_cem" / "cells" / "rq1_mass" / "seed_0" / "test_scores.json"
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    process = subprocess.Popen(command, env=env, stdout=subprocess.DEVNULL,
                               stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 600
    while not first.exists() and process.poll() is None and time.monotonic() < deadline:
        time.sleep(0.05)
    process.send_signal(signal.SIGKILL)
    process.wait()
    assert first.exists(), "the programme did not finish its first cell"
    before = first.read_bytes()
    assert main(["paper", "--out", str(out), *TINY, "--dry-run"]) == 0
    text = capsys.readouterr().out
    # Only the rest is priced: 4 cells x seeds, at the cost measured on the finished one.
    assert text.startswith("programme: 5 cells x seeds, 1 done, 4 to run: ")
    assert "measured on the 1 seeds this folder holds" in text
    assert "rq1_cem:" not in text
    assert main(["paper", "--out", str(out), *TINY]) == 0
    progress = capsys.readouterr().err
    assert "paper: 5/5 cells x seeds done" in progress and "ETA 0.00 h" in progress
    assert first.read_bytes() == before  # the finished cell was not run again
    joined = json.loads((out / "rq3_cem" / "results.json").read_text())
    assert sorted(row["cell"] for row in joined) == [
        "rq1/mass", "rq3/mass/1", "rq3/mass/2", "rq3/mass/3", "rq3/mass/4"]
    report = (out / "report.md").read_text()
    assert "## RQ1, full range" in report and "## RQ3, gap between the groups" in report
    assert "## The paper's conclusions, tested" in report
    assert main(["paper", "--out", str(out), *TINY, "--dry-run"]) == 0
    assert capsys.readouterr().out.startswith("programme: 5 cells x seeds, 5 done, 0 to run: 0")
