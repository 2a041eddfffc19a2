"""Scenario data: dataclasses read from and written to YAML (SPEC §8).

A :class:`Scenario` says which objects an experiment uses: the factor values
of each object and the group (0 or 1) it belongs to. It is plain data, loaded
with Drake's ``yaml_load_typed`` and written with ``yaml_dump_typed``, and it
is validated (:func:`cc_drake.scenarios.validation.validate_scenario`) every
time it is loaded or generated.

The two ways to say what a group holds:

- ``cells``: a list of boxes of factor ranges, each with a weight. An object
  of the group picks one cell (probability proportional to its weight) and
  draws every factor the cell names uniformly in its ``[low, high]`` range.
  RQ1–RQ3 have one cell per group.
- ``when``: for a scenario with a ``causal_model`` (RQ5), the group is the set
  of objects of the model whose range indices (1-based, as the paper's G1, L2)
  match these values: objects of the model that match neither group are not
  used (the paper's "objects drawn in L2 are not used").

A ``secondary`` factor (RQ4) is drawn for every object of both groups from one
of its ranges chosen uniformly at random: noise that hides the main factor.

This module deliberately does not use ``from __future__ import annotations``:
Drake's YAML loader reads the field types of the dataclasses at run time.
"""

import dataclasses
import os
import re
from pathlib import Path

import yaml
from pydrake.common.yaml import yaml_dump_typed, yaml_load_typed


@dataclasses.dataclass
class Cell:
    """A box of factor ranges, one component of a group's mixture.

    Attributes:
        ranges: factor name -> ``[low, high]`` in the factor's SI unit, with
            low <= high, inside the factor's full range (SPEC §4). A factor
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
    """A factor drawn at random for every object (RQ4's secondary factor).

    Attributes:
        factor: the factor's name; it must not be named by the groups.
        ranges: the ranges ``[low, high]`` it is drawn from; each object picks
            one uniformly at random (seeded), then a value uniformly in it.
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
    """A discrete additive-noise model (SPEC §8, RQ5), e.g. M1: G -> L.

    Attributes:
        name: a short name ("M1").
        variables: the variables in topological order (parents first).
    """

    name: str = ""
    variables: list[CausalVariable] = dataclasses.field(default_factory=list)


@dataclasses.dataclass
class ObjectCounts:
    """How many objects of group 0 and group 1 each set holds (SPEC §6).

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
    """Which objects an experiment uses and the group of each (SPEC §8).

    Attributes:
        name: a stable name, e.g. "rq1/mass", "rq5/C2".
        description: one human sentence.
        groups: exactly two groups; group 1 is the positive class of F1.
        secondary: an optional factor drawn at random for every object (RQ4).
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


def scenario_from_yaml(text: str, *, source: str = "<yaml text>") -> Scenario:
    """Parse and validate a scenario from YAML text.

    Raises:
        ValueError: on YAML that does not fit the schema or a scenario that
            fails validation; the message names the field and the value.
    """
    from cc_drake.scenarios.validation import validate_scenario

    try:
        scenario = yaml_load_typed(schema=Scenario, data=text)
    except (yaml.YAMLError, RuntimeError, TypeError, ValueError, AttributeError) as error:
        raise ValueError(f"scenario {source}: {error}{_locate(str(error), text)}") from None
    validate_scenario(scenario)
    return scenario


def _locate(message: str, text: str) -> str:
    """Where a value quoted at the end of a loader message appears in the YAML.

    Drake's loader names the field for most type errors, but a failed number
    conversion (``invalid literal for int() with base 10: 'seven'``) names
    only the value: point at the line holding it.
    """
    match = re.search(r"'([^']+)'$", message)
    if match is None:
        return ""
    for number, line in enumerate(text.splitlines(), start=1):
        if match.group(1) in line:
            return f" (line {number}: {line.strip()!r})"
    return ""


def read_scenario(path: str | os.PathLike) -> Scenario:
    """Read and validate a scenario YAML file."""
    path = Path(path)
    return scenario_from_yaml(path.read_text(encoding="utf-8"), source=str(path))


def scenario_to_yaml(scenario: Scenario) -> str:
    """The scenario as YAML text (the inverse of :func:`scenario_from_yaml`)."""
    return yaml_dump_typed(scenario)


def write_scenario(scenario: Scenario, path: str | os.PathLike) -> Path:
    """Write the scenario as a YAML file; returns the path written."""
    path = Path(path)
    path.write_text(scenario_to_yaml(scenario), encoding="utf-8")
    return path


def load_scenario(spec: str | os.PathLike) -> Scenario:
    """A scenario from a built-in name, a YAML file path or YAML text.

    ``spec`` is tried in that order: a built-in name such as "rq1/mass" or
    "rq5/C1" (see :func:`cc_drake.scenarios.scenario_names`), then an existing
    file, then, if it holds a newline or a ``:``, YAML text.

    Raises:
        ValueError: unknown name, invalid YAML or an invalid scenario.
        FileNotFoundError: ``spec`` looks like a path (ends in .yaml/.yml) but
            the file does not exist.
    """
    from cc_drake.scenarios.families import get_scenario, is_builtin_name

    text = os.fspath(spec)
    if is_builtin_name(text):
        return get_scenario(text)
    path = Path(text)
    if "\n" not in text and path.is_file():
        return read_scenario(path)
    if text.endswith((".yaml", ".yml")):
        raise FileNotFoundError(f"scenario file not found: {text}")
    if "\n" in text or ":" in text:
        return scenario_from_yaml(text)
    return get_scenario(text)  # raises a ValueError listing the known names
