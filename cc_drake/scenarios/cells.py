"""Compile a scenario's groups into weighted boxes of factor ranges.

Every way a scenario can describe a group (explicit ``cells``, a causal
model's ``when`` condition, a ``secondary`` factor on top) reduces to one
form: a list of :class:`~cc_drake.scenarios.model.Cell`, each a box of
``[low, high]`` ranges with a probability. Sampling and validation both work
on this form, so there is one sampling engine for RQ1–RQ5.

Conditioning a causal model on a group's ``when`` is the same distribution as
drawing objects from the model and discarding those that do not match (the
paper's "objects drawn in L2 are not used"), without the wasted draws.
"""

from __future__ import annotations

import itertools

from cc_drake.factors import FACTOR_NAMES
from cc_drake.scenarios.model import CausalModel, Cell, Group, Scenario

IndexAssignment = dict[str, int]
"""Factor name -> range index (1-based) of a causal model's variables."""


def causal_joint(model: CausalModel) -> list[tuple[IndexAssignment, float]]:
    """The joint distribution of a causal model over range indices.

    Returns:
        ``[(indices, probability), ...]`` for every index assignment of
        positive probability, in a deterministic order (root index first).
        Probabilities sum to 1.

    Raises:
        ValueError: a child's index ``index(parent) + N`` falls outside its
            ranges.

    >>> from cc_drake.scenarios import get_scenario
    >>> joint = causal_joint(get_scenario("rq5/C1").causal_model)
    >>> [(i["gravity"], i["lateral_friction"], p) for i, p in joint]
    [(1, 1, 0.25), (1, 2, 0.25), (2, 2, 0.25), (2, 3, 0.25)]
    """
    joint: list[tuple[IndexAssignment, float]] = [({}, 1.0)]
    for number, variable in enumerate(model.variables):
        grown = []
        for indices, probability in joint:
            if not variable.parent:
                choices = range(1, len(variable.ranges) + 1)
            else:
                choices = [indices[variable.parent] + n for n in variable.noise]
            for index in choices:
                if not 1 <= index <= len(variable.ranges):
                    raise ValueError(
                        f"causal_model.variables[{number}] ({variable.factor}): index "
                        f"{index} = index({variable.parent}) + N is outside "
                        f"1..{len(variable.ranges)} (the number of its ranges)"
                    )
                grown.append(({**indices, variable.factor: index}, probability / len(choices)))
        joint = grown
    return joint


def _causal_cells(model: CausalModel, when: IndexAssignment) -> list[Cell]:
    ranges = {variable.factor: variable.ranges for variable in model.variables}
    cells = []
    for indices, probability in causal_joint(model):
        if all(indices[factor] == index for factor, index in when.items()):
            box = {factor: list(ranges[factor][index - 1]) for factor, index in indices.items()}
            cells.append(Cell(ranges=box, weight=probability))
    return cells


def group_cells(scenario: Scenario, group: Group, *, include_secondary: bool = True) -> list[Cell]:
    """One group as weighted boxes, the secondary factor crossed in.

    Crossed in, each box is repeated once per secondary range with an equal
    share of its weight: the distribution of one object of the group. The
    sampler draws the secondary factor of a whole set at once instead, to
    balance it across the groups (:func:`cc_drake.scenarios.draw_secondary`),
    and so asks for the boxes without it (``include_secondary=False``).

    The weights are normalised to sum to 1. An empty list means the group
    can hold no object (no cells, or a ``when`` that no index assignment of
    the causal model matches).
    """
    if group.when and scenario.causal_model is not None:
        cells = _causal_cells(scenario.causal_model, group.when)
    else:
        cells = [Cell(ranges=dict(cell.ranges), weight=cell.weight) for cell in group.cells]
    if include_secondary and scenario.secondary is not None and scenario.secondary.ranges:
        secondary = scenario.secondary
        share = 1.0 / len(secondary.ranges)
        cells = [
            Cell(ranges={**cell.ranges, secondary.factor: list(extra)}, weight=cell.weight * share)
            for cell, extra in itertools.product(cells, secondary.ranges)
        ]
    total = sum(cell.weight for cell in cells)
    return [Cell(ranges=cell.ranges, weight=cell.weight / total) for cell in cells]


def compiled_groups(
    scenario: Scenario, *, include_secondary: bool = True
) -> tuple[list[Cell], ...]:
    """Every group of the scenario as weighted boxes (see :func:`group_cells`).

    >>> from cc_drake.scenarios import get_scenario
    >>> group_0, group_1 = compiled_groups(get_scenario("rq5/C2"))
    >>> [cell.ranges["lateral_friction"] for cell in group_0 + group_1]
    [[0.1, 0.28], [0.82, 1.0]]
    """
    return tuple(
        group_cells(scenario, group, include_secondary=include_secondary)
        for group in scenario.groups
    )


def varying_factors(scenario: Scenario) -> list[str]:
    """The factors a scenario sets, in the order ``FACTOR_NAMES`` lists them.

    >>> from cc_drake.scenarios import get_scenario
    >>> varying_factors(get_scenario("rq4/mass/size"))
    ['mass', 'size']
    """
    named = set()
    for cells in compiled_groups(scenario):
        for cell in cells:
            named.update(cell.ranges)
    return [factor for factor in FACTOR_NAMES if factor in named]
