"""Draw the fit, evaluation and test objects of a scenario (SPEC §6, §8).

Seeding: one ``numpy.random.SeedSequence(seed)`` is spawned into one child per
set (fit, eval, test) and each of those into one child per group, so the three
sets are independent draws, and changing the size of one set or group leaves
the objects of the others unchanged. Within a group, object ``i`` uses row
``i`` of one uniform array, so the first ``n`` objects do not depend on how
many follow. Nothing is seeded globally.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import numpy as np

from cc_drake.factors import FACTOR_NAMES, Factors
from cc_drake.scenarios.cells import compiled_groups
from cc_drake.scenarios.model import Cell, Scenario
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
    """The three object sets of one experiment seed (SPEC §6).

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
        objects.append(Factors(**values))
    return objects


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
    groups = compiled_groups(scenario)
    set_seeds = np.random.SeedSequence(int(seed)).spawn(len(SET_NAMES))
    drawn = {}
    for set_name, set_seed in zip(SET_NAMES, set_seeds, strict=True):
        counts = requested[set_name]
        counts = _check_counts(
            set_name, getattr(scenario.objects, set_name) if counts is None else counts
        )
        factors: list[Factors] = []
        labels: list[int] = []
        for label, (cells, count, group_seed) in enumerate(
            zip(groups, counts, set_seed.spawn(2), strict=True)
        ):
            factors += draw_from_cells(cells, count, np.random.default_rng(group_seed))
            labels += [label] * count
        drawn[set_name] = LabelledObjects(factors=tuple(factors), labels=np.array(labels))
    _check_disjoint(scenario, drawn)
    return ObjectSets(**drawn, seed=int(seed))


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
