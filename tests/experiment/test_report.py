"""``cc-drake report`` through the CLI entry point, on hand-written results folders."""

import os
from pathlib import Path

import pytest
from test_tables import FACTORS, line_of, positions, write_results_folder

from cc_drake.cli import main

RQ1_CELLS = {f"rq1/{f}": s for f, s in zip(FACTORS, (0.95, 0.85, 0.75, 0.65, 0.55), strict=True)}


@pytest.fixture
def rq1_folders(tmp_path):
    """CEM (new keys) and PPO (legacy keys c, s, r) folders of RQ1, no table.md."""
    cem, ppo = tmp_path / "runs" / "rq1_cem", tmp_path / "runs" / "rq1_ppo"
    write_results_folder(cem, rq="rq1", planner="cem", cells=RQ1_CELLS)
    write_results_folder(ppo, rq="rq1", planner="ppo", legacy=True,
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
    assert line_of(page, "| Mass |") == (
        "| Mass | F | [0.01,0.1733][0.3367,0.5] | 0.95 ± 0.05 (paper 1.00) | "
        "0.900 ± 0.050 (paper 0.909) | 2 (1/0) | 0.95 ± 0.05 (paper 1.00) | "
        "0.850 ± 0.050 (paper 0.836) | 2 (1/0) |")
    assert line_of(page, "| mean ± std over factors |") == (
        "| mean ± std over factors |  |  |  | 0.700 ± 0.158 (paper 0.896 ± 0.038) |  |  | "
        "0.650 ± 0.158 (paper 0.873 ± 0.045) |  |")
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
    assert "| L | 6 | +10.0 % over 1 factor (paper +5.6 %) |" in page


def test_two_folders_of_one_planner_stay_apart(tmp_path, rq1_folders):
    other = tmp_path / "elsewhere" / "rq1_cem_4ms"
    write_results_folder(other, rq="rq1", planner="cem", cells={"rq1/mass": 0.5})
    _, page = report(tmp_path, rq1_folders[0], other)
    header = line_of(page, "| causal factor")
    assert "| CEM (rq1_cem) F1 |" in header and "| CEM (rq1_cem_4ms) F1 |" in header
    assert line_of(page, "| Mass |").endswith(
        "| 0.900 ± 0.050 (paper 0.909) | 2 (1/0) | 0.95 ± 0.05 (paper 1.00) | "
        "0.450 ± 0.050 (paper 0.909) | 2 (1/0) |")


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
