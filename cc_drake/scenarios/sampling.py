"""Draw the fit, evaluation and test objects of a scenario (docs/design.md#scoring, #scenarios).

Seeding: one ``numpy.random.SeedSequence(seed)`` is spawned into one child per
set (fit, eval, test) and each of those into three: one per group and one for
the set's secondary factor (RQ4). So the three sets are independent draws, and
changing the size of one set or group leaves the objects of the others
unchanged. Within a group, object ``i`` uses row ``i`` of one uniform array,
so the first ``n`` objects do not depend on how many follow. Nothing is seeded
globally.

The secondary factor (RQ4) is balanced across the groups, as the paper's
secondary factor "maintains the same order with respect to each main causal
factor": it is drawn once per set (:func:`draw_secondary`) and object ``i`` of
either group gets value ``i``. Groups of equal size therefore get the same
secondary values in the same order, and every group, whatever its size, splits
between the secondary's ranges as equally as its size allows. The secondary
then carries no information about the group: only the main factor does.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import numpy as np

from cc_drake.factors import FACTOR_NAMES, Factors
from cc_drake.scenarios.cells import compiled_groups
from cc_drake.scenarios.model import Cell, Scenario, Secondary
from cc_drake.scenarios.validation import validate_scenario

SET_NAMES: tuple[str, ...] = ("fit", "eval", "test")


@dataclasses.dataclass(frozen=True)
class LabelledObjects:
    """Objects with their group labels, group 0 first, then group 1.

    Attributes:
        factors: the N objects' causal factors.
        labels: (N,) int64 array of group labels in {0, 1}, read-only.
    """

    factors: tuple[Factors, ...]
    labels: np.ndarray

    def __post_init__(self) -> None:
        labels = np.array(self.labels, dtype=np.int64)
        if labels.shape != (len(self.factors),):
            raise ValueError(
                f"LabelledObjects: labels shape {labels.shape} != ({len(self.factors)},)"
            )
        labels.setflags(write=False)
        object.__setattr__(self, "factors", tuple(self.factors))
        object.__setattr__(self, "labels", labels)

    def __len__(self) -> int:
        return len(self.factors)

    def values(self) -> np.ndarray:
        """(N, 5) float array of factor values, columns in ``FACTOR_NAMES`` order, SI units."""
        return np.array([[getattr(f, name) for name in FACTOR_NAMES] for f in self.factors])


@dataclasses.dataclass(frozen=True)
class ObjectSets:
    """The three object sets of one experiment seed (docs/design.md#scoring).

    Attributes:
        fit: objects the clustering is fitted on (labels used only to name clusters).
        eval: new objects the plan is scored on (the planner's reward).
        test: new objects the reported figures come from; the search never sees them.
        seed: the seed they were drawn with.
    """

    fit: LabelledObjects
    eval: LabelledObjects
    test: LabelledObjects
    seed: int


def _check_counts(name: str, counts: object) -> tuple[int, int]:
    if not isinstance(counts, Sequence) or len(counts) != 2:
        raise ValueError(f"sample_object_sets: {name} = {counts!r} is invalid: must be (n0, n1)")
    for count in counts:
        if isinstance(count, bool) or not isinstance(count, (int, np.integer)) or count < 1:
            raise ValueError(
                f"sample_object_sets: {name} = {tuple(counts)!r} is invalid: "
                "counts must be integers >= 1"
            )
    return int(counts[0]), int(counts[1])


def draw_from_cells(cells: Sequence[Cell], count: int, rng: np.random.Generator) -> list[Factors]:
    """``count`` objects of one group: a cell by weight, then uniform values.

    Args:
        cells: the group's boxes (see :func:`cc_drake.scenarios.cells.group_cells`).
        count: how many objects.
        rng: the group's generator; consumes one (count, 6) uniform array.

    Returns:
        ``count`` objects; factors no cell names stay at their defaults.
    """
    return [Factors(**values) for values in _cell_values(cells, count, rng)]


def _cell_values(
    cells: Sequence[Cell], count: int, rng: np.random.Generator
) -> list[dict[str, float]]:
    """The factor values :func:`draw_from_cells` sets, one dict per object."""
    weights = np.array([cell.weight for cell in cells], dtype=float)
    edges = np.cumsum(weights / weights.sum())
    uniform = rng.random((count, 1 + len(FACTOR_NAMES)))
    chosen = np.minimum(np.searchsorted(edges, uniform[:, 0], side="right"), len(cells) - 1)
    objects = []
    for row, cell_index in zip(uniform, chosen, strict=True):
        values = {}
        for column, name in enumerate(FACTOR_NAMES, start=1):
            if name in cells[cell_index].ranges:
                low, high = cells[cell_index].ranges[name]
                values[name] = low + row[column] * (high - low)
        objects.append(values)
    return objects


def draw_secondary(secondary: Secondary, count: int, rng: np.random.Generator) -> np.ndarray:
    """``count`` values of the secondary factor, balanced over its K ranges.

    The values come in permuted blocks: objects ``0..K-1`` take each range
    once, in a random order, objects ``K..2K-1`` again in a new random order,
    and so on; each value is uniform in its range. So the first ``n`` values,
    for every ``n``, hold each range ``n // K`` or ``n // K + 1`` times (as
    equal a split as ``n`` allows), which is what lets two groups of different
    sizes share one draw: each group takes the first values, as many as it has
    objects. Block ``b`` uses row ``b`` of one (ceil(count / K), 2K) uniform
    array (the order of its first K columns is the block's order of ranges,
    the last K columns the positions in the ranges), so the first values do not
    depend on ``count``.

    Args:
        secondary: the factor and its ranges ``[low, high]``.
        count: how many values (the larger group of the set).
        rng: the set's secondary generator.

    Returns:
        (count,) float array of values in the factor's SI unit.

    Raises:
        ValueError: ``count`` is not an integer >= 0, or no ranges are given.

    >>> secondary = Secondary(factor="size", ranges=[[0.05, 0.06], [0.09, 0.1]])
    >>> values = draw_secondary(secondary, 5, np.random.default_rng(0))
    >>> [int(value > 0.075) for value in values]
    [1, 0, 0, 1, 0]
    """
    if isinstance(count, bool) or not isinstance(count, (int, np.integer)) or count < 0:
        raise ValueError(f"draw_secondary: count = {count!r} is invalid: must be an integer >= 0")
    if not secondary.ranges:
        raise ValueError(
            f"draw_secondary: secondary.ranges = {secondary.ranges!r} is invalid: give a range"
        )
    ranges = np.array(secondary.ranges, dtype=float)
    size = len(ranges)
    uniform = rng.random((-(-count // size), 2 * size))
    order = np.argsort(uniform[:, :size], axis=1, kind="stable").reshape(-1)[:count]
    position = uniform[:, size:].reshape(-1)[:count]
    low, high = ranges[order, 0], ranges[order, 1]
    return low + position * (high - low)


def sample_object_sets(
    scenario: Scenario,
    *,
    seed: int | None = None,
    fit: Sequence[int] | None = None,
    eval: Sequence[int] | None = None,
    test: Sequence[int] | None = None,
) -> ObjectSets:
    """Draw the fit, evaluation and test objects of ``scenario``.

    Args:
        scenario: a scenario (validated again here).
        seed: >= 0; the same seed gives identical objects. Default: ``scenario.seed``.
        fit, eval, test: ``(n0, n1)`` objects of group 0 and group 1 in each
            set. Default: ``scenario.objects`` (10 + 10 each unless changed).

    Returns:
        The three sets; they share no object.

    Raises:
        ValueError: invalid scenario, seed or counts, or a scenario whose
            ranges are points so that two sets would share an object.

    >>> from cc_drake.scenarios import get_scenario
    >>> sets = sample_object_sets(get_scenario("rq1/mass"), seed=1, fit=(2, 3))
    >>> sets.fit.labels.tolist(), len(sets.eval), len(sets.test)
    ([0, 0, 1, 1, 1], 20, 20)
    """
    validate_scenario(scenario)
    seed = scenario.seed if seed is None else seed
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"sample_object_sets: seed = {seed!r} is invalid: must be an integer >= 0")
    requested = {"fit": fit, "eval": eval, "test": test}
    counts = {
        set_name: _check_counts(
            set_name, getattr(scenario.objects, set_name) if size is None else size
        )
        for set_name, size in requested.items()
    }
    set_seeds = np.random.SeedSequence(int(seed)).spawn(len(SET_NAMES))
    drawn = {
        set_name: _draw_set(scenario, counts[set_name], set_seed)
        for set_name, set_seed in zip(SET_NAMES, set_seeds, strict=True)
    }
    _check_disjoint(scenario, drawn)
    return ObjectSets(**drawn, seed=int(seed))


def _draw_set(
    scenario: Scenario, counts: tuple[int, int], set_seed: np.random.SeedSequence
) -> LabelledObjects:
    """One set: group 0's objects, then group 1's, the secondary shared by both."""
    group_seeds = set_seed.spawn(3)  # group 0, group 1, the secondary factor
    shared: dict[str, np.ndarray] = {}
    if scenario.secondary is not None:
        rng = np.random.default_rng(group_seeds[2])
        shared[scenario.secondary.factor] = draw_secondary(scenario.secondary, max(counts), rng)
    factors: list[Factors] = []
    labels: list[int] = []
    groups = compiled_groups(scenario, include_secondary=False)
    for label, (cells, count, group_seed) in enumerate(
        zip(groups, counts, group_seeds[:2], strict=True)
    ):
        for index, values in enumerate(
            _cell_values(cells, count, np.random.default_rng(group_seed))
        ):
            values.update({name: float(column[index]) for name, column in shared.items()})
            factors.append(Factors(**values))
        labels += [label] * count
    return LabelledObjects(factors=tuple(factors), labels=np.array(labels))


def _check_disjoint(scenario: Scenario, drawn: dict[str, LabelledObjects]) -> None:
    seen: dict[Factors, str] = {}
    for set_name, objects in drawn.items():
        for factors in objects.factors:
            if factors in seen and seen[factors] != set_name:
                raise ValueError(
                    f"scenario {scenario.name!r}: the {seen[factors]} and {set_name} sets share "
                    f"the object {factors}; give every cell a range with low < high"
                )
            seen.setdefault(factors, set_name)
