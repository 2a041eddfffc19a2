"""Validation of a :class:`~cc_drake.scenarios.model.Scenario`.

Every check raises a ``ValueError`` whose message names the scenario, the
field (as a path such as ``groups[1].cells[0].ranges['mass']``) and the
offending value, so a mistake in a YAML file is found before anything is
simulated.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from cc_drake.factors import FACTOR_NAMES, FACTOR_RANGES, Factors
from cc_drake.scenarios.cells import causal_joint, compiled_groups
from cc_drake.scenarios.model import CausalModel, Group, Scenario


class _Checker:
    """Formats errors as ``scenario 'name': field = value: problem``."""

    def __init__(self, scenario: Scenario) -> None:
        self.prefix = f"scenario {scenario.name!r}"

    def fail(self, where: str, value: object, problem: str) -> None:
        raise ValueError(f"{self.prefix}: {where} = {value!r}: {problem}")

    def factor(self, where: str, name: object) -> None:
        if name not in FACTOR_NAMES:
            self.fail(where, name, f"unknown factor; known: {list(FACTOR_NAMES)}")

    def range(self, where: str, factor: str, value: object) -> None:
        """A ``[low, high]`` range of a known factor."""
        if not isinstance(value, Sequence) or isinstance(value, str) or len(value) != 2:
            self.fail(where, value, "a range must be a list [low, high]")
        low, high = value
        for number in (low, high):
            if isinstance(number, bool) or not isinstance(number, (int, float)):
                self.fail(where, value, "range bounds must be numbers")
            if not math.isfinite(number):
                self.fail(where, value, "range bounds must be finite")
        if low > high:
            self.fail(where, value, "low > high; write a range as [low, high]")
        full_low, full_high = FACTOR_RANGES[factor]
        if low < full_low or high > full_high:
            self.fail(where, value, f"outside the full range [{full_low}, {full_high}] of {factor}")

    def count(self, where: str, value: object, *, minimum: int) -> None:
        if isinstance(value, bool) or not isinstance(value, int) or value < minimum:
            self.fail(where, value, f"must be an integer >= {minimum}")


def validate_scenario(scenario: Scenario) -> None:
    """Check a scenario; raise ``ValueError`` naming the first bad field.

    Checked: a non-empty name; exactly two groups, each non-empty; known
    factors; ranges ``[low, high]`` with low <= high inside the factor's full
    range (docs/design.md#factors); positive finite weights; a well-formed causal model and
    ``when`` conditions; a secondary factor the groups do not name; no object
    that could belong to both groups; seed >= 0; object counts >= 1.
    """
    check = _Checker(scenario)
    if not isinstance(scenario.name, str) or not scenario.name:
        check.fail("name", scenario.name, "must be a non-empty string")
    check.count("seed", scenario.seed, minimum=0)
    for set_name in ("fit", "eval", "test"):
        counts = getattr(scenario.objects, set_name)
        where = f"objects.{set_name}"
        if not isinstance(counts, Sequence) or len(counts) != 2:
            check.fail(where, counts, "must be [n0, n1], the objects of group 0 and group 1")
        for group_number, count in enumerate(counts):
            check.count(f"{where}[{group_number}]", count, minimum=1)
    if scenario.causal_model is not None:
        _check_causal_model(check, scenario.causal_model)
    if len(scenario.groups) != 2:
        check.fail("groups", f"<{len(scenario.groups)} groups>", "a scenario has exactly 2 groups")
    for number, group in enumerate(scenario.groups):
        _check_group(check, scenario, group, f"groups[{number}]")
    _check_secondary(check, scenario)
    _check_compiled(check, scenario)


def _check_group(check: _Checker, scenario: Scenario, group: Group, where: str) -> None:
    if group.cells and group.when:
        check.fail(where, "<cells and when>", "give either cells or when, not both")
    if not group.cells and not group.when:
        check.fail(where, "<no cells, no when>", "empty group: give cells (or when)")
    if group.cells and scenario.causal_model is not None:
        check.fail(f"{where}.cells", "<cells>", "with a causal_model, define the group by when")
    for number, cell in enumerate(group.cells):
        cell_where = f"{where}.cells[{number}]"
        if not cell.ranges:
            check.fail(f"{cell_where}.ranges", cell.ranges, "empty cell: name a factor range")
        for factor, value in cell.ranges.items():
            check.factor(f"{cell_where}.ranges", factor)
            check.range(f"{cell_where}.ranges[{factor!r}]", factor, value)
        weight = cell.weight
        if isinstance(weight, bool) or not isinstance(weight, (int, float)):
            check.fail(f"{cell_where}.weight", weight, "must be a number > 0")
        if not (math.isfinite(weight) and weight > 0):
            check.fail(f"{cell_where}.weight", weight, "must be finite and > 0")
    if not group.when:
        return
    model = scenario.causal_model
    if model is None:
        check.fail(f"{where}.when", group.when, "when needs a causal_model")
    ranges = {variable.factor: variable.ranges for variable in model.variables}
    for factor, index in group.when.items():
        if factor not in ranges:
            check.fail(
                f"{where}.when", factor, f"not a variable of the causal model {model.name!r}"
            )
        check.count(f"{where}.when[{factor!r}]", index, minimum=1)
        if index > len(ranges[factor]):
            check.fail(
                f"{where}.when[{factor!r}]", index, f"{factor} has {len(ranges[factor])} ranges"
            )


def _check_causal_model(check: _Checker, model: CausalModel) -> None:
    seen: list[str] = []
    if not model.variables:
        check.fail("causal_model.variables", model.variables, "a causal model needs variables")
    for number, variable in enumerate(model.variables):
        where = f"causal_model.variables[{number}]"
        check.factor(f"{where}.factor", variable.factor)
        if variable.factor in seen:
            check.fail(f"{where}.factor", variable.factor, "named twice in the causal model")
        if not variable.ranges:
            check.fail(f"{where}.ranges", variable.ranges, "a variable needs at least one range")
        for range_number, value in enumerate(variable.ranges):
            check.range(f"{where}.ranges[{range_number}]", variable.factor, value)
        _check_disjoint(check, f"{where}.ranges", variable.ranges)
        if variable.parent and variable.parent not in seen:
            check.fail(f"{where}.parent", variable.parent, "must be an earlier variable's factor")
        if variable.parent and not variable.noise:
            check.fail(f"{where}.noise", variable.noise, "a child needs noise values, e.g. [0, 1]")
        if not variable.parent and variable.noise:
            check.fail(f"{where}.noise", variable.noise, "the root takes no noise (it is uniform)")
        if len(set(variable.noise)) != len(variable.noise):
            check.fail(f"{where}.noise", variable.noise, "noise values must be distinct")
        seen.append(variable.factor)
    try:
        causal_joint(model)
    except ValueError as error:
        raise ValueError(f"{check.prefix}: {error}") from None


def _check_disjoint(check: _Checker, where: str, ranges: list[list[float]]) -> None:
    for first in range(len(ranges)):
        for second in range(first + 1, len(ranges)):
            (low_a, high_a), (low_b, high_b) = ranges[first], ranges[second]
            if max(low_a, low_b) <= min(high_a, high_b):
                check.fail(where, ranges, f"ranges {first} and {second} overlap")


def _check_secondary(check: _Checker, scenario: Scenario) -> None:
    secondary = scenario.secondary
    if secondary is None:
        return
    check.factor("secondary.factor", secondary.factor)
    named = {factor for group in scenario.groups for cell in group.cells for factor in cell.ranges}
    if scenario.causal_model is not None:
        named.update(variable.factor for variable in scenario.causal_model.variables)
    if secondary.factor in named:
        check.fail("secondary.factor", secondary.factor, "already set by the groups")
    if not secondary.ranges:
        check.fail("secondary.ranges", secondary.ranges, "give at least one range")
    for number, value in enumerate(secondary.ranges):
        check.range(f"secondary.ranges[{number}]", secondary.factor, value)


def _check_compiled(check: _Checker, scenario: Scenario) -> None:
    """No empty group after conditioning; no box shared by both groups."""
    groups = compiled_groups(scenario)
    for number, cells in enumerate(groups):
        if not cells:
            when = scenario.groups[number].when
            check.fail(
                f"groups[{number}].when", when, "empty group: no object of the model matches"
            )
    defaults = Factors().as_dict()
    for cell_0 in groups[0]:
        for cell_1 in groups[1]:
            factors = set(cell_0.ranges) | set(cell_1.ranges)
            boxes = [
                [cell.ranges.get(factor, [defaults[factor]] * 2) for factor in sorted(factors)]
                for cell in (cell_0, cell_1)
            ]
            if all(max(a[0], b[0]) <= min(a[1], b[1]) for a, b in zip(*boxes, strict=True)):
                check.fail(
                    "groups",
                    {"group 0": cell_0.ranges, "group 1": cell_1.ranges},
                    "the groups overlap: an object could belong to both",
                )
