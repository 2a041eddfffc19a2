"""Cells x seeds as Ray tasks (``--executor ray``): the same results folder as a local run,
a cell task killed mid-run resumes from its checkpoint, and bad options fail before any work.
"""

import csv
import io
import json
import os
import signal
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from cc_drake import rollout
from cc_drake.cli import main
from cc_drake.experiment import resolve_config, run_experiment
from cc_drake.experiment.executor import FolderMirror, apply_changes
from cc_drake.experiment.manifest import check_manifest

CONFIG = dict(rq="rq1", factor="mass", n_iterations=3, n_plans=2, objects=2, seeds=2)
TINY = ["experiment", "rq1", "--factor", "mass", "--iterations", "3", "--plans", "2",
        "--objects", "2", "--seeds", "2", "--quiet"]
TIMING_KEYS = {"seconds", "sim_seconds", "score_seconds", "timing"}


@pytest.fixture(scope="module")
def local_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("local") / "run"
    run_experiment(config=resolve_config(**CONFIG), out=out, quiet=True)
    return out


def _without_timing(data):
    if isinstance(data, dict):
        return {k: _without_timing(v) for k, v in data.items() if k not in TIMING_KEYS}
    if isinstance(data, list):
        return [_without_timing(v) for v in data]
    return data


def _results_content(out: Path) -> dict:
    """Every results file (plots and versions aside) with its timing fields removed; the
    manifests checked instead of compared (they hash files holding timings)."""
    content = {}
    for path in sorted(out.rglob("*")):
        name = path.relative_to(out).as_posix()
        if path.name == "manifest.json":
            assert check_manifest(path.parent) == [], name
            content[name] = "intact"
            continue
        if not path.is_file() or name.startswith("plots/") or name == "versions.json":
            continue
        if path.suffix == ".json":
            content[name] = _without_timing(json.loads(path.read_text()))
        elif path.suffix == ".csv":
            rows = list(csv.DictReader(io.StringIO(path.read_text())))
            content[name] = [_without_timing(row) for row in rows]
        else:
            content[name] = path.read_bytes()
    return content


def assert_same_folder(ours: Path, reference: Path) -> None:
    mine, theirs = _results_content(ours), _results_content(reference)
    assert sorted(mine) == sorted(theirs)
    for name in theirs:
        assert mine[name] == theirs[name], name


@pytest.mark.slow
def test_ray_executor_writes_the_same_results_folder(local_ray, local_run, tmp_path):
    out = tmp_path / "ray"
    assert main([*TINY, "--out", str(out), "--executor", "ray"]) == 0
    assert_same_folder(out, local_run)
    assert not list(out.rglob(".*.tmp"))


def _kill_cell_tasks(checkpoint: Path, killed: list, deadline: float) -> None:
    """Once ``checkpoint`` holds one iteration, SIGKILL every process running a cell task."""
    while time.monotonic() < deadline:
        if checkpoint.exists() and len(json.loads(checkpoint.read_text())["rows"]) >= 1:
            break
        time.sleep(0.01)
    for entry in Path("/proc").iterdir():
        try:
            command = (entry / "cmdline").read_bytes()
        except OSError:
            continue
        if entry.name.isdigit() and command.startswith(b"ray::_RemoteCell"):
            os.kill(int(entry.name), signal.SIGKILL)
            killed.append(int(entry.name))


@pytest.mark.slow
def test_a_killed_cell_task_resumes_from_its_checkpoint(local_ray, local_run, tmp_path):
    out = tmp_path / "killed"
    checkpoint = out / "cells" / "rq1_mass" / "seed_0" / "checkpoint.json"
    killed: list[int] = []
    killer = threading.Thread(target=_kill_cell_tasks,
                              args=(checkpoint, killed, time.monotonic() + 300))
    killer.start()
    with pytest.warns(RuntimeWarning, match="cell rq1/mass seed 0: its Ray worker .*died"):
        run_experiment(config=resolve_config(**CONFIG), out=out, quiet=True, executor="ray")
    killer.join()
    assert killed, "no cell task was running to be killed"
    assert_same_folder(out, local_run)


def test_folder_mirror_ships_what_changed_and_applies_checkpoint_last(tmp_path):
    source, target = tmp_path / "source", tmp_path / "target"
    source.mkdir()
    (source / "scenario.yaml").write_text("a")
    (source / "old.pkl").write_bytes(b"1")
    mirror = FolderMirror(source)
    (source / "checkpoint.json").write_text("{}")
    (source / "new.pkl").write_bytes(b"2")
    (source / "old.pkl").unlink()
    (source / ".x.tmp").write_text("half")
    changes = mirror.changes()
    assert changes == {"write": {"checkpoint.json": b"{}", "new.pkl": b"2"},
                       "delete": ["old.pkl"]}
    assert mirror.changes() == {"write": {}, "delete": []}
    written = []
    target.mkdir()
    (target / "old.pkl").write_bytes(b"1")
    import cc_drake.experiment.executor as executor

    original = executor.write_bytes_atomic
    executor.write_bytes_atomic = lambda path, data: written.append(path.name) or original(
        path, data)
    try:
        apply_changes(target, changes)
    finally:
        executor.write_bytes_atomic = original
    assert written == ["new.pkl", "checkpoint.json"]
    assert sorted(p.name for p in target.iterdir()) == ["checkpoint.json", "new.pkl"]


@pytest.fixture
def no_simulation(monkeypatch):
    def refuse(*args, **kwargs):
        raise AssertionError("a rollout engine was built")

    monkeypatch.setattr(rollout, "RolloutEngine", refuse)


@pytest.mark.parametrize(
    ("options", "message"),
    [
        (["--address", "auto"], "--address and --cpus-per-cell go with --executor ray"),
        (["--cpus-per-cell", "2"], "--address and --cpus-per-cell go with --executor ray"),
        (["--executor", "ray", "--backend", "ray"], "--backend ray with --executor ray"),
        (["--executor", "ray", "--address", "nohost"], "--address 'nohost' is invalid"),
        (["--executor", "ray", "--cpus-per-cell", "0"], "cpus_per_cell 0 is invalid"),
        (["--executor", "ray", "--address", "127.0.0.1:9"],
         "--address 127.0.0.1:9: no Ray cluster answers there"),
    ],
)
def test_bad_executor_options_fail_before_any_work(options, message, tmp_path, no_simulation,
                                                   capsys):
    pytest.importorskip("ray")
    out = tmp_path / "out"
    assert main([*TINY, "--out", str(out), *options]) == 2
    assert message in capsys.readouterr().err
    assert not (out / "config.yaml").exists()


def test_without_ray_the_executor_is_a_clear_error(tmp_path, no_simulation, monkeypatch,
                                                   capsys):
    monkeypatch.setitem(__import__("sys").modules, "ray", None)
    assert main([*TINY, "--out", str(tmp_path / "out"), "--executor", "ray"]) == 2
    assert "pip install 'cc-drake[ray]'" in capsys.readouterr().err
    assert not np.any([p.name == "config.yaml" for p in tmp_path.rglob("*")])
