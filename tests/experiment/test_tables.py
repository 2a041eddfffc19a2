"""The paper's tables from tiny hand-written results folders (no simulation).

Each folder has two seeds per cell; seed 1 of the first cell is degenerate and seed 1 of
the second cell had failed episodes, so the seed counts of the tables are checked too.
"""

import csv
import json

import numpy as np
import pytest
import yaml

from cc_drake.experiment.layout import cell_folder_name
from cc_drake.experiment.paper import (
    PAPER_TEXT_SUMMARIES,
    cell_metadata,
    format_range_groups,
    paper_range,
    paper_results,
    paper_values,
    range_text,
)
from cc_drake.experiment.results import (
    RESULT_COLUMNS,
    SCORES,
    SUMMARY_COLUMNS,
    render_table,
    summarize,
    write_results,
)
from cc_drake.experiment.tables import mean_relative_change, mean_std_over_factors
from cc_drake.scenarios import get_scenario, scenario_to_yaml
from cc_drake.viz.results import read_results_folder

FACTORS = ("mass", "size", "lateral_friction", "spinning_friction", "gravity")
LABELS = ("Mass", "Size", "Lateral Friction", "Spinning Friction", "Gravity")


def write_results_folder(out, *, rq, planner, cells, keys=SCORES, results_json=True):
    """A results folder as the runner leaves it, without table.md or summary.csv.

    cells: {cell: clustering score of seed 0}; seed 1 scores 0.1 less, F1 is 1.0 and
    0.9. Seed 1 of the first cell is degenerate, seed 1 of the second had 3 failed
    episodes. keys: the names of F1, silhouette and reward in results.json and
    test_scores.json.
    """
    config = {"rq": rq, "planner": planner, "profile": "quick", "factor": None, "seed": 0,
              "seeds": 2, "cem": {"n_plans": 2, "n_iterations": 3},
              "ppo": {"n_iterations": 6}, "objects": {"fit": [2, 2], "eval": [2, 2],
                                                      "test": [2, 2]}}
    out.mkdir(parents=True)
    (out / "config.yaml").write_text(yaml.safe_dump(config))
    rows = []
    for position, (cell, silhouette) in enumerate(cells.items()):
        for seed in (0, 1):
            f1, s = 1.0 - 0.1 * seed, silhouette - 0.1 * seed
            row = {"rq": rq, "cell": cell, "factor": cell_metadata(cell)["factor"],
                   "planner": planner, "seed": seed, keys[0]: f1, keys[1]: s,
                   keys[2]: f1 + 0.1 * s, "best_search_reward": 1.0, "seconds": 1.0}
            folder = out / "cells" / cell_folder_name(cell) / f"seed_{seed}"
            folder.mkdir(parents=True)
            (folder / "scenario.yaml").write_text(scenario_to_yaml(get_scenario(cell)))
            scores = dict(row, degenerate="one cluster" if (position, seed) == (0, 1) else None,
                          n_failed=3 if (position, seed) == (1, 1) else 0)
            (folder / "test_scores.json").write_text(json.dumps(scores))
            rows.append(row)
        plots = out / "plots" / cell_folder_name(cell)
        plots.mkdir(parents=True)
        (plots / "xy_paths.png").write_bytes(b"\x89PNG\r\n\x1a\n")
    if results_json:
        (out / "results.json").write_text(json.dumps(rows))
    return rows


def table_of(tmp_path, rq, cells, planner="cem", name="run"):
    out = tmp_path / name
    rows = write_results_folder(out, rq=rq, planner=planner, cells=cells)
    table = write_results(out, rows, rq=rq)
    assert (out / "table.md").read_text() == table
    return out, table


def line_of(table, start):
    (line,) = [line for line in table.splitlines() if line.startswith(start)]
    return line


def positions(table, starts):
    return [table.index(start) for start in starts]


def test_rq1_table_is_the_papers_table_2_with_the_mean_over_factors(tmp_path):
    cells = {f"rq1/{f}": s for f, s in zip(FACTORS, (0.95, 0.85, 0.75, 0.65, 0.55), strict=True)}
    out, table = table_of(tmp_path, "rq1", cells)
    assert "Table 2" in table
    assert line_of(table, "| causal factor").startswith(
        "| causal factor |  | range | CEM F1 | CEM clustering score | "
        "CEM seeds (degenerate/failed) |")
    starts = [f"| {label} | F |" for label in LABELS] + ["| mean ± std over factors |"]
    assert positions(table, starts) == sorted(positions(table, starts))
    assert line_of(table, "| Mass |") == (
        "| Mass | F | [0.01,0.1733][0.3367,0.5] | 0.95 ± 0.05 (paper 1.00) | "
        "0.900 ± 0.050 (paper 0.909) | 2 (1/0) |")
    assert line_of(table, "| Size |").endswith("| 0.800 ± 0.050 (paper 0.879) | 2 (0/1) |")
    assert "| Gravity | F | [-1.0,-4.5][-8.0,-11.5] |" in table
    # per-factor means 0.9 ... 0.5: mean 0.7, sample std sqrt(0.1 / 4) = 0.158
    assert line_of(table, "| mean ± std over factors") == (
        "| mean ± std over factors |  |  |  | 0.700 ± 0.158 (paper 0.896 ± 0.038) |  |")
    with open(out / "summary.csv", newline="") as stream:
        summary = list(csv.DictReader(stream))
    assert list(summary[0]) == list(SUMMARY_COLUMNS)
    mass = summary[0]
    assert (mass["n_seeds"], mass["n_degenerate"], mass["n_failed_seeds"]) == ("2", "1", "0")
    assert (mass["range"], mass["paper_range"], mass["range_matches_paper"]) == (
        "[0.01,0.1733][0.3367,0.5]", "[0.01,0.1733][0.3367,0.5]", "True")
    results = json.loads((out / "results.json").read_text())
    assert set(RESULT_COLUMNS) <= set(results[0])
    assert [r["degenerate"] for r in results[:2]] == [None, "one cluster"]
    assert [r["n_failed"] for r in results[2:4]] == [0, 3]


def test_rq2_table_has_the_f_l_r_rows_every_level_and_the_comparison(tmp_path):
    cells = {"rq1/mass": 0.85, "rq1/size": 0.55, "rq2/mass/L/3": 0.93, "rq2/mass/L/6": 0.9,
             "rq2/mass/R/6": 0.45, "rq2/size/L/6": 0.6}
    _, table = table_of(tmp_path, "rq2", cells)
    main, _, rest = table.partition("## Every level run")
    levels, _, comparison = rest.partition("## Change of the clustering score from F")
    starts = ["| Mass | F |", "|  | L | [0.01,0.0102][0.0104,0.0107] |",
              "|  | R | [0.4993,0.4996][0.4998,0.5] |", "| Size | F |",
              "|  | L | [0.05,0.05002][0.05005,0.05007] |", "|  | R | [0.09993,",
              "| Lateral Friction | F |", "| Gravity | F |"]
    assert positions(main, starts) == sorted(positions(main, starts))
    assert line_of(main, "| Mass | F |").endswith(
        "| 0.95 ± 0.05 (paper 1.00) | 0.800 ± 0.050 (paper 0.909) | 2 (1/0) |")
    assert line_of(main, "|  | L | [0.01,").endswith("| 0.850 ± 0.050 (paper 0.910) | 2 (0/0) |")
    assert line_of(main, "|  | R | [0.09993,").endswith(
        "| — (paper 1.00) | — (paper 0.996) | — |")
    level_rows = ["| Mass | F | 0 |", "| Mass | L | 3 |", "| Mass | L | 6 |", "| Mass | R | 6 |",
                  "| Size | F | 0 |", "| Size | L | 6 |"]
    assert positions(levels, level_rows) == sorted(positions(levels, level_rows))
    assert "| Size | R |" not in levels  # not run: no row in the every-level table
    assert "(paper —)" in line_of(levels, "| Mass | L | 3 |")
    assert "[0.01,0.016][0.0221,0.0281]" in line_of(levels, "| Mass | L | 3 |")
    assert "(S_level − S_F) / S_F" in comparison
    # L6 vs F: mass 0.85 / 0.80, size 0.55 / 0.50 -> +6.25 %, +10 %; R6: mass 0.40 / 0.80
    assert line_of(comparison, "| L | 6 |") == "| L | 6 | +8.1 % over 2 factors (paper +5.6 %) |"
    assert line_of(comparison, "| R | 6 |") == "| R | 6 | -50.0 % over 1 factor (paper +6.7 %) |"
    assert line_of(comparison, "| L | 3 |") == "| L | 3 | +10.0 % over 1 factor |"


def test_legacy_rq2_folders_take_the_f_row_from_level_0(tmp_path):
    cells = {"rq2/mass/L/0": 0.85, "rq2/mass/L/6": 0.95}
    _, table = table_of(tmp_path, "rq2", cells)
    assert line_of(table, "| Mass | F |").endswith("| 0.800 ± 0.050 (paper 0.909) | 2 (1/0) |")
    assert "| Mass | L | 0 |" in table
    assert line_of(table, "| L | 6 |") == "| L | 6 | +12.5 % over 1 factor (paper +5.6 %) |"
    _, only_level_6 = table_of(tmp_path, "rq2", {"rq2/gravity/R/6": 0.9}, name="level6")
    assert line_of(only_level_6, "| Gravity | F |").endswith(
        "| — (paper 1.00) | — (paper 0.896) | — |")
    assert line_of(only_level_6, "| R | 6 |") == "| R | 6 | — (paper +6.7 %) |"


def test_rq3_table_has_f_and_g_rows_and_the_change_to_the_finest_gap(tmp_path):
    cells = {"rq1/spinning_friction": 0.85, "rq3/spinning_friction/4": 0.65,
             "rq3/spinning_friction/2": 0.75}
    _, table = table_of(tmp_path, "rq3", cells)
    assert "Table 4" in table
    main = table.partition("## Every level run")[0]
    assert line_of(main, "| Spinning Friction | F |")
    assert line_of(main, "|  | G | [0.001,0.4901][0.5109,1.0] |").endswith(
        "| 0.600 ± 0.050 (paper 0.600) | 2 (0/1) |")
    assert positions(main, ["| Mass | F |", "|  | G | [0.01,0.2499]", "| Spinning Friction |"]) \
        == sorted(positions(main, ["| Mass | F |", "|  | G | [0.01,0.2499]",
                                   "| Spinning Friction |"]))
    levels = ["| Spinning Friction | F (0) |", "| Spinning Friction | 2 |",
              "| Spinning Friction | 4 |"]
    assert positions(table, levels) == sorted(positions(table, levels))
    assert line_of(table, "| 4 |") == "| 4 | -25.0 % over 1 factor (paper -24.4 %) |"


def test_rq4_tables_are_the_papers_matrices(tmp_path):
    cells = {"rq4/size/mass": 0.85, "rq4/spinning_friction/size": 0.75}
    _, table = table_of(tmp_path, "rq4", cells)
    headings = ["## CEM: F1 (the paper's Table 5)",
                "## CEM: clustering score (the paper's Table 6)",
                "## CEM: seeds (degenerate/failed)"]
    assert positions(table, headings) == sorted(positions(table, headings))
    f1, clust, seeds = (table.partition(heading)[2].partition("## ")[0] for heading in headings)
    header = "| main \\ secondary | Mass | Size | Lat. Frict. | Spin. Frict. | Gravity |"
    assert header in f1
    rows = ["| Mass |", "| Size |", "| Lat. Frict. |", "| Spin. Frict. |", "| Gravity |"]
    assert positions(f1, rows) == sorted(positions(f1, rows))
    assert line_of(f1, "| Mass |") == (
        "| Mass |  | — (paper 0.85) | — (paper 0.95) | — (paper 1.00) |  |")
    assert line_of(clust, "| Size |").startswith("| Size | 0.800 ± 0.050 (paper 0.804) |  |")
    assert line_of(seeds, "| Size |").startswith("| Size | 2 (1/0) |  |")
    assert line_of(seeds, "| Spin. Frict. |") == "| Spin. Frict. | — | 2 (0/1) | — |  | — |"
    assert "- size/mass: size:[0.05,0.0667][0.0833,0.1] mass:[0.01,0.1733][0.3367,0.5]" in table
    assert "- spinning_friction/size: spinning_friction:[0.001,0.334][0.667,1.0] size:" in table


def test_rq5_table_has_c1_to_c6_with_the_papers_models_and_ranges(tmp_path):
    _, table = table_of(tmp_path, "rq5", {"rq5/C1": 0.85, "rq5/C5": 0.7})
    labels = [f"| C{n} " for n in range(1, 7)]
    assert positions(table, labels) == sorted(positions(table, labels))
    assert line_of(table, "| C1 ") == (
        "| C1 G→L, cluster G | G:[-1.0,-4.5][-8.0,-11.5] L:[0.1,0.28][0.46,0.64][0.82,1.0] | "
        "0.95 ± 0.05 (paper 1.00) | 0.800 ± 0.050 (paper 0.848) | 2 (1/0) |")
    assert line_of(table, "| C5 ").startswith(
        "| C5 G→L,S given G1,S1, cluster L | G:[-1.0,-4.5] L:[0.1,0.28][0.46,0.64] "
        "S:[0.001,0.2008] |")
    assert line_of(table, "| C6 ") == (
        "| C6 G→L,S given G1,L1, cluster S | — | — (paper 0.95) | — (paper 0.927) | — |")


def test_cells_outside_the_layout_are_listed_not_hidden(tmp_path):
    _, table = table_of(tmp_path, "rq4", {"rq4/size/mass": 0.85, "rq1/mass": 0.9})
    others = table.partition("## Other cells")[2]
    assert line_of(others, "| `rq1/mass` |").endswith("| 0.850 ± 0.050 (paper 0.909) | 2 (0/1) |")


def test_a_range_that_differs_from_the_papers_shows_both():
    rows = [{"rq": "rq1", "cell": "rq1/mass", "factor": "mass", "planner": "cem", "seed": 0,
             "f1": 1.0, "silhouette": 0.9, "reward": 1.09}]
    (row,) = summarize(rows, scenarios={"rq1/mass": get_scenario("rq3/mass/4")})
    assert row["range_matches_paper"] is False
    assert "| Mass | F | [0.01,0.2499][0.2601,0.5] (paper [0.01,0.1733][0.3367,0.5]) |" \
        in render_table("rq1", [row])
    assert (row["n_degenerate"], row["n_failed_seeds"]) == (None, None)
    assert "| 1 (?/?) |" in render_table("rq1", [row])


@pytest.mark.parametrize("cell", [f"rq1/{f}" for f in FACTORS]
                         + [f"rq2/{f}/{c}/6" for f in FACTORS for c in "LR"]
                         + [f"rq3/{f}/4" for f in FACTORS])
def test_our_scenarios_have_the_papers_ranges(cell):
    assert range_text(get_scenario(cell)) == format_range_groups(paper_range(cell))


def test_rq4_ranges_name_their_factors_and_rq5_ranges_use_the_papers_letters():
    assert range_text(get_scenario("rq4/spinning_friction/gravity")) == (
        "spinning_friction:[0.001,0.334][0.667,1.0] gravity:[-1.0,-4.5][-8.0,-11.5]")
    assert range_text(get_scenario("rq5/C1")).startswith("G:[-1.0,-4.5][-8.0,-11.5] L:")


def test_the_papers_text_numbers_are_our_statistics_of_its_tables():
    for planner in ("cem", "ppo"):
        values = [paper_values(f"rq1/{f}", planner)[1] for f in FACTORS]
        mean, std = mean_std_over_factors(values)
        assert (round(mean, 3), round(std, 3)) == PAPER_TEXT_SUMMARIES["rq1_silhouette_mean_std"][planner]
        base = {f: paper_values(f"rq1/{f}", planner)[1] for f in FACTORS}
        for chain in "LR":
            level_6 = {f: paper_values(f"rq2/{f}/{chain}/6", planner)[1] for f in FACTORS}
            percent, used, _ = mean_relative_change(base, level_6)
            expected = PAPER_TEXT_SUMMARIES["rq2_silhouette_change_percent"][planner][chain]
            assert round(percent, 1) == expected and len(used) == 5
        gap_4 = {f: paper_values(f"rq3/{f}/4", planner)[1] for f in FACTORS}
        percent, _, _ = mean_relative_change(base, gap_4)
        assert round(percent, 1) == PAPER_TEXT_SUMMARIES["rq3_silhouette_change_percent"][planner]
    assert paper_results()["rq1_full_range"]["_summary"]["cem_mean_clust"] == "0.896 +- 0.038"


def test_relative_change_leaves_out_a_non_positive_base():
    percent, used, left_out = mean_relative_change({"mass": -0.2, "size": 0.5, "gravity": 0.4},
                                                   {"mass": 0.5, "size": 0.6})
    assert (used, left_out) == (["size"], ["mass"])
    assert percent == pytest.approx(20.0)
    assert mean_relative_change({"mass": 0.5}, {"size": 0.5})[0] is None


def test_results_files_name_the_scores_f1_silhouette_and_reward_only(tmp_path):
    out = tmp_path / "run"
    rows = write_results_folder(out, rq="rq1", planner="cem", cells={"rq1/mass": 0.9})
    write_results(out, rows, rq="rq1")
    written = json.loads((out / "results.json").read_text())
    assert {"f1", "silhouette", "reward"} <= set(written[0])
    assert np.isclose(written[1]["reward"], 0.9 + 0.1 * 0.8)
    with open(out / "summary.csv", newline="") as stream:
        header = next(csv.reader(stream))
    assert {"silhouette_mean", "silhouette_std", "reward_mean", "reward_std",
            "paper_silhouette"} <= set(header)
    old = {"c", "s", "r", "clust_mean", "clust_std", "r_mean", "r_std", "paper_clust"}
    assert not old & (set(header) | set(written[0]))


def test_a_folder_with_the_old_score_names_is_refused_naming_the_row(tmp_path):
    out = tmp_path / "old"
    write_results_folder(out, rq="rq1", planner="cem", cells={"rq1/mass": 0.9},
                         keys=("c", "s", "r"))
    with pytest.raises(ValueError, match="row 0 of .*results.json lacks f1, silhouette, reward"):
        read_results_folder(out)


def test_rows_are_read_from_the_cells_without_results_json(tmp_path):
    out = tmp_path / "running"
    write_results_folder(out, rq="rq1", planner="ppo", cells={"rq1/size": 0.7},
                         results_json=False)
    folder = read_results_folder(out)
    assert sorted(row["seed"] for row in folder.rows) == [0, 1]
    assert folder.summary()[0]["range"] == "[0.05,0.0667][0.0833,0.1]"


def test_bad_input_is_a_clear_error_naming_the_path(tmp_path):
    with pytest.raises(ValueError, match="no finished cell x seed"):
        write_results(tmp_path, [], rq="rq1")
    with pytest.raises(ValueError, match="rq1: no summary rows"):
        render_table("rq1", [])
    with pytest.raises(ValueError, match="rq 'rq9' is unknown"):
        render_table("rq9", summarize([{"rq": "rq1", "cell": "rq1/mass", "planner": "cem",
                                        "seed": 0, "f1": 1.0, "silhouette": 0.9,
                                        "reward": 1.09}]))
    with pytest.raises(ValueError, match="'rq2/mass/L' is not a built-in scenario name"):
        cell_metadata("rq2/mass/L")
    not_results = tmp_path / "fidelity"
    not_results.mkdir()
    with pytest.raises(ValueError, match=f"{not_results}: not a results folder"):
        read_results_folder(not_results)
    with pytest.raises(FileNotFoundError, match="nowhere: no such folder"):
        read_results_folder(tmp_path / "nowhere")
    empty = tmp_path / "empty"
    write_results_folder(empty, rq="rq1", planner="cem", cells={"rq1/mass": 0.9})
    (empty / "results.json").write_text("[]")
    with pytest.raises(ValueError, match=f"{empty}: no finished cell x seed yet"):
        read_results_folder(empty)
    (empty / "results.json").write_text('[{"cell": "rq1/mass"}]')
    with pytest.raises(ValueError, match="row 0 of .*results.json lacks rq, planner, seed"):
        read_results_folder(empty)
