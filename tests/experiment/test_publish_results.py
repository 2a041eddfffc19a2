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


DOCS = Path(__file__).resolve().parents[2] / "docs" / "results" / "rq1_cem_contact"


def _AsSeed(source: Path, folder: Path, seed: int) -> Path:
    """A copy of a published folder holding only its seed 0 folders, renamed seed ``seed``."""
    import json
    import shutil

    shutil.copytree(source, folder)
    for other in folder.glob("cells/*/seed_*"):
        if other.name != "seed_0":
            shutil.rmtree(other)
    for old in sorted(folder.glob("cells/*/seed_0")):
        new = old.with_name(f"seed_{seed}")
        old.rename(new)
        scores = json.loads((new / "test_scores.json").read_text())
        (new / "test_scores.json").write_text(json.dumps({**scores, "seed": seed}))
    return folder


def test_merge_joins_the_seeds_and_rewrites_the_results(tmp_path, capsys):
    import csv
    import json

    publish = _Module()
    copy = _AsSeed(DOCS, tmp_path / "docs" / "rq1", 0)
    later = _AsSeed(DOCS, tmp_path / "runs" / "rq1_seed1", 1)
    assert publish.main([str(later), "--merge", "--into", str(copy)]) == 0
    rows = json.loads((copy / "results.json").read_text())
    cells = {row["cell"] for row in rows}
    assert len(rows) == 2 * len(cells) and {row["seed"] for row in rows} == {0, 1}
    with open(copy / "summary.csv") as file:
        assert {row["n_seeds"] for row in csv.DictReader(file)} == {"2"}
    assert (copy / "cells" / "rq1_mass" / "seed_1" / "best_plan.npy").is_file()
    assert "\nseed: 0\n" in (copy / "config.yaml").read_text()
    assert "\nseeds: 2\n" in (copy / "config.yaml").read_text()
    other = _AsSeed(DOCS, tmp_path / "runs" / "other", 2)
    config = (other / "config.yaml").read_text()
    (other / "config.yaml").write_text(config.replace("n_plans: 5", "n_plans: 6"))
    assert publish.main([str(other), "--merge", "--into", str(copy)]) == 2
    assert "ran different configs" in capsys.readouterr().err


RQ3_2MS = DOCS.parent / "rq3_cem_default"
RQ1_2MS = DOCS.parent / "rq1_cem_default"


def test_an_rq1_folder_merged_into_an_rq3_copy_gives_it_its_f_rows(tmp_path, capsys):
    import json
    import shutil

    publish = _Module()
    copy = tmp_path / "docs" / "rq3"
    shutil.copytree(RQ3_2MS, copy)
    for cell in [*copy.glob("cells/rq1_*"), *copy.glob("plots/rq1_*")]:
        shutil.rmtree(cell)
    config = (copy / "config.yaml").read_text()
    (copy / "config.yaml").write_text(config.replace("profile: default\n",
                                                     "profile: default\nlevels: [4]\n"))
    assert publish.main([str(RQ1_2MS), "--merge", "--into", str(copy)]) == 0
    rows = json.loads((copy / "results.json").read_text())
    f_rows = sorted((row["cell"], row["seed"]) for row in rows if row["cell"].startswith("rq1/"))
    assert f_rows == [(f"rq1/{factor}", seed) for factor in
                      ("gravity", "lateral_friction", "mass", "size", "spinning_friction")
                      for seed in (0, 1, 2)]
    assert "\nlevels: [0, 4]\n" in (copy / "config.yaml").read_text()
    assert (copy / "plots" / "rq1_mass" / "xy_paths.png").is_file()
    assert "| F |" in (copy / "table.md").read_text()
    rq5 = DOCS.parent / "rq5_cem_default"
    assert publish.main([str(rq5), "--merge", "--into", str(copy)]) == 2
    assert "only seeds of the same research question" in capsys.readouterr().err
