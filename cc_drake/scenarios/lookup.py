"""One scenario from whatever the user typed: a built-in name, a file or YAML text.

This is the top of the package's import graph (model <- cells <- validation <-
io <- families <- lookup): it needs both the built-in families and the YAML
reader, and the families need the reader for the shipped RQ5 files, so the
lookup cannot live in :mod:`cc_drake.scenarios.io` without an import cycle.
"""

from __future__ import annotations

import os
from pathlib import Path

from cc_drake.scenarios.families import get_scenario, is_builtin_name
from cc_drake.scenarios.io import read_scenario, scenario_from_yaml
from cc_drake.scenarios.model import Scenario


def load_scenario(spec: str | os.PathLike) -> Scenario:
    """A scenario from a built-in name, a YAML file path or YAML text.

    ``spec`` is tried in that order: a built-in name such as "rq1/mass" or
    "rq5/C1" (see :func:`cc_drake.scenarios.scenario_names`), then an existing
    file, then, if it holds a newline or a ``:``, YAML text.

    >>> load_scenario("rq3/size/4").name
    'rq3/size/4'

    Raises:
        ValueError: unknown name, invalid YAML or an invalid scenario.
        FileNotFoundError: ``spec`` looks like a path (ends in .yaml/.yml) but
            the file does not exist.
    """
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
