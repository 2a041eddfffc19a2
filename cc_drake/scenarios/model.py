"""Scenario data: the dataclasses of a scenario, and nothing else (docs/design.md#scenarios).

A :class:`Scenario` says which objects an experiment uses: the factor values
of each object and the group (0 or 1) it belongs to. It is plain data: read
and written as YAML by :mod:`cc_drake.scenarios.io` (Drake's
``yaml_load_typed`` / ``yaml_dump_typed``), checked by
:mod:`cc_drake.scenarios.validation` every time it is loaded or generated.
This module imports no other module of the package, so every other module
can import it.

The two ways to say what a group holds:

- ``cells``: a list of boxes of factor ranges, each with a weight. An object
  of the group picks one cell (probability proportional to its weight) and
  draws every factor the cell names uniformly in its ``[low, high]`` range.
  RQ1–RQ3 have one cell per group.
- ``when``: for a scenario with a ``causal_model`` (RQ5), the group is the set
  of objects of the model whose range indices (1-based, as the paper's G1, L2)
  match these values: objects of the model that match neither group are not
  used (the paper's "objects drawn in L2 are not used").

A ``secondary`` factor (RQ4) is set for every object of both groups, from its
ranges in equal shares, and balanced across the groups: noise that hides the
main factor (see :mod:`cc_drake.scenarios.sampling`).

This module deliberately does not use ``from __future__ import annotations``:
Drake's YAML loader reads the field types of the dataclasses at run time.
"""

import dataclasses


@dataclasses.dataclass
class Cell:
    """A box of factor ranges, one component of a group's mixture.

    Attributes:
        ranges: factor name -> ``[low, high]`` in the factor's SI unit, with
            low <= high, inside the factor's full range (docs/design.md#factors). A factor
            the cell does not name stays at its default.
        weight: relative probability (> 0) that an object of the group is
            drawn from this cell.
    """

    ranges: dict[str, list[float]] = dataclasses.field(default_factory=dict)
    weight: float = 1.0


@dataclasses.dataclass
class Group:
    """One of the two groups of a scenario: either ``cells`` or ``when``.

    Attributes:
        cells: the group as a weighted mixture of boxes (scenarios without a
            causal model).
        when: the group as a condition on the causal model, factor -> range
            index (1-based): ``{gravity: 1, lateral_friction: 2}`` is the
            paper's square (G1, L2).
    """

    cells: list[Cell] = dataclasses.field(default_factory=list)
    when: dict[str, int] = dataclasses.field(default_factory=dict)


@dataclasses.dataclass
class Secondary:
    """A factor set for every object of both groups (RQ4's secondary factor).

    Attributes:
        factor: the factor's name; it must not be named by the groups.
        ranges: the ranges ``[low, high]`` it is drawn from. In every set the
            objects of a group are split between the ranges in shares as equal
            as the group's size allows, each value uniform in its range, and
            groups of equal size get the same values in the same order (see
            :func:`cc_drake.scenarios.sampling.draw_secondary`).
    """

    factor: str = ""
    ranges: list[list[float]] = dataclasses.field(default_factory=list)


@dataclasses.dataclass
class CausalVariable:
    """One factor of a discrete additive-noise model over range indices.

    The root (``parent`` empty) takes each of its range indices with equal
    probability. A child has ``index = index(parent) + N`` with ``N`` uniform
    over ``noise`` and independent of everything else. The value is then
    uniform within the chosen range.

    Attributes:
        factor: the factor's name.
        ranges: the ranges ``[low, high]``, index 1 first; pairwise disjoint.
        parent: the parent factor (an earlier variable), or "" for the root.
        noise: the values of the child's noise N (empty for the root).
    """

    factor: str = ""
    ranges: list[list[float]] = dataclasses.field(default_factory=list)
    parent: str = ""
    noise: list[int] = dataclasses.field(default_factory=list)


@dataclasses.dataclass
class CausalModel:
    """A discrete additive-noise model (docs/design.md#scenarios, RQ5), e.g. M1: G -> L.

    Attributes:
        name: a short name ("M1").
        variables: the variables in topological order (parents first).
    """

    name: str = ""
    variables: list[CausalVariable] = dataclasses.field(default_factory=list)


@dataclasses.dataclass
class ObjectCounts:
    """How many objects of group 0 and group 1 each set holds (docs/design.md#scoring).

    Attributes:
        fit: ``[n0, n1]`` objects the clustering is fitted on.
        eval: ``[n0, n1]`` new objects the plan is scored on (the reward).
        test: ``[n0, n1]`` new objects the reported figures come from.
    """

    fit: list[int] = dataclasses.field(default_factory=lambda: [10, 10])
    eval: list[int] = dataclasses.field(default_factory=lambda: [10, 10])
    test: list[int] = dataclasses.field(default_factory=lambda: [10, 10])


@dataclasses.dataclass
class Scenario:
    """Which objects an experiment uses and the group of each (docs/design.md#scenarios).

    Attributes:
        name: a stable name, e.g. "rq1/mass", "rq5/C2".
        description: one human sentence.
        groups: exactly two groups; group 1 is the positive class of F1.
        secondary: an optional factor set for every object, balanced across
            the groups (RQ4).
        causal_model: an optional additive-noise model (RQ5); its groups use
            ``when``.
        seed: the default seed of :func:`cc_drake.scenarios.sample_object_sets`
            (>= 0).
        objects: the default sizes of the fit, eval and test sets.
    """

    name: str = ""
    description: str = ""
    groups: list[Group] = dataclasses.field(default_factory=list)
    secondary: Secondary | None = None
    causal_model: CausalModel | None = None
    seed: int = 0
    objects: ObjectCounts = dataclasses.field(default_factory=ObjectCounts)
