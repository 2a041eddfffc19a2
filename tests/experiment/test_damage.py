"""A finished seed that is damaged is recomputed to the same result, never passed over;
a failed write (a file-size limit) is a clear error and the rerun resumes; SIGTERM is
handled as SIGINT. Real Drake simulations on a tiny RQ1 budget (2 iterations x 2 plans,
2 + 2 objects per set)."""

import json
import os
import resource
import shutil
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from cc_drake.cli import main
from cc_drake.experiment.manifest import check_manifest

TINY = ["experiment", "rq1", "--factor", "mass", "--iterations", "2", "--plans", "2",
        "--objects", "2", "--seeds", "1", "--quiet"]

SEED_DIR = ("cells", "rq1_mass", "seed_0")
RESULTS = ("f1", "silhouette", "reward", "best_search_reward", "best_iteration")
BITWISE = ("best_plan.npy", "test_trajectories.npy", "test_labels.npy", "test_factors.npy",
           "checkpoint.json")


def assert_same_result(seed, reference):
    assert check_manifest(seed) == []
    for name in BITWISE:
        if name == "checkpoint.json":  # iteration timings aside
            a, b = (json.loads((d / name).read_text()) for d in (seed, reference))
            assert a["state"] == b["state"]
        else:
            assert (seed / name).read_bytes() == (reference / name).read_bytes(), name
    scores, expected = (json.loads((d / "test_scores.json").read_text())
                        for d in (seed, reference))
    assert {k: scores[k] for k in RESULTS} == {k: expected[k] for k in RESULTS}


def _truncate(path):
    path.write_bytes(path.read_bytes()[: path.stat().st_size // 2])


SLOW = pytest.mark.slow
DAMAGE = {
    "delete best_plan.npy": (lambda s: (s / "best_plan.npy").unlink(), "checkpoint"),
    "overwrite best_plan.npy": (lambda s: np.save(s / "best_plan.npy", np.zeros((6, 9))),
                                "checkpoint"),
    "overwrite iterations.csv": (lambda s: (s / "iterations.csv").write_text("iteration\n"),
                                 "checkpoint"),
    "truncate checkpoint.json": pytest.param(
        (lambda s: _truncate(s / "checkpoint.json"), "start"), marks=SLOW),
    "delete test_trajectories.npy": (lambda s: (s / "test_trajectories.npy").unlink(),
                                     "checkpoint"),
    "no manifest, truncated test labels": (
        lambda s: ((s / "manifest.json").unlink(), _truncate(s / "test_labels.npy")),
        "checkpoint"),
}


@pytest.mark.parametrize("case", list(DAMAGE.values()), ids=list(DAMAGE))
def test_a_damaged_seed_is_recomputed_to_the_same_result(case, finished, tmp_path, capsys):
    damage, source = case
    out = tmp_path / "copy"
    shutil.copytree(finished, out)
    seed = out.joinpath(*SEED_DIR)
    damage(seed)
    assert main([arg for arg in TINY if arg != "--quiet"] + ["--out", str(out)]) == 0
    error = capsys.readouterr().err
    assert "rq1/mass seed 0: damaged (" in error
    assert f"recomputing it from {'its checkpoint' if source == 'checkpoint' else 'the start'}" \
        in error
    assert_same_result(seed, finished.joinpath(*SEED_DIR))


def test_a_finished_seed_without_a_manifest_is_checked_and_adopted(finished, tmp_path, capsys,
                                                                    monkeypatch):
    from cc_drake import rollout

    out = tmp_path / "copy"
    shutil.copytree(finished, out)
    seed = out.joinpath(*SEED_DIR)
    (seed / "manifest.json").unlink()
    monkeypatch.setattr(rollout, "RolloutEngine", None)  # nothing may be simulated
    assert main([arg for arg in TINY if arg != "--quiet"] + ["--out", str(out)]) == 0
    assert "finished before manifests were written; its files check out" in \
        capsys.readouterr().err
    assert (seed / "manifest.json").read_bytes() == \
        finished.joinpath(*SEED_DIR, "manifest.json").read_bytes()


def _cli(out, *, limit=None):
    def set_limit():
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
    return subprocess.run([sys.executable, "-m", "cc_drake", *TINY, "--out", str(out)],
                          capture_output=True, text=True, timeout=600,
                          preexec_fn=None if limit is None else set_limit)


@SLOW
def test_a_write_over_the_file_size_limit_is_a_clear_error_and_the_rerun_resumes(
        finished, tmp_path):
    out = tmp_path / "limited"
    done = _cli(out, limit=8000)  # test_trajectories.npy (4 x 198 x 3 doubles) is larger
    assert done.returncode == 2, done.stderr
    assert "File too large (errno 27)" in done.stderr and "could not write " in done.stderr
    assert "Traceback" not in done.stderr
    seed = out.joinpath(*SEED_DIR)
    assert not (seed / "manifest.json").exists() and not (seed / "test_scores.json").exists()
    assert not list(seed.glob(".*.tmp"))
    assert _cli(out).returncode == 0
    assert_same_result(seed, finished.joinpath(*SEED_DIR))


@SLOW
def test_sigterm_is_handled_as_sigint(tmp_path):
    out = tmp_path / "terminated"
    process = subprocess.Popen([sys.executable, "-m", "cc_drake", *TINY, "--out", str(out)],
                               stderr=subprocess.PIPE, text=True)
    checkpoint = out.joinpath(*SEED_DIR, "checkpoint.json")
    deadline = time.monotonic() + 300
    while not checkpoint.exists() and time.monotonic() < deadline and process.poll() is None:
        time.sleep(0.05)
    os.kill(process.pid, signal.SIGTERM)
    _, error = process.communicate(timeout=120)
    assert process.returncode == 143
    assert "interrupted: every finished iteration is saved in" in error
    assert "Traceback" not in error
