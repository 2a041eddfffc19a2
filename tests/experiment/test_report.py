"""``cc-drake report`` through the CLI entry point, on hand-written results folders."""

import os
from pathlib import Path

import numpy as np
import pytest
import yaml
from test_tables import FACTORS, line_of, positions, write_results_folder

from cc_drake.cli import main
from cc_drake.experiment.checkpoint import CheckpointStore
from cc_drake.experiment.config import resolve_config
from cc_drake.planners.protocol import IterationRow
from cc_drake.viz.plots import episodes_so_far

RQ1_CELLS = {f"rq1/{f}": s for f, s in zip(FACTORS, (0.95, 0.85, 0.75, 0.65, 0.55), strict=True)}


@pytest.fixture
def rq1_folders(tmp_path):
    """CEM and PPO folders of RQ1, no table.md."""
    cem, ppo = tmp_path / "runs" / "rq1_cem", tmp_path / "runs" / "rq1_ppo"
    write_results_folder(cem, rq="rq1", planner="cem", cells=RQ1_CELLS)
    write_results_folder(ppo, rq="rq1", planner="ppo",
                         cells={cell: s - 0.05 for cell, s in RQ1_CELLS.items()})
    return cem, ppo


def report(tmp_path, *folders):
    out = tmp_path / "site" / "report.md"
    assert main(["report", *map(str, folders), "--out", str(out)]) == 0
    return out, out.read_text()


def test_cem_and_ppo_folders_of_rq1_are_merged_side_by_side(tmp_path, rq1_folders):
    cem, ppo = rq1_folders
    assert not (cem / "table.md").exists() and not (ppo / "table.md").exists()
    out, page = report(tmp_path, ppo, cem)  # PPO given first: CEM still comes first
    assert page.count("## RQ1, full range (the paper's Table 2)") == 1
    assert line_of(page, "| causal factor").startswith(
        "| causal factor |  | range | CEM F1 | CEM clustering score | "
        "CEM seeds (degenerate/failed) | PPO F1 | PPO clustering score | "
        "PPO seeds (degenerate/failed) |")
    # Intervals, by hand. F1 1.0 and 0.9 on 10 + 10 test cubes: 20 and 18 right (0.9 is
    # TP 9, FP 1), 38 of 40: Clopper-Pearson [0.83, 0.99]. S 0.95, 0.85: mean 0.9, sd
    # 0.0707, t(0.975, 1) = 12.71: 0.9 ± 0.635, clipped to 1.
    assert line_of(page, "| Mass |") == (
        "| Mass | F | [0.01,0.1733][0.3367,0.5] | 0.95 ± 0.05 [0.83, 0.99] (paper 1.00) | "
        "0.900 ± 0.050 [0.265, 1.000] (paper 0.909) | 2 (1/0) | 0.95 ± 0.05 [0.83, 0.99] "
        "(paper 1.00) | 0.850 ± 0.050 [0.215, 1.000] (paper 0.836) | 2 (1/0) |")
    # Mean over 5 factors, each cell's seeds ±0.05 from its mean: a resample moves it by
    # 0.01 (Binomial(10, 1/2) - 5); P(<= -3) = 5.5 %, P(<= -4) = 1.1 %: [0.670, 0.730].
    assert line_of(page, "| mean ± std over factors |") == (
        "| mean ± std over factors |  |  |  | 0.700 ± 0.158 [0.670, 0.730] (paper 0.896 ± "
        "0.038) |  |  | 0.650 ± 0.158 [0.620, 0.680] (paper 0.873 ± 0.045) |  |")
    assert "In brackets after the std: the 95 % interval." in page
    folders = ["- `rq1_cem`: CEM, profile quick, seeds 0..1 (2), budget 2 plans × 3 "
               "iterations, objects fit 2+2, eval 2+2, test 2+2, 10 finished cell × seed "
               "in 5 cells", "- `rq1_ppo`: PPO, profile quick, seeds 0..1 (2), budget 6 PPO "
               "iterations"]
    assert positions(page, folders) == sorted(positions(page, folders))
    link = line_of(page, "- `rq1_cem` rq1_mass: ")
    assert link == "- `rq1_cem` rq1_mass: [xy_paths](../runs/rq1_cem/plots/rq1_mass/xy_paths.png)"
    target = link.partition("(")[2].rstrip(")")
    assert (out.parent / target).resolve() == (cem / "plots/rq1_mass/xy_paths.png").resolve()


def test_one_section_per_research_question_in_order(tmp_path, rq1_folders):
    rq2 = tmp_path / "runs" / "rq2_cem"
    write_results_folder(rq2, rq="rq2", planner="cem",
                         cells={"rq1/mass": 0.85, "rq2/mass/L/6": 0.93, "rq2/mass/R/6": 0.95})
    _, page = report(tmp_path, rq2, rq1_folders[0])
    sections = ["## RQ1, full range", "## RQ2, granularity", "### Every level run",
                "### Change of the clustering score from F"]
    assert positions(page, sections) == sorted(positions(page, sections))
    # F seeds 0.85, 0.75; L6 seeds 0.93, 0.83. The extreme resamples (F 0.85 with L6
    # 0.83; F 0.75 with L6 0.93) each have probability 1/16 > 2.5 %: the interval is
    # [(0.83 - 0.85) / 0.85, (0.93 - 0.75) / 0.75] = [-2.4 %, +24.0 %].
    assert "| L | 6 | +10.0 % [-2.4, +24.0] over 1 factor (paper +5.6 %) |" in page


def test_two_folders_of_one_planner_stay_apart(tmp_path, rq1_folders):
    other = tmp_path / "elsewhere" / "rq1_cem_4ms"
    write_results_folder(other, rq="rq1", planner="cem", cells={"rq1/mass": 0.5})
    _, page = report(tmp_path, rq1_folders[0], other)
    header = line_of(page, "| causal factor")
    assert "| CEM (rq1_cem) F1 |" in header and "| CEM (rq1_cem_4ms) F1 |" in header
    assert line_of(page, "| Mass |").endswith(
        "| 0.900 ± 0.050 [0.265, 1.000] (paper 0.909) | 2 (1/0) | 0.95 ± 0.05 [0.83, 0.99] "
        "(paper 1.00) | 0.450 ± 0.050 [-0.185, 1.000] (paper 0.909) | 2 (1/0) |")


def test_bad_folders_are_exit_code_2_naming_the_path(tmp_path, rq1_folders, capsys):
    out = str(tmp_path / "report.md")
    assert main(["report", "--out", out]) == 2
    assert "no results folder given" in capsys.readouterr().err
    not_results = tmp_path / "fidelity_shared"
    not_results.mkdir()
    (not_results / "fidelity.json").write_text("{}")
    assert main(["report", str(rq1_folders[0]), str(not_results), "--out", out]) == 2
    assert f"{not_results}: not a results folder" in capsys.readouterr().err
    empty = tmp_path / "empty"
    write_results_folder(empty, rq="rq1", planner="cem", cells={"rq1/mass": 0.9})
    (empty / "results.json").write_text("[]")
    assert main(["report", str(empty), "--out", out]) == 2
    assert f"{empty}: no finished cell x seed yet" in capsys.readouterr().err
    assert main(["report", str(rq1_folders[0]), os.path.join(str(rq1_folders[0]), "."),
                 "--out", out]) == 2
    assert "given twice" in capsys.readouterr().err
    assert not Path(out).exists()


def write_search(folder, *, planner, cells_seeds):
    """The runner's config.yaml (2 plans x 3 iterations, 2 + 2 fit and eval objects) and
    iterations.csv (through its checkpoint store) for ``{cell folder: [seed, ...]}``:
    CEM 3 iterations, PPO 2 updates, rewards rising with the iteration."""
    config = resolve_config(rq="rq1", planner=planner, profile="quick", seeds=2, n_plans=2,
                            n_iterations=3, objects=2)
    (folder / "config.yaml").write_text(config.to_yaml())
    count = 3 if planner == "cem" else 2
    for cell, seeds in cells_seeds.items():
        for seed in seeds:
            store = CheckpointStore(folder / "cells" / cell / f"seed_{seed}",
                                    identity={"cell": cell, "seed": seed, "planner": planner})
            for iteration, reward in enumerate(np.linspace(0.9, 1.05, count) - 0.01 * seed):
                store.save({planner: {}}, IterationRow(
                    iteration=iteration, best_reward=reward, mean_reward=reward - 0.2,
                    elite_rewards=(reward,) * (planner == "cem"), f1=1.0,
                    silhouette=10 * (reward - 1), best_so_far=reward, n_failed=0, seconds=1.0))
    return yaml.safe_load((folder / "config.yaml").read_text())


def test_cells_both_planners_ran_get_one_curve_figure_linked_in_their_section(
        tmp_path, rq1_folders):
    cem, ppo = rq1_folders
    cem_config = write_search(cem, planner="cem", cells_seeds={
        name: [0, 1] for name in ("rq1_mass", "rq1_size", "rq1_gravity")})
    ppo_config = write_search(ppo, planner="ppo",
                              cells_seeds={"rq1_mass": [0, 1], "rq1_size": [1]})
    # the x axis: episodes when each iteration ended, 2 plans (CEM) or 3 batch episodes
    # (PPO's update) x 8 fit + eval objects: the budgets meet at 48
    np.testing.assert_array_equal(episodes_so_far(cem_config, np.arange(3)), [16, 32, 48])
    np.testing.assert_array_equal(episodes_so_far(ppo_config, np.arange(2)), [24, 48])
    out, page = report(tmp_path, ppo, cem)
    curves = out.parent / "report_curves" / "rq1"
    assert sorted(p.name for p in curves.rglob("*") if p.is_file()) == [
        "rq1_mass.png", "rq1_size.png"]  # gravity: CEM only
    section = page.partition("### Search curves, CEM and PPO at equal simulation budget")[2]
    assert section and section.index("- `rq1_mass`") < section.index("### Plots")
    for cell in ("rq1_mass", "rq1_size"):
        link = line_of(page, f"- `{cell}`: [search curves](")
        assert link == f"- `{cell}`: [search curves](report_curves/rq1/{cell}.png)"
        png = out.parent / link.partition("(")[2].rstrip(")")
        assert png.resolve() == (curves / f"{cell}.png").resolve()
        assert png.read_bytes().startswith(b"\x89PNG\r\n\x1a\n") and png.stat().st_size > 10_000
    assert "rq1_gravity`: [search curves]" not in page


def test_folders_of_one_planner_get_no_curves(tmp_path, rq1_folders):
    cem, ppo = rq1_folders
    write_search(cem, planner="cem", cells_seeds={"rq1_mass": [0]})
    out, page = report(tmp_path, cem)
    assert "Search curves" not in page and not (out.parent / "report_curves").exists()
    _, both = report(tmp_path, cem, ppo)  # PPO without iterations.csv: nothing to pair
    assert "Search curves" not in both and not (out.parent / "report_curves").exists()


def test_a_folder_without_its_budget_gets_a_note_not_a_failed_report(tmp_path, rq1_folders):
    cem, ppo = rq1_folders
    write_search(cem, planner="cem", cells_seeds={"rq1_mass": [0]})
    write_search(ppo, planner="ppo", cells_seeds={"rq1_mass": [0]})
    config = yaml.safe_load((ppo / "config.yaml").read_text())
    del config["ppo"]["episodes_per_update"]
    (ppo / "config.yaml").write_text(yaml.safe_dump(config))
    out, page = report(tmp_path, cem, ppo)
    assert line_of(page, "Not drawn: ") == (
        f"Not drawn: {ppo}: config: ppo.episodes_per_update = None is not an integer >= 1.")
    assert "| Mass |" in page and not (out.parent / "report_curves").exists()
