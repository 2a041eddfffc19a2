"""The conclusions table (cc_drake.experiment.conclusions) on hand-made results, where
each verdict is known."""

from pathlib import Path

import pytest

from cc_drake.experiment.conclusions import conclusions, conclusions_markdown
from cc_drake.scenarios import get_scenario
from cc_drake.viz.results import ResultsFolder

FACTORS = ("mass", "size", "lateral_friction", "spinning_friction", "gravity")


def folder(rq, planner, cells, name=None):
    """A ResultsFolder: cells {cell: [(F1, S) per seed]}, 10 + 10 test cubes each."""
    rows = [{"rq": rq, "cell": cell, "planner": planner, "seed": seed, "f1": f1,
             "silhouette": s, "reward": f1 + 0.1 * s}
            for cell, values in cells.items() for seed, (f1, s) in enumerate(values)]
    scenarios = {cell: get_scenario(cell) for cell in cells}
    return ResultsFolder(path=Path(name or f"{rq}_{planner}"), config={"rq": rq,
                         "planner": planner}, rows=rows, scenarios=scenarios)


@pytest.fixture(scope="module")
def table():
    rq1_cem = folder("rq1", "cem", {f"rq1/{f}": [(1.0, 0.80)] * 3 for f in FACTORS})
    # PPO: every S 0.05 higher; gravity misassigns 3 cubes on every seed (F1 20/23).
    rq1_ppo = folder("rq1", "ppo", {f"rq1/{f}": [(20 / 23 if f == "gravity" else 1.0,
                                                  s) for s in (0.84, 0.85, 0.86)]
                                    for f in FACTORS})
    rq3_cem = folder("rq3", "cem", {**{f"rq1/{f}": [(1.0, 0.80)] * 3 for f in FACTORS},
                                    **{f"rq3/{f}/4": [(1.0, 0.60)] * 3 for f in FACTORS}})
    rq1_again = folder("rq1", "cem", {"rq1/mass": [(0.0, -1.0)]}, name="rq1_cem_other")
    return {row.key: row for row in conclusions([rq1_cem, rq1_ppo, rq3_cem, rq1_again])}, (
        conclusions_markdown([rq1_cem, rq1_ppo, rq3_cem, rq1_again]))


def test_an_f1_claim_with_every_cube_right_on_three_seeds_is_supported_or_not_resolved(table):
    rows, _ = table
    row = rows["rq1_f1"]
    # 9 cells with 60/60 right (Clopper-Pearson lower end 0.025^(1/60) = 0.940 > 0.9);
    # PPO gravity 51/60 right, [0.73, 0.93]: not resolved, and 0.85 < 0.9 never will be.
    assert row.verdict == "not resolved" and row.seeds == "—"
    assert row.estimate.startswith("9 of 10 cells with the interval above 0.9; lowest: "
                                   "PPO `rq1/gravity` 51/60 cubes right [0.73, 0.93]")


def test_a_constant_difference_settles_its_sign(table):
    rows, _ = table
    # S(PPO) - S(CEM) = 0.04, 0.05, 0.06 per factor: mean 0.05 over 15 pairs.
    row = rows["ppo_vs_cem"]
    assert row.verdict == "supported" and "+0.050" in row.estimate and "15 cell × seed" in \
        row.estimate


def test_the_change_of_s_and_the_papers_magnitude(table):
    rows, _ = table
    row = rows["rq3_s_falls_cem"]
    # (0.6 - 0.8) / 0.8 = -25 % for every factor and every resample.
    assert row.verdict == "supported"
    assert row.estimate.startswith("-25.0 % [-25.0, -25.0] over 5 factors; the paper's "
                                   "-24.4 % is outside it")
    assert rows["rq3_s_falls_ppo"].verdict == "not run"
    assert rows["rq5_identified"].verdict == "not run"


def test_the_markdown_names_the_folder_it_left_out(table):
    _, page = table
    assert page.startswith("## The paper's conclusions, tested\n\n")
    assert "Not used (a folder of the same research question and planner came first): " \
        "`rq1_cem_other`." in page
    assert page.count("\n| ") == 1 + 13  # the header, one row per conclusion
