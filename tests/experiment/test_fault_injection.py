"""experiments/fault_injection.py on a tiny RQ1 run: killed, a worker killed, a full
disk, resumed; the results equal the uninterrupted run's (real Drake subprocesses)."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

SCRIPT = Path(__file__).parents[2] / "experiments" / "fault_injection.py"


@pytest.mark.slow
def test_the_fault_injection_script_on_a_tiny_run(tmp_path):
    summary_path = tmp_path / "summary.json"
    done = subprocess.run(
        [sys.executable, str(SCRIPT), "--out", str(tmp_path / "runs"), "--kills", "2",
         "--worker-kills", "1", "--json", str(summary_path), "--extra", "--iterations", "2",
         "--plans", "2", "--objects", "2"],
        capture_output=True, text=True, timeout=1200)
    assert done.returncode == 0, done.stderr
    summary = json.loads(summary_path.read_text())
    assert summary["faults_injected"]["driver_sigkill"] >= 2
    assert summary["faults_injected"]["disk_full"] == 1
    assert summary["faults_injected"]["worker_sigkill"] == 1
    assert summary["faults_survived"] == {
        "disk_full": 1, "worker_sigkill": 1,
        "driver_sigkill": summary["faults_injected"]["driver_sigkill"]}
    worker = next(a for a in summary["attempts"] if a["fault"] == "worker_sigkill")
    assert worker["restarted"] and "restarting it" in worker["engine_said"]
    assert summary["final_exit"] == 0 and summary["attempts_that_failed_otherwise"] == []
    assert summary["results_equal"] and summary["manifests_intact"]
    assert "cells/rq1_mass/seed_0/best_plan.npy" in summary["compared"]


def test_bad_options_are_refused(tmp_path):
    (tmp_path / "runs" / "reference").mkdir(parents=True)
    done = subprocess.run([sys.executable, str(SCRIPT), "--out", str(tmp_path / "runs")],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 2
    assert f"{tmp_path / 'runs' / 'reference'} exists: give a fresh --out" in done.stderr
