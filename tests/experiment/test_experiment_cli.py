"""`cc-drake experiment` end to end with real Drake simulations on a tiny budget.

One tiny RQ1 run (mass: 2 iterations x 2 plans, 2 + 2 objects per set, one seed) is made
once per module and checked file by file; a second run of the same command is killed
with SIGKILL after its first iteration and resumed, and must end with the same result.
"""

import csv
import json
import os
import shutil
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import yaml

from cc_drake import rollout
from cc_drake.cli import main
from cc_drake.experiment import resolve_config
from cc_drake.experiment.results import RESULT_COLUMNS, SUMMARY_COLUMNS
from cc_drake.planners import ITERATION_COLUMNS
from cc_drake.scenarios import load_scenario, sample_object_sets

TINY = ["experiment", "rq1", "--factor", "mass", "--iterations", "2", "--plans", "2",
        "--objects", "2", "--seeds", "1", "--quiet"]
SEED_DIR = ("cells", "rq1_mass", "seed_0")
TIMING = {"seconds", "sim_seconds", "score_seconds"}


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("tiny") / "run"
    assert main([*TINY, "--out", str(out)]) == 0
    return out


def _refuse_engine(*args, **kwargs):
    raise AssertionError("a rollout engine was built")


@pytest.fixture
def no_simulation(monkeypatch):
    """Any attempt to build a rollout engine fails the test."""
    monkeypatch.setattr(rollout, "RolloutEngine", _refuse_engine)


def read_csv(path):
    with open(path, newline="") as stream:
        return list(csv.DictReader(stream))


def test_tiny_rq1_run_writes_every_file(tiny_run):
    config = yaml.safe_load((tiny_run / "config.yaml").read_text())
    assert config == resolve_config(rq="rq1", factor="mass", n_iterations=2, n_plans=2,
                                    objects=2, seeds=1).to_dict()
    versions = json.loads((tiny_run / "versions.json").read_text())
    assert {"cc_drake", "drake", "numpy", "python"} <= set(versions)
    seed_dir = tiny_run.joinpath(*SEED_DIR)
    rows = read_csv(seed_dir / "iterations.csv")
    assert list(rows[0]) == list(ITERATION_COLUMNS) and len(rows) == 2
    assert [int(r["iteration"]) for r in rows] == [0, 1]
    assert all(len(r["elite_rewards"].split(";")) == 2 for r in rows)
    best_so_far = max(float(r["best_reward"]) for r in rows)
    assert float(rows[-1]["best_so_far"]) == best_so_far
    checkpoint = json.loads((seed_dir / "checkpoint.json").read_text())
    assert checkpoint["state"]["cem"]["iteration"] == 2 and len(checkpoint["rows"]) == 2
    plan = np.load(seed_dir / "best_plan.npy")
    assert plan.shape == (6, 9) and np.all(np.abs(plan) <= 1.0)
    assert plan.tolist() == checkpoint["state"]["cem"]["best_plan"]
    trajectories, labels = (np.load(seed_dir / f"test_{n}.npy") for n in ("trajectories", "labels"))
    assert trajectories.shape == (4, 198, 3) and labels.tolist() == [0, 0, 1, 1]
    assert np.all(np.isfinite(trajectories))
    scores = json.loads((seed_dir / "test_scores.json").read_text())
    assert {"f1", "silhouette", "reward", "degenerate", "n_failed", "seed"} <= set(scores)
    assert scores["reward"] == pytest.approx(scores["f1"] + 0.1 * scores["silhouette"])
    assert scores["best_search_reward"] == best_so_far
    scenario = load_scenario(str(seed_dir / "scenario.yaml"))
    assert scenario.name == "rq1/mass"
    assert sample_object_sets(scenario).test.labels.tolist() == labels.tolist()
    (result,) = json.loads((tiny_run / "results.json").read_text())
    assert {k: result[k] for k in ("rq", "cell", "factor", "planner", "seed")} == {
        "rq": "rq1", "cell": "rq1/mass", "factor": "mass", "planner": "cem", "seed": 0}
    assert (result["f1"], result["silhouette"]) == (scores["f1"], scores["silhouette"])
    (csv_row,) = read_csv(tiny_run / "results.csv")
    assert list(csv_row) == list(RESULT_COLUMNS) and float(csv_row["silhouette"]) == scores["silhouette"]
    (summary,) = read_csv(tiny_run / "summary.csv")
    assert list(summary) == list(SUMMARY_COLUMNS)
    assert (summary["paper_f1"], summary["paper_silhouette"]) == ("1.0", "0.909")
    table = (tiny_run / "table.md").read_text()
    assert "Table 2" in table and "| Mass | F |" in table
    assert "(paper 1.00)" in table and "(paper 0.909)" in table
    assert f"{scores['f1']:.2f} ± 0.00 (paper 1.00)" in table


def test_rerun_of_a_finished_run_simulates_nothing(tiny_run, no_simulation):
    scores = tiny_run.joinpath(*SEED_DIR, "test_scores.json")
    before = scores.stat().st_mtime_ns
    assert main([*TINY, "--out", str(tiny_run)]) == 0
    assert scores.stat().st_mtime_ns == before


def test_a_different_config_in_the_same_folder_is_refused(tiny_run, no_simulation, capsys):
    assert main([*TINY, "--out", str(tiny_run), "--iterations", "3"]) == 2
    error = capsys.readouterr().err
    assert "different config" in error and "cem.n_iterations: 2 (folder) vs 3 (now)" in error


def test_the_unused_planners_settings_do_not_block_a_resume(tiny_run, tmp_path, no_simulation):
    out = tmp_path / "older"
    shutil.copytree(tiny_run, out)
    config = yaml.safe_load((out / "config.yaml").read_text())
    config["ppo"]["init_std"] += 0.5  # a CEM folder written when PPO's default was another
    (out / "config.yaml").write_text(yaml.safe_dump(config))
    assert main([*TINY, "--out", str(out)]) == 0


def test_a_killed_run_resumes_to_the_uninterrupted_result(tiny_run, tmp_path):
    out = tmp_path / "killed"
    command = [sys.executable, "-m", "cc_drake", *TINY, "--out", str(out)]
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    checkpoint = out.joinpath(*SEED_DIR, "checkpoint.json")
    deadline = time.monotonic() + 120
    while not checkpoint.exists() and process.poll() is None and time.monotonic() < deadline:
        time.sleep(0.01)
    process.send_signal(signal.SIGKILL)
    process.wait()
    assert process.returncode == -signal.SIGKILL, "the run ended before it could be killed"
    assert len(json.loads(checkpoint.read_text())["rows"]) == 1
    assert not out.joinpath(*SEED_DIR, "test_scores.json").exists()

    assert main([*TINY, "--out", str(out)]) == 0
    ours, reference = out.joinpath(*SEED_DIR), tiny_run.joinpath(*SEED_DIR)
    for name in ("best_plan.npy", "test_trajectories.npy", "test_labels.npy"):
        assert (ours / name).read_bytes() == (reference / name).read_bytes(), name
    keep = [c for c in ITERATION_COLUMNS if c not in TIMING]
    assert [[r[c] for c in keep] for r in read_csv(ours / "iterations.csv")] == [
        [r[c] for c in keep] for r in read_csv(reference / "iterations.csv")]
    scores, expected = (json.loads((d / "test_scores.json").read_text()) for d in (ours, reference))
    for key in ("f1", "silhouette", "reward", "best_search_reward", "best_iteration", "n_failed"):
        assert scores[key] == expected[key], key
    state, expected_state = (json.loads((d / "checkpoint.json").read_text())["state"]
                             for d in (ours, reference))
    assert state == expected_state


@pytest.mark.parametrize(
    ("options", "message"),
    [
        (["--factor", "colour"], "unknown factor 'colour'"),
        (["--profile", "huge"], "profile 'huge' is unknown"),
        (["--planner", "grid"], "planner 'grid' is unknown"),
        (["--workers", "0"], "workers 0 is invalid"),
        (["--backend", "gpu"], "backend 'gpu' is unknown"),
    ],
)
def test_bad_options_are_clear_errors(options, message, tmp_path, no_simulation, capsys):
    assert main([*TINY, "--out", str(tmp_path / "out"), *options]) == 2
    assert message in capsys.readouterr().err


def test_an_unknown_research_question_is_a_clear_error(tmp_path, no_simulation, capsys):
    assert main(["experiment", "rq7", "--out", str(tmp_path / "out")]) == 2
    assert "rq 'rq7' is unknown" in capsys.readouterr().err


def test_an_unwritable_output_folder_is_a_clear_error(tmp_path, no_simulation, capsys):
    blocker = tmp_path / "a_file"
    blocker.write_text("")  # root can write anywhere: use a path under a file instead
    assert main([*TINY, "--out", str(blocker / "results")]) == 2
    assert f"output folder {blocker / 'results'} is not writable" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("name", "content", "message"),
    [
        ("checkpoint.json", "{not json", "checkpoint {path} is corrupt"),
        ("checkpoint.json", '{"format": "cc-drake-experiment-checkpoint/1"}',
         "checkpoint {path} is unusable"),
    ],
)
def test_a_corrupt_file_is_a_clear_error_naming_it(
    name, content, message, tiny_run, tmp_path, no_simulation, capsys
):
    out = tmp_path / "copy"
    shutil.copytree(tiny_run, out)
    seed_dir = out.joinpath(*SEED_DIR)
    for finished in ("manifest.json", "test_scores.json"):
        os.remove(seed_dir / finished)  # unfinished: it would resume from the checkpoint
    (seed_dir / name).write_text(content)
    assert main([*TINY, "--out", str(out)]) == 2
    error = capsys.readouterr().err
    assert message.format(path=out.resolve().joinpath(*SEED_DIR, name)) in error


def test_a_corrupt_cem_state_is_a_clear_error(tiny_run, tmp_path, no_simulation, capsys):
    out = tmp_path / "copy"
    shutil.copytree(tiny_run, out)
    seed_dir = out.joinpath(*SEED_DIR)
    os.remove(seed_dir / "manifest.json")
    os.remove(seed_dir / "test_scores.json")
    checkpoint = json.loads((seed_dir / "checkpoint.json").read_text())
    checkpoint["state"]["cem"]["distribution"]["mean"] = [[0.0]]
    (seed_dir / "checkpoint.json").write_text(json.dumps(checkpoint))
    assert main([*TINY, "--out", str(out)]) == 2
    error = capsys.readouterr().err
    assert f"checkpoint {seed_dir.resolve() / 'checkpoint.json'} is unusable" in error
    assert "mean has shape (1, 1)" in error


def test_a_config_overlay_sets_the_scene_of_every_engine(tmp_path, monkeypatch):
    overlay = tmp_path / "overlay.yaml"
    overlay.write_text("scene:\n  plant:\n    time_step: 0.001\n")
    real, seen = rollout.RolloutEngine, []

    def recording_engine(factor_sets, **options):
        seen.append(options["config"].plant.time_step)
        return real(factor_sets, **options)

    monkeypatch.setattr(rollout, "RolloutEngine", recording_engine)
    out = tmp_path / "run"
    assert main([*TINY, "--iterations", "1", "--config", str(overlay), "--out", str(out)]) == 0
    assert seen == [0.001, 0.001]  # the search engine and the test engine
    saved = yaml.safe_load((out / "config.yaml").read_text())
    assert saved["scene"]["plant"]["time_step"] == 0.001
    from cc_drake.cli.replay import _scene_of

    assert _scene_of(out).plant.time_step == 0.001  # the replay simulates the same scene


def test_a_bad_config_file_is_refused_before_any_work(tmp_path, no_simulation, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("cem:\n  n_plan: 3\n")
    assert main([*TINY, "--config", str(bad), "--out", str(tmp_path / "out")]) == 2
    error = capsys.readouterr().err
    assert "bad.yaml" in error and "cem.n_plan: unknown key" in error
    assert not (tmp_path / "out").exists()


@pytest.mark.slow
@pytest.mark.parametrize(
    ("rq", "selection", "cells", "expected"),
    [
        ("rq2", ["--factor", "size", "--level", "6", "--chain", "R"], ["rq2/size/R/6"],
         ["Table 3", "| Size | F |", "|  | R | [0.09993,0.09995][0.09998,0.1] |", "(paper 0.996)"]),
        ("rq3", ["--factor", "gravity", "--level", "4"], ["rq3/gravity/4"],
         ["Table 4", "| Gravity | F |", "(paper 1.00)"]),
        ("rq4", ["--factor", "gravity"],
         ["rq4/gravity/size", "rq4/gravity/lateral_friction", "rq4/gravity/spinning_friction"],
         ["Table 5", "Table 6", "Gravity", "(paper 0.90)"]),
        ("rq5", [], [f"rq5/C{k}" for k in range(1, 7)], ["Table 9", "C1", "C6", "(paper 0.848)"]),
    ],
)
def test_a_tiny_run_of_each_rq_renders_the_papers_table(rq, selection, cells, expected, tmp_path):
    out = tmp_path / rq
    tiny = ["experiment", rq, *selection, "--iterations", "1", "--plans", "2", "--objects",
            "2", "--seeds", "1", "--quiet", "--out", str(out)]
    assert main(tiny) == 0
    rows = json.loads((out / "results.json").read_text())
    assert [row["cell"] for row in rows] == cells
    table = (out / "table.md").read_text()
    for text in expected:
        assert text in table, text
    row = rows[0]
    assert f"{row['f1']:.2f} ± 0.00 (paper" in table


def _same_files(ours, theirs):
    names = sorted(p.name for p in theirs.iterdir())
    assert sorted(p.name for p in ours.iterdir()) == names
    for name in names:
        assert (ours / name).read_bytes() == (theirs / name).read_bytes(), name


def test_reuse_copies_an_rq1_cell_as_the_f_row_of_rq2(tiny_run, tmp_path, no_simulation):
    out = tmp_path / "rq2"
    command = ["experiment", "rq2", "--factor", "mass", "--level", "0", *TINY[4:],
               "--out", str(out), "--reuse", str(tiny_run)]
    assert main(command) == 0
    _same_files(out.joinpath(*SEED_DIR), tiny_run.joinpath(*SEED_DIR))
    rows = json.loads((out / "results.json").read_text())
    assert [(row["cell"], row["seed"]) for row in rows] == [("rq1/mass", 0)]
    assert "| Mass | F |" in (out / "table.md").read_text()


def test_reuse_joins_seeds_run_in_separate_folders(tiny_run, tmp_path, monkeypatch):
    second = tmp_path / "seed1"
    assert main([*TINY, "--seed", "1", "--out", str(second)]) == 0
    monkeypatch.setattr(rollout, "RolloutEngine", _refuse_engine)
    both = tmp_path / "both"
    assert main([*TINY, "--seeds", "2", "--out", str(both), "--reuse", str(tiny_run),
                 "--reuse", str(second)]) == 0
    _same_files(both.joinpath(*SEED_DIR), tiny_run.joinpath(*SEED_DIR))
    seed_1 = ("cells", "rq1_mass", "seed_1")
    _same_files(both.joinpath(*seed_1), second.joinpath(*seed_1))
    rows = json.loads((both / "results.json").read_text())
    assert [row["seed"] for row in rows] == [0, 1]
    assert yaml.safe_load((both / "config.yaml").read_text())["seeds"] == 2


@pytest.mark.parametrize("case", ["other config", "not a results folder", "other seeds",
                                  "damaged"])
def test_a_folder_that_cannot_be_reused_is_refused_before_any_work(
        case, tiny_run, tmp_path, no_simulation, capsys):
    options, donor = [], tmp_path / "donor"
    if case == "other config":
        donor, options, message = tiny_run, ["--plans", "3"], "cem.n_plans: 2 (folder) vs 3 (now)"
    elif case == "not a results folder":
        donor.mkdir()
        message = "has no config.yaml"
    elif case == "damaged":
        shutil.copytree(tiny_run, donor)
        donor.joinpath(*SEED_DIR, "test_labels.npy").unlink()
        message = "cells/rq1_mass/seed_0 is damaged (test_labels.npy: missing)"
    else:
        shutil.copytree(tiny_run, donor)
        donor.joinpath(*SEED_DIR, "manifest.json").unlink()  # as a folder of before manifests
        path = donor.joinpath(*SEED_DIR, "test_scores.json")
        scores = json.loads(path.read_text())
        path.write_text(json.dumps({**scores, "objects_seed": scores["objects_seed"] + 1}))
        message = "drawn with other seeds"
    out = tmp_path / "out"
    assert main([*TINY, *options, "--out", str(out), "--reuse", str(donor)]) == 2
    assert message in capsys.readouterr().err
    assert not (out / "cells").exists()


def test_reuse_replaces_an_unfinished_seed_folder(tiny_run, tmp_path, no_simulation):
    out = tmp_path / "out"
    shutil.copytree(tiny_run, out)
    unfinished = out.joinpath(*SEED_DIR)
    (unfinished / "test_scores.json").unlink()
    (unfinished / "best_plan.npy").write_bytes(b"half written")
    assert main([*TINY, "--out", str(out), "--reuse", str(tiny_run)]) == 0
    _same_files(unfinished, tiny_run.joinpath(*SEED_DIR))
    assert not list(unfinished.parent.glob(".*.tmp"))


def test_reuse_only_tabulates_the_finished_cells_and_runs_nothing(
        tiny_run, tmp_path, no_simulation, capsys):
    out = tmp_path / "joined"
    command = ["experiment", "rq1", *TINY[4:], "--out", str(out), "--reuse", str(tiny_run),
               "--reuse-only"]
    command.remove("--quiet")
    assert main(command) == 0
    assert "4 of 5 cells x seeds are not finished" in capsys.readouterr().err
    assert [p.name for p in (out / "cells").iterdir()] == ["rq1_mass"]
    _same_files(out.joinpath(*SEED_DIR), tiny_run.joinpath(*SEED_DIR))
    rows = json.loads((out / "results.json").read_text())
    assert [(row["cell"], row["seed"]) for row in rows] == [("rq1/mass", 0)]
    table = (out / "table.md").read_text()
    assert "| Mass | F |" in table and "| Size | F | [0.05,0.0667][0.0833,0.1] | — " in table
