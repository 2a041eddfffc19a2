"""Sampling the fit, evaluation and test objects of a scenario (docs/design.md#scoring, #scenarios)."""

import numpy as np
import pytest
from scipy import stats

from cc_drake.factors import FACTOR_NAMES, Factors
from cc_drake.scenarios import (
    Cell,
    Group,
    LabelledObjects,
    Scenario,
    Secondary,
    compiled_groups,
    draw_secondary,
    get_scenario,
    sample_object_sets,
    scenario_names,
)

DEFAULTS = Factors().as_dict()


def all_objects(sets):
    return [f for objects in (sets.fit, sets.eval, sets.test) for f in objects.factors]


def index_of(value: float, ranges: list[list[float]]) -> int:
    """1-based index of the range holding ``value``."""
    (index,) = [i for i, (low, high) in enumerate(ranges, start=1) if low <= value <= high]
    return index


@pytest.mark.parametrize("name", ["rq1/mass", "rq4/gravity/size", "rq5/C4"])
def test_the_same_seed_gives_the_same_objects(name):
    first = sample_object_sets(get_scenario(name), seed=11)
    second = sample_object_sets(get_scenario(name), seed=11)
    for set_name in ("fit", "eval", "test"):
        assert getattr(first, set_name).factors == getattr(second, set_name).factors
        np.testing.assert_array_equal(
            getattr(first, set_name).labels, getattr(second, set_name).labels
        )
    other = sample_object_sets(get_scenario(name), seed=12)
    assert set(all_objects(first)).isdisjoint(all_objects(other))


@pytest.mark.parametrize("name", ["rq1/size", "rq2/mass/L/6", "rq4/mass/size", "rq5/C5", "rq5/C6"])
def test_fit_eval_and_test_share_no_object(name):
    sets = sample_object_sets(get_scenario(name), seed=0)
    objects = all_objects(sets)
    assert len(objects) == 60
    assert len(set(objects)) == 60


def test_sizes_labels_and_order():
    sets = sample_object_sets(
        get_scenario("rq3/size/4"), seed=3, fit=(2, 3), eval=(4, 1), test=(1, 1)
    )
    assert sets.seed == 3
    assert sets.fit.labels.tolist() == [0, 0, 1, 1, 1]
    assert sets.eval.labels.tolist() == [0, 0, 0, 0, 1]
    assert sets.test.labels.tolist() == [0, 1]
    assert sets.fit.labels.dtype == np.int64
    with pytest.raises(ValueError):
        sets.fit.labels[0] = 1
    assert sets.fit.values().shape == (5, 5)
    assert isinstance(sets.fit, LabelledObjects) and len(sets.fit) == 5


def test_values_are_inside_their_group_and_other_factors_stay_at_defaults():
    scenario = get_scenario("rq2/spinning_friction/R/6")
    sets = sample_object_sets(scenario, seed=5, fit=(50, 50))
    for factors, label in zip(sets.fit.factors, sets.fit.labels, strict=True):
        low, high = scenario.groups[label].cells[0].ranges["spinning_friction"]
        assert low <= factors.spinning_friction <= high
        for name in FACTOR_NAMES:
            if name != "spinning_friction":
                assert getattr(factors, name) == DEFAULTS[name]


def test_values_are_uniform_within_the_range():
    scenario = get_scenario("rq1/gravity")
    sets = sample_object_sets(scenario, seed=2, fit=(2000, 1))
    low, high = scenario.groups[0].cells[0].ranges["gravity"]
    values = sets.fit.values()[sets.fit.labels == 0, FACTOR_NAMES.index("gravity")]
    assert stats.kstest(values, stats.uniform(loc=low, scale=high - low).cdf).pvalue > 0.01


SEEDS = range(4)
UNEQUAL = {"fit": (7, 4), "eval": (3, 8), "test": (1, 2)}


def split_by_group(scenario, objects):
    """Per group: the secondary's values and their 1-based range indices, in order."""
    factor, ranges = scenario.secondary.factor, scenario.secondary.ranges
    groups = []
    for label in (0, 1):
        values = [
            getattr(f, factor)
            for f, g in zip(objects.factors, objects.labels, strict=True)
            if g == label
        ]
        groups.append((values, [index_of(value, ranges) for value in values]))
    return groups


def assert_main_factor_in_its_group(scenario, objects):
    (main,) = scenario.groups[0].cells[0].ranges
    main_ranges = [group.cells[0].ranges[main] for group in scenario.groups]
    for factors, label in zip(objects.factors, objects.labels, strict=True):
        assert index_of(getattr(factors, main), main_ranges) == label + 1


@pytest.mark.parametrize("name", scenario_names("rq4"))
def test_rq4_equal_groups_get_the_same_secondary_values_in_the_same_order(name):
    scenario = get_scenario(name)
    for seed in SEEDS:
        sets = sample_object_sets(scenario, seed=seed)
        for objects in (sets.fit, sets.eval, sets.test):
            (values_0, indices_0), (values_1, indices_1) = split_by_group(scenario, objects)
            assert values_0 == values_1
            assert sorted(indices_0) == [1] * 5 + [2] * 5
            assert_main_factor_in_its_group(scenario, objects)


@pytest.mark.parametrize("name", scenario_names("rq4"))
def test_rq4_unequal_groups_split_the_secondary_as_equally_as_their_sizes_allow(name):
    scenario = get_scenario(name)
    for seed in SEEDS:
        sets = sample_object_sets(scenario, seed=seed, **UNEQUAL)
        for objects in (sets.fit, sets.eval, sets.test):
            groups = split_by_group(scenario, objects)
            for _, indices in groups:
                counts = [indices.count(index) for index in (1, 2)]
                assert max(counts) - min(counts) <= 1, (name, seed, indices)
            (values_0, _), (values_1, _) = groups
            shared = min(len(values_0), len(values_1))
            assert values_0[:shared] == values_1[:shared]
            assert_main_factor_in_its_group(scenario, objects)


def test_rq4_secondary_order_is_random_and_values_uniform_in_their_range():
    scenario = get_scenario("rq4/size/lateral_friction")
    first = []
    for seed in range(200):
        sets = sample_object_sets(scenario, seed=seed, fit=(2, 2), eval=(1, 1), test=(1, 1))
        first.append(split_by_group(scenario, sets.fit)[0][1][0])
    assert abs(np.mean(np.array(first) == 2) - 0.5) < 3 * np.sqrt(0.25 / 200)
    sets = sample_object_sets(scenario, seed=4, fit=(4000, 4000))
    (values, indices), _ = split_by_group(scenario, sets.fit)
    for index, (low, high) in enumerate(scenario.secondary.ranges, start=1):
        inside = [value for value, i in zip(values, indices, strict=True) if i == index]
        assert len(inside) == 2000
        assert stats.kstest(inside, stats.uniform(loc=low, scale=high - low).cdf).pvalue > 0.01


def test_a_secondary_with_three_ranges_is_balanced_too():
    scenario = Scenario(
        name="three",
        groups=[
            Group(cells=[Cell(ranges={"mass": [0.01, 0.1]})]),
            Group(cells=[Cell(ranges={"mass": [0.4, 0.5]})]),
        ],
        secondary=Secondary(factor="gravity", ranges=[[-11.5, -9.0], [-7.0, -5.0], [-3.0, -1.0]]),
    )
    for seed in SEEDS:
        sets = sample_object_sets(scenario, seed=seed, fit=(7, 7), eval=(5, 9), test=(3, 1))
        for objects in (sets.fit, sets.eval, sets.test):
            for _, indices in split_by_group(scenario, objects):
                counts = [indices.count(index) for index in (1, 2, 3)]
                assert max(counts) - min(counts) <= 1, (seed, indices)
        (values_0, _), (values_1, _) = split_by_group(scenario, sets.fit)
        assert values_0 == values_1


def test_growing_one_rq4_group_leaves_the_other_and_the_first_objects_unchanged():
    scenario = get_scenario("rq4/gravity/spinning_friction")
    small = sample_object_sets(scenario, seed=6, fit=(3, 3))
    large = sample_object_sets(scenario, seed=6, fit=(3, 8))
    assert large.fit.factors[:6] == small.fit.factors
    assert large.eval.factors == small.eval.factors


def test_compiled_groups_can_leave_the_secondary_out():
    scenario = get_scenario("rq4/mass/size")
    crossed = compiled_groups(scenario)
    alone = compiled_groups(scenario, include_secondary=False)
    assert [len(cells) for cells in crossed] == [2, 2]
    assert [[cell.ranges for cell in cells] for cells in alone] == [
        [group.cells[0].ranges] for group in scenario.groups
    ]
    assert [cell.weight for cell in crossed[0]] == [0.5, 0.5]


def test_draw_secondary_splits_every_prefix_as_equally_as_possible():
    secondary = Secondary(factor="size", ranges=[[0.05, 0.06], [0.09, 0.1]])
    values = draw_secondary(secondary, 11, np.random.default_rng(3))
    assert values.shape == (11,)
    indices = [index_of(value, secondary.ranges) for value in values]
    for count in range(1, 12):
        assert abs(indices[:count].count(1) - indices[:count].count(2)) <= 1
    shorter = draw_secondary(secondary, 4, np.random.default_rng(3))
    np.testing.assert_array_equal(shorter, values[:4])
    assert draw_secondary(secondary, 0, np.random.default_rng(3)).shape == (0,)
    with pytest.raises(ValueError, match=r"count = -1 is invalid"):
        draw_secondary(secondary, -1, np.random.default_rng(3))
    with pytest.raises(ValueError, match=r"secondary\.ranges = \[\] is invalid"):
        draw_secondary(Secondary(factor="size"), 2, np.random.default_rng(3))


def model_indices(name: str, *, seed: int, count: int) -> tuple[np.ndarray, np.ndarray, dict]:
    """(N, V) 1-based range indices of the fit objects, their labels, the ranges."""
    scenario = get_scenario(name)
    ranges = {v.factor: v.ranges for v in scenario.causal_model.variables}
    sets = sample_object_sets(scenario, seed=seed, fit=(count, count))
    indices = np.array(
        [
            [index_of(getattr(f, factor), ranges[factor]) for factor in ranges]
            for f in sets.fit.factors
        ]
    )
    return indices, sets.fit.labels, ranges


def test_m1_samples_fall_only_in_the_allowed_squares():
    indices, labels, _ = model_indices("rq5/C1", seed=0, count=500)
    squares = {tuple(row) for row in indices}
    assert squares == {(1, 1), (1, 2), (2, 2), (2, 3)}
    assert set(indices[labels == 0, 0]) == {1} and set(indices[labels == 1, 0]) == {2}
    indices, labels, _ = model_indices("rq5/C2", seed=0, count=200)
    assert {tuple(row) for row in indices[labels == 0]} == {(1, 1)}
    assert {tuple(row) for row in indices[labels == 1]} == {(2, 3)}


def test_m1_noise_is_independent_of_gravity():
    indices, _, _ = model_indices("rq5/C1", seed=1, count=2000)
    gravity, noise = indices[:, 0], indices[:, 1] - indices[:, 0]
    table = np.array([[np.sum((gravity == g) & (noise == n)) for n in (0, 1)] for g in (1, 2)])
    assert table.sum() == 4000
    assert stats.chi2_contingency(table).pvalue > 0.01
    assert abs(np.mean(noise) - 0.5) < 3 * np.sqrt(0.25 / 4000)


def test_m2_noises_are_independent_of_gravity_and_of_each_other():
    indices, _, _ = model_indices("rq5/C3", seed=2, count=2000)
    gravity = indices[:, 0]
    noise_l, noise_s = indices[:, 1] - gravity, indices[:, 2] - gravity
    assert set(noise_l) == {0, 1} and set(noise_s) == {0, 1}
    for a, b in [(gravity, noise_l), (gravity, noise_s), (noise_l, noise_s)]:
        table = np.array(
            [[np.sum((a == x) & (b == y)) for y in np.unique(b)] for x in np.unique(a)]
        )
        assert stats.chi2_contingency(table).pvalue > 0.01


def test_m2_conditioned_clusterings_hold_their_given_values():
    indices, labels, _ = model_indices("rq5/C5", seed=3, count=100)  # given G1, S1; L1 vs L2
    assert set(indices[:, 0]) == {1} and set(indices[:, 2]) == {1}
    assert set(indices[labels == 0, 1]) == {1} and set(indices[labels == 1, 1]) == {2}
    indices, labels, _ = model_indices("rq5/C4", seed=3, count=100)  # (L1, S1) vs (L3, S3)
    assert {tuple(row) for row in indices[labels == 0]} == {(1, 1, 1)}
    assert {tuple(row) for row in indices[labels == 1]} == {(2, 3, 3)}


def test_growing_one_set_leaves_the_others_and_the_first_objects_unchanged():
    scenario = get_scenario("rq1/lateral_friction")
    small = sample_object_sets(scenario, seed=9, fit=(3, 3))
    large = sample_object_sets(scenario, seed=9, fit=(6, 5))
    assert large.fit.factors[:3] == small.fit.factors[:3]
    assert large.fit.factors[6:9] == small.fit.factors[3:6]
    assert large.eval.factors == small.eval.factors
    assert large.test.factors == small.test.factors


def test_defaults_come_from_the_scenario():
    scenario = get_scenario("rq1/mass")
    scenario.seed = 21
    scenario.objects.eval = [3, 4]
    sets = sample_object_sets(scenario)
    assert sets.seed == 21 and len(sets.eval) == 7 and len(sets.fit) == 20
    assert sets.fit.factors == sample_object_sets(get_scenario("rq1/mass"), seed=21).fit.factors


@pytest.mark.parametrize(
    "arguments, message",
    [
        ({"seed": -1}, r"seed = -1 is invalid"),
        ({"seed": 1.5}, r"seed = 1\.5 is invalid"),
        ({"seed": True}, r"seed = True is invalid"),
        ({"seed": 0, "fit": (0, 10)}, r"fit = \(0, 10\) is invalid"),
        ({"seed": 0, "test": (10,)}, r"test = \(10,\) is invalid"),
        ({"seed": 0, "eval": (10, 2.5)}, r"eval = \(10, 2\.5\) is invalid"),
    ],
)
def test_bad_seed_or_counts_are_rejected(arguments, message):
    with pytest.raises(ValueError, match=message):
        sample_object_sets(get_scenario("rq1/mass"), **arguments)


def test_point_ranges_that_would_repeat_an_object_are_rejected():
    scenario = Scenario(
        name="points",
        groups=[
            Group(cells=[Cell(ranges={"mass": [0.1, 0.1]})]),
            Group(cells=[Cell(ranges={"mass": [0.2, 0.2]})]),
        ],
    )
    assert [len(cells) for cells in compiled_groups(scenario)] == [1, 1]
    with pytest.raises(ValueError, match="the fit and eval sets share the object"):
        sample_object_sets(scenario, seed=0)


def test_cell_weights_set_the_mixture():
    scenario = Scenario(
        name="weighted",
        groups=[
            Group(
                cells=[
                    Cell(ranges={"size": [0.05, 0.06]}, weight=3),
                    Cell(ranges={"size": [0.07, 0.08]}),
                ]
            ),
            Group(cells=[Cell(ranges={"size": [0.09, 0.1]})]),
        ],
    )
    sets = sample_object_sets(scenario, seed=8, fit=(4000, 1))
    share_first = np.mean([f.size <= 0.06 for f in sets.fit.factors[:4000]])
    assert abs(share_first - 0.75) < 3 * np.sqrt(0.75 * 0.25 / 4000)
