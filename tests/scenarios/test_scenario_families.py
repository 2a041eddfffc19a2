"""The generated families equal the paper's tables (SPEC §8).

The expected ranges are transcribed from ``shared/reference/paper_results.json``
(the paper's Tables 2-4 and 9), written as the paper writes them: gravity from
-1.0 towards -11.5. A generated value matches when it rounds to the printed
value at the printed number of decimals.
"""

import pytest

from cc_drake.factors import FACTOR_NAMES
from cc_drake.scenarios import (
    RQ4_PAIRS,
    gap_intervals,
    get_scenario,
    granularity_intervals,
    scenario_names,
    scenarios_for,
)

RQ1 = {
    "mass": [[0.01, 0.1733], [0.3367, 0.5]],
    "size": [[0.05, 0.0667], [0.0833, 0.1]],
    "lateral_friction": [[0.1, 0.4], [0.7, 1.0]],
    "spinning_friction": [[0.001, 0.334], [0.667, 1.0]],
    "gravity": [[-1.0, -4.5], [-8.0, -11.5]],
}
RQ2_LEVEL6 = {
    "mass": {"L": [[0.01, 0.0102], [0.0104, 0.0107]], "R": [[0.4993, 0.4996], [0.4998, 0.5]]},
    "size": {
        "L": [[0.05, 0.05002], [0.05005, 0.05007]],
        "R": [[0.09993, 0.09995], [0.09998, 0.1]],
    },
    "lateral_friction": {
        "L": [[0.1, 0.1004], [0.1008, 0.1012]],
        "R": [[0.9988, 0.9992], [0.9996, 1.0]],
    },
    "spinning_friction": {
        "L": [[0.001, 0.0015], [0.0019, 0.0024]],
        "R": [[0.9986, 0.9991], [0.9995, 1.0]],
    },
    "gravity": {
        "L": [[-1.0, -1.0048], [-1.0096, -1.0144]],
        "R": [[-11.4856, -11.4904], [-11.4952, -11.5]],
    },
}
RQ3_LEVEL4 = {
    "mass": [[0.01, 0.2499], [0.2601, 0.5]],
    "size": [[0.05, 0.0745], [0.0755, 0.1]],
    "lateral_friction": [[0.1, 0.5406], [0.5594, 1.0]],
    "spinning_friction": [[0.001, 0.4901], [0.5109, 1.0]],
    "gravity": [[-1.0, -6.1406], [-6.3594, -11.5]],
}
RQ5_RANGES = {
    "gravity": [[-1.0, -4.5], [-8.0, -11.5]],
    "lateral_friction": [[0.1, 0.28], [0.46, 0.64], [0.82, 1.0]],
    "spinning_friction": [[0.001, 0.2008], [0.4006, 0.6004], [0.8002, 1.0]],
}
# The cells of the paper's RQ4 tables (row: main factor, column: secondary).
RQ4_TABLE = {
    "mass": ["size", "lateral_friction", "spinning_friction"],
    "size": ["mass", "lateral_friction", "spinning_friction", "gravity"],
    "lateral_friction": ["mass", "size", "spinning_friction", "gravity"],
    "spinning_friction": ["mass", "size", "lateral_friction", "gravity"],
    "gravity": ["size", "lateral_friction", "spinning_friction"],
}


def assert_matches_printed(ours: list[float], printed: list[float]) -> None:
    """``ours`` is a [low, high] range; ``printed`` the paper's pair in its order."""
    for value, expected in zip(sorted(ours), sorted(printed), strict=True):
        decimals = len(repr(expected).split(".")[1])
        assert abs(value - expected) <= 0.5 * 10.0**-decimals + 1e-12, (ours, printed)


def group_ranges(name: str, factor: str) -> list[list[float]]:
    scenario = get_scenario(name)
    assert [len(group.cells) for group in scenario.groups] == [1, 1]
    return [group.cells[0].ranges[factor] for group in scenario.groups]


@pytest.mark.parametrize("factor", FACTOR_NAMES)
def test_rq1_groups_equal_the_paper(factor):
    for ours, printed in zip(group_ranges(f"rq1/{factor}", factor), RQ1[factor], strict=True):
        assert_matches_printed(ours, printed)


@pytest.mark.parametrize("factor", FACTOR_NAMES)
@pytest.mark.parametrize("chain", ["L", "R"])
def test_rq2_level6_groups_equal_the_paper(factor, chain):
    ours = group_ranges(f"rq2/{factor}/{chain}/6", factor)
    for range_, printed in zip(ours, RQ2_LEVEL6[factor][chain], strict=True):
        assert_matches_printed(range_, printed)


@pytest.mark.parametrize("factor", FACTOR_NAMES)
def test_rq3_level4_groups_equal_the_paper(factor):
    ours = group_ranges(f"rq3/{factor}/4", factor)
    for range_, printed in zip(ours, RQ3_LEVEL4[factor], strict=True):
        assert_matches_printed(range_, printed)


@pytest.mark.parametrize("clustering", ["C1", "C2", "C3", "C4", "C5", "C6"])
def test_rq5_ranges_equal_the_paper(clustering):
    model = get_scenario(f"rq5/{clustering}").causal_model
    for variable in model.variables:
        printed = RQ5_RANGES[variable.factor]
        for ours, expected in zip(variable.ranges, printed, strict=True):
            assert_matches_printed(ours, expected)


@pytest.mark.parametrize("factor", FACTOR_NAMES)
def test_level_0_of_rq2_and_rq3_is_rq1(factor):
    rq1 = group_ranges(f"rq1/{factor}", factor)
    assert group_ranges(f"rq2/{factor}/L/0", factor) == rq1
    assert group_ranges(f"rq2/{factor}/R/0", factor) == rq1
    for ours, expected in zip(group_ranges(f"rq3/{factor}/0", factor), rq1, strict=True):
        assert ours == pytest.approx(expected, rel=1e-12)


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


def test_rq4_pairs_are_the_cells_of_the_paper_table():
    expected = [(main, secondary) for main, row in RQ4_TABLE.items() for secondary in row]
    assert sorted(RQ4_PAIRS) == sorted(expected)
    assert len(RQ4_PAIRS) == 18
    assert ("mass", "gravity") not in RQ4_PAIRS and ("gravity", "mass") not in RQ4_PAIRS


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


def test_scenarios_for_returns_the_table_cells_in_order():
    assert [s.name for s in scenarios_for("rq1")] == [f"rq1/{f}" for f in FACTOR_NAMES]
    assert [s.name for s in scenarios_for("rq2", "size")] == ["rq2/size/L/6", "rq2/size/R/6"]
    assert [s.name for s in scenarios_for("rq3", levels=[0, 4])][:2] == ["rq3/mass/0", "rq3/mass/4"]
    assert [s.name for s in scenarios_for("rq4", "gravity")] == [
        "rq4/gravity/size",
        "rq4/gravity/lateral_friction",
        "rq4/gravity/spinning_friction",
    ]
    assert len(scenarios_for("rq4")) == 18
    assert [s.name for s in scenarios_for("rq5")] == [f"rq5/C{i}" for i in range(1, 7)]


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: scenarios_for("rq6"), "rq = 'rq6' is invalid"),
        (lambda: scenarios_for("rq1", "color"), "unknown factor 'color'"),
        (lambda: scenarios_for("rq5", "gravity"), "no single main factor"),
        (lambda: scenarios_for("rq1", levels=[1]), "only rq2 and rq3 have levels"),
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
    for name in names:
        assert get_scenario(name).name == name
