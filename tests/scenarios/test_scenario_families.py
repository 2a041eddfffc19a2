"""The generated families equal the paper's tables (docs/design.md#scenarios).

The expected ranges are read from the paper's tables as data
(:func:`cc_drake.experiment.paper.paper_results`, Tables 2-4 and 9), written as
the paper writes them: gravity from -1.0 towards -11.5. A generated range
matches a printed one when each end rounds to the printed value at the number
of decimals the paper prints in that table row.
"""

import pytest

from cc_drake.experiment.paper import paper_results
from cc_drake.factors import FACTOR_NAMES
from cc_drake.scenarios import (
    CHAINS,
    RQ2_LEVELS,
    RQ3_LEVELS,
    RQ4_PAIRS,
    gap_intervals,
    get_scenario,
    granularity_intervals,
    scenario_names,
    scenarios_for,
)

PAPER = paper_results()
PAPER_FACTORS = [factor for factor in PAPER["rq1_full_range"] if not factor.startswith("_")]
RQ5_LETTERS = {"G": "gravity", "L": "lateral_friction", "S": "spinning_friction"}


def decimals(number: float) -> int:
    text = repr(float(number))
    return len(text.split(".")[1]) if "." in text else 0


def assert_groups_match_printed(ours: list[list[float]], printed: list[list[float]]) -> None:
    """``ours``: [low, high] ranges; ``printed``: the paper's pairs in its order.

    The tolerance is half a unit of the last digit the paper prints in the row
    (a printed 0.5 next to 0.4998 is read to 4 decimals too)."""
    tolerance = 0.5 * 10.0 ** -max(decimals(x) for pair in printed for x in pair) + 1e-12
    assert len(ours) == len(printed), (ours, printed)
    for range_, pair in zip(ours, printed, strict=True):
        for value, expected in zip(sorted(range_), sorted(pair), strict=True):
            assert abs(value - expected) <= tolerance, (ours, printed)


def group_ranges(name: str, factor: str) -> list[list[float]]:
    scenario = get_scenario(name)
    assert [len(group.cells) for group in scenario.groups] == [1, 1]
    return [group.cells[0].ranges[factor] for group in scenario.groups]


def expected_rq2_cells(factor: str) -> list[str]:
    return [f"rq1/{factor}"] + [f"rq2/{factor}/{c}/{k}" for c in ("L", "R") for k in range(1, 7)]


def expected_rq3_cells(factor: str) -> list[str]:
    return [f"rq1/{factor}"] + [f"rq3/{factor}/{j}" for j in range(1, 5)]


def test_the_papers_factors_are_ours_in_the_same_order():
    assert PAPER_FACTORS == list(FACTOR_NAMES)
    assert list(PAPER["rq2_granularity_level6"]) == PAPER_FACTORS
    assert list(PAPER["rq3_gap_level4"]) == PAPER_FACTORS


def test_rq1_cells_and_groups_equal_the_paper():
    assert scenario_names("rq1") == [f"rq1/{factor}" for factor in PAPER_FACTORS]
    for factor in PAPER_FACTORS:
        printed = PAPER["rq1_full_range"][factor]["groups"]
        assert_groups_match_printed(group_ranges(f"rq1/{factor}", factor), printed)


def test_rq2_cells_and_level6_groups_equal_the_paper():
    names = scenario_names("rq2")
    assert names == [name for factor in PAPER_FACTORS for name in expected_rq2_cells(factor)]
    for factor, chains in PAPER["rq2_granularity_level6"].items():
        assert list(chains) == list(CHAINS)
        for chain, entry in chains.items():
            name = f"rq2/{factor}/{chain}/{max(RQ2_LEVELS)}"
            assert name in names
            assert_groups_match_printed(group_ranges(name, factor), entry["groups"])


def test_rq3_cells_and_level4_groups_equal_the_paper():
    names = scenario_names("rq3")
    assert names == [name for factor in PAPER_FACTORS for name in expected_rq3_cells(factor)]
    for factor, entry in PAPER["rq3_gap_level4"].items():
        name = f"rq3/{factor}/{max(RQ3_LEVELS)}"
        assert name in names
        assert_groups_match_printed(group_ranges(name, factor), entry["groups"])


def test_rq4_cells_are_the_18_pairs_of_the_paper_tables():
    tables = PAPER["rq4_multiple_factors"]
    pairs = [(main, secondary) for main, row in tables["cem_f1"].items() for secondary in row]
    assert len(pairs) == 18
    for table in ("cem_clust", "ppo_f1", "ppo_clust"):
        assert [(m, s) for m, row in tables[table].items() for s in row] == pairs
    assert list(RQ4_PAIRS) == pairs
    assert scenario_names("rq4") == [f"rq4/{main}/{secondary}" for main, secondary in pairs]
    assert ("mass", "gravity") not in RQ4_PAIRS and ("gravity", "mass") not in RQ4_PAIRS


def test_rq5_cells_and_ranges_equal_the_paper():
    clusterings = [name for name in PAPER["rq5_causal"] if name != "ranges"]
    assert scenario_names("rq5") == [f"rq5/{clustering}" for clustering in clusterings]
    printed = {RQ5_LETTERS[letter]: r for letter, r in PAPER["rq5_causal"]["ranges"].items()}
    for clustering in clusterings:
        model = get_scenario(f"rq5/{clustering}").causal_model
        assert {variable.factor for variable in model.variables} <= set(printed)
        for variable in model.variables:
            assert_groups_match_printed(variable.ranges, printed[variable.factor])


@pytest.mark.parametrize("factor", FACTOR_NAMES)
def test_level_0_of_rq2_and_rq3_is_rq1(factor):
    rq1 = group_ranges(f"rq1/{factor}", factor)
    assert group_ranges(f"rq2/{factor}/L/0", factor) == rq1
    assert group_ranges(f"rq2/{factor}/R/0", factor) == rq1
    for ours, expected in zip(group_ranges(f"rq3/{factor}/0", factor), rq1, strict=True):
        assert ours == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize("rq", ["rq2", "rq3"])
def test_the_f_cell_is_the_rq1_scenario_and_runs_once_per_factor(rq):
    scenarios = scenarios_for(rq)
    names = [scenario.name for scenario in scenarios]
    assert len(names) == len(set(names))
    assert [name for name in names if name.startswith("rq1/")] == scenario_names("rq1")
    assert not [name for name in names if name.endswith("/0")]
    for factor in FACTOR_NAMES:
        f_cell = scenarios[names.index(f"rq1/{factor}")]
        assert f_cell == get_scenario(f"rq1/{factor}")
        assert names[names.index(f"rq1/{factor}") + 1].startswith(f"{rq}/{factor}/")


@pytest.mark.parametrize("chain", ["L", "R"])
def test_rq2_each_level_partitions_one_group_of_the_previous(chain):
    side = 0 if chain == "L" else 1
    for level in range(6):
        parent = granularity_intervals("mass", chain, level)[side]
        child = granularity_intervals("mass", chain, level + 1)
        third = (parent[1] - parent[0]) / 3
        assert child[0] == pytest.approx((parent[0], parent[0] + third), rel=1e-12)
        assert child[1] == pytest.approx((parent[1] - third, parent[1]), rel=1e-12)


def test_rq3_gap_halves_at_every_level():
    gaps = [
        gap_intervals("size", level)[1][0] - gap_intervals("size", level)[0][1]
        for level in range(5)
    ]
    length = 0.1 - 0.05
    assert gaps == pytest.approx([length / (3 * 2**level) for level in range(5)], rel=1e-9)
    assert gaps[4] / (gap_intervals("size", 4)[0][1] - 0.05) == pytest.approx(0.0425, abs=5e-4)


def test_gravity_group_0_is_weak_gravity_as_in_the_paper():
    assert group_ranges("rq1/gravity", "gravity") == [[-4.5, -1.0], [-11.5, -8.0]]
    assert group_ranges("rq2/gravity/L/6", "gravity")[0][1] == -1.0
    assert group_ranges("rq2/gravity/R/6", "gravity")[1][0] == -11.5


def test_rq4_scenario_has_main_groups_of_rq1_and_the_secondary_thirds():
    scenario = get_scenario("rq4/lateral_friction/size")
    assert group_ranges("rq4/lateral_friction/size", "lateral_friction") == group_ranges(
        "rq1/lateral_friction", "lateral_friction"
    )
    assert scenario.secondary.factor == "size"
    assert scenario.secondary.ranges == group_ranges("rq1/size", "size")
    with pytest.raises(ValueError, match="mass/gravity pairs were not run"):
        get_scenario("rq4/mass/gravity")
    with pytest.raises(ValueError, match="factors must differ"):
        get_scenario("rq4/size/size")


def test_scenarios_for_returns_every_cell_in_order():
    assert [s.name for s in scenarios_for("rq1")] == [f"rq1/{f}" for f in FACTOR_NAMES]
    assert [s.name for s in scenarios_for("rq2", "size")] == expected_rq2_cells("size")
    assert len(scenarios_for("rq2")) == 5 * 13
    assert [s.name for s in scenarios_for("rq3", "gravity")] == expected_rq3_cells("gravity")
    assert len(scenarios_for("rq3")) == 5 * 5
    assert [s.name for s in scenarios_for("rq4", "gravity")] == [
        "rq4/gravity/size",
        "rq4/gravity/lateral_friction",
        "rq4/gravity/spinning_friction",
    ]
    assert len(scenarios_for("rq4")) == 18
    assert [s.name for s in scenarios_for("rq5")] == [f"rq5/C{i}" for i in range(1, 7)]


@pytest.mark.parametrize("rq", ["rq1", "rq2", "rq3", "rq4", "rq5"])
def test_scenario_names_lists_what_scenarios_for_runs(rq):
    assert scenario_names(rq) == [scenario.name for scenario in scenarios_for(rq)]
    if rq != "rq5":
        assert scenario_names(rq, "size") == [s.name for s in scenarios_for(rq, "size")]


def test_levels_and_chains_select_a_subset_in_the_papers_order():
    def names(rq, **options):
        return [s.name for s in scenarios_for(rq, "mass", **options)]

    assert names("rq2", levels=[6]) == ["rq2/mass/L/6", "rq2/mass/R/6"]
    assert names("rq2", levels=[6, 0, 6]) == ["rq1/mass", "rq2/mass/L/6", "rq2/mass/R/6"]
    assert names("rq2", levels=[0]) == ["rq1/mass"]
    assert names("rq2", chains=["R"]) == ["rq1/mass"] + [f"rq2/mass/R/{k}" for k in range(1, 7)]
    assert names("rq2", levels=(2, 1), chains=("R", "L")) == [
        "rq2/mass/L/1",
        "rq2/mass/L/2",
        "rq2/mass/R/1",
        "rq2/mass/R/2",
    ]
    assert names("rq2", levels=[0, 3], chains=["L"]) == ["rq1/mass", "rq2/mass/L/3"]
    assert names("rq3", levels=[4, 0]) == ["rq1/mass", "rq3/mass/4"]
    assert names("rq3", levels=range(1, 3)) == ["rq3/mass/1", "rq3/mass/2"]
    assert [s.name for s in scenarios_for("rq3", levels=[4])] == [
        f"rq3/{factor}/4" for factor in FACTOR_NAMES
    ]


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: scenarios_for("rq6"), "rq = 'rq6' is invalid"),
        (lambda: scenarios_for(None), "rq = None is invalid"),
        (lambda: scenarios_for("rq1", "color"), "unknown factor 'color'"),
        (lambda: scenarios_for("rq5", "gravity"), "no single main factor"),
        (lambda: scenarios_for("rq1", levels=[1]), "only rq2 and rq3 have levels"),
        (lambda: scenarios_for("rq4", levels=[0]), "only rq2 and rq3 have levels"),
        (lambda: scenarios_for("rq3", chains=["L"]), "chains = \\['L'\\] is invalid: only rq2"),
        (lambda: scenarios_for("rq5", chains=["R"]), "only rq2 has chains"),
        (lambda: scenarios_for("rq2", levels=[7]), "rq2: level 7 is invalid: .*levels 0..6"),
        (lambda: scenarios_for("rq3", levels=[5]), "rq3: level 5 is invalid: .*levels 0..4"),
        (lambda: scenarios_for("rq2", levels=[-1]), "level -1 is invalid"),
        (lambda: scenarios_for("rq2", levels=[1.0]), "level 1.0 is invalid: levels are integers"),
        (lambda: scenarios_for("rq3", levels=[True]), "level True is invalid"),
        (lambda: scenarios_for("rq3", levels=["4"]), "level '4' is invalid"),
        (lambda: scenarios_for("rq2", levels=6), "levels = 6 is invalid: give a list"),
        (lambda: scenarios_for("rq2", levels=[]), "levels = \\[\\] is invalid"),
        (lambda: scenarios_for("rq2", chains=["M"]), "chain 'M' is invalid"),
        (lambda: scenarios_for("rq2", chains="L"), "chains = 'L' is invalid: give a list"),
        (lambda: scenarios_for("rq2", chains=[]), "chains = \\[\\] is invalid"),
        (lambda: scenario_names(levels=[1]), "levels = \\[1\\].* is invalid without rq"),
        (lambda: get_scenario("rq9/mass"), "unknown scenario name 'rq9/mass'"),
        (lambda: get_scenario("rq1/colour"), "unknown factor 'colour'"),
        (lambda: get_scenario("rq5/C7"), "clustering = 'C7' is invalid"),
        (lambda: granularity_intervals("mass", "M", 1), "chain = 'M' is invalid"),
        (lambda: gap_intervals("mass", -1), "level = -1 is invalid"),
    ],
)
def test_bad_lookups_name_the_value(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_every_listed_name_builds_and_keeps_its_name():
    names = scenario_names()
    assert len(names) == 5 + 5 * 2 * 7 + 5 * 5 + 18 + 6
    assert len(set(names)) == len(names)
    for name in names:
        assert get_scenario(name).name == name
    for rq in ("rq1", "rq2", "rq3", "rq4", "rq5"):
        assert set(scenario_names(rq)) <= set(names)
