"""experiments/publish_results.py: the light files of a results folder, and nothing else."""

import importlib.util
from pathlib import Path

import pytest

SCRIPT = Path(__file__).resolve().parents[2] / "experiments" / "publish_results.py"


def _Module():
    spec = importlib.util.spec_from_file_location("publish_results", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _Touch(folder: Path, *names: str) -> None:
    for name in names:
        (folder / name).parent.mkdir(parents=True, exist_ok=True)
        (folder / name).write_text(name)


def test_only_the_light_files_are_copied(tmp_path):
    publish = _Module()
    run = tmp_path / "results" / "rq1_cem_default"
    kept = ["config.yaml", "table.md", "results.json", "cells/rq1_mass/seed_0/test_scores.json",
            "cells/rq1_mass/seed_0/iterations.csv", "cells/rq1_mass/seed_0/best_plan.npy",
            "plots/rq1_mass/seed_0/xy_paths.png"]
    dropped = ["cells/rq1_mass/seed_0/test_trajectories.npy",
               "cells/rq1_mass/seed_0/checkpoint.json", "cells/rq1_mass/seed_0/ppo_state_1.pkl"]
    _Touch(run, *kept, *dropped)
    assert publish.main([str(run), "--dest", str(tmp_path / "docs")]) == 0
    copy = tmp_path / "docs" / "rq1_cem_default"
    assert sorted(str(p.relative_to(copy)) for p in copy.rglob("*") if p.is_file()) == sorted(kept)
    assert (copy / "table.md").read_text() == "table.md"


def test_a_folder_that_is_not_a_results_folder_is_refused(tmp_path, capsys):
    publish = _Module()
    assert publish.main([str(tmp_path), "--dest", str(tmp_path / "docs")]) == 2
    assert "not a results folder" in capsys.readouterr().err
    with pytest.raises(ValueError, match=str(tmp_path)):
        publish.light_files(tmp_path)
