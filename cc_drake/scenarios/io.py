"""Scenario YAML: parse, read, write (docs/design.md#scenarios).

Scenarios are read with Drake's ``yaml_load_typed`` against the
:class:`~cc_drake.scenarios.model.Scenario` schema and written with
``yaml_dump_typed``; every scenario read is validated
(:func:`~cc_drake.scenarios.validation.validate_scenario`). Looking a scenario
up by built-in name, file path or text is :func:`cc_drake.scenarios.load_scenario`
(module :mod:`cc_drake.scenarios.lookup`), which sits above the families.

>>> scenario = scenario_from_yaml(
...     "name: my/mass\\n"
...     "groups:\\n"
...     "  - cells: [{ranges: {mass: [0.01, 0.1]}}]\\n"
...     "  - cells: [{ranges: {mass: [0.4, 0.5]}}]\\n"
... )
>>> scenario.groups[1].cells[0].ranges, scenario.objects.fit
({'mass': [0.4, 0.5]}, [10, 10])
>>> scenario_from_yaml(scenario_to_yaml(scenario)) == scenario
True
"""

from __future__ import annotations

import os
import re
from pathlib import Path

import yaml
from pydrake.common.yaml import yaml_dump_typed, yaml_load_typed

from cc_drake.scenarios.model import Scenario
from cc_drake.scenarios.validation import validate_scenario


def scenario_from_yaml(text: str, *, source: str = "<yaml text>") -> Scenario:
    """Parse and validate a scenario from YAML text.

    Raises:
        ValueError: on YAML that does not fit the schema or a scenario that
            fails validation; the message names the field and the value.
    """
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
