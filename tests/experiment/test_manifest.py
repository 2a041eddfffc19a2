"""Manifests and the folder lock, on plain files (no simulation)."""

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
import warnings

import pytest

from cc_drake.cli import main
from cc_drake.experiment.lock import LOCK_NAME, FolderInUse, FolderLock
from cc_drake.experiment.manifest import (
    check_manifest,
    listed_files,
    verify_folder,
    write_manifest,
)
from cc_drake.files import write_json_atomic


def _finished_folder(root):
    (root / "sub").mkdir(parents=True)
    (root / "a.bin").write_bytes(b"\x00" * 100)
    (root / "sub" / "b.txt").write_text("hello\n")
    write_json_atomic(root / "test_scores.json", {"f1": 1.0})
    (root / ".hidden.tmp").write_bytes(b"left by a killed write")
    write_manifest(root)
    return root


def test_a_manifest_lists_every_file_with_its_size_and_hash(tmp_path):
    folder = _finished_folder(tmp_path / "seed")
    data = json.loads((folder / "manifest.json").read_text())
    assert sorted(data["files"]) == ["a.bin", "sub/b.txt", "test_scores.json"]
    assert data["files"]["a.bin"]["size"] == 100
    assert data["files"]["sub/b.txt"]["sha256"] == (
        "5891b5b522d5df086d0ff0b110fbd9d21bb4fc7163af34d08286a2e846f6be03")  # sha256 of hello\n
    assert listed_files(folder) == sorted(data["files"])
    assert check_manifest(folder) == []
    assert check_manifest(tmp_path) is None


@pytest.mark.parametrize(("damage", "name", "problem"), [
    (lambda f: (f / "a.bin").unlink(), "a.bin", "missing"),
    (lambda f: (f / "a.bin").write_bytes(b"\x00" * 50), "a.bin", "50 bytes, the manifest lists 100"),
    (lambda f: (f / "sub" / "b.txt").write_text("HELLO\n"), "sub/b.txt", "SHA-256 differs"),
    (lambda f: (f / "manifest.json").write_text('{"format": "cc-drake-manif'),
     "manifest.json", "unreadable"),
])
def test_each_damage_is_named(damage, name, problem, tmp_path):
    folder = _finished_folder(tmp_path / "seed")
    damage(folder)
    (found,) = check_manifest(folder)
    assert found.name == name and problem in found.problem


def test_verify_lists_the_damaged_and_the_unverified(tmp_path, capsys):
    root = tmp_path / "results"
    for seed in range(3):
        _finished_folder(root / "cells" / "rq1_mass" / f"seed_{seed}")
    (root / "cells" / "rq1_mass" / "seed_1" / "a.bin").unlink()
    (root / "cells" / "rq1_mass" / "seed_2" / "manifest.json").unlink()
    report = verify_folder(root)
    assert [p.name for p in report.intact] == ["seed_0"]
    assert main(["verify", str(root)]) == 1
    out = capsys.readouterr().out
    assert "damaged: cells/rq1_mass/seed_1/a.bin: missing" in out
    assert "unverified: cells/rq1_mass/seed_2 is finished but has no manifest.json" in out
    assert "1 intact, 1 damaged, 1 unverified" in out
    assert main(["verify", str(root / "cells" / "rq1_mass" / "seed_0")]) == 0


def test_verify_of_a_folder_without_results_is_a_clear_error(tmp_path, capsys):
    assert main(["verify", str(tmp_path)]) == 2
    assert "holds no manifest.json and no finished result" in capsys.readouterr().err
    assert main(["verify", str(tmp_path / "nowhere")]) == 2
    assert "does not exist" in capsys.readouterr().err


_HOLD = textwrap.dedent("""
    import sys, time
    from pathlib import Path
    from cc_drake.experiment.lock import FolderLock
    lock = FolderLock(Path(sys.argv[1])).acquire()
    print("held", flush=True)
    time.sleep(600)
""")


def _holder(folder):
    process = subprocess.Popen([sys.executable, "-c", _HOLD, str(folder)],
                               stdout=subprocess.PIPE, text=True)
    assert process.stdout.readline().strip() == "held"
    return process


def test_a_live_holder_is_refused_at_once_and_named(tmp_path):
    process = _holder(tmp_path)
    try:
        start = time.perf_counter()
        with pytest.raises(FolderInUse, match=rf"in use by another run \(host \S+, PID "
                           rf"{process.pid}, started 20"):
            FolderLock(tmp_path).acquire()
        assert time.perf_counter() - start < 1.0
    finally:
        process.kill()
        process.wait()


def test_a_dead_holder_is_taken_over_with_a_warning(tmp_path):
    process = _holder(tmp_path)
    process.send_signal(signal.SIGKILL)
    process.wait()
    with pytest.warns(RuntimeWarning, match=rf"taking over .* died .*PID {process.pid}"):
        lock = FolderLock(tmp_path).acquire()
    assert json.loads((tmp_path / LOCK_NAME).read_text())["pid"] == os.getpid()
    lock.release()
    assert (tmp_path / LOCK_NAME).read_text() == ""
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a cleanly released lock: no warning
        FolderLock(tmp_path).acquire().release()
