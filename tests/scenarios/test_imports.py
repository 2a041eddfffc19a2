"""The modules of ``cc_drake.scenarios`` import one another without a cycle.

Every import statement counts, also those inside functions, since a deferred
import only hides a cycle. ``model`` (the dataclasses) imports no module of
the package, so any module can use the data types.
"""

import ast
import graphlib
import importlib
from pathlib import Path

import cc_drake.scenarios as package

PACKAGE_DIR = Path(package.__file__).parent
PREFIX = "cc_drake.scenarios."


def imported_modules(path: Path) -> set[str]:
    """The package modules ``path`` imports anywhere in its code (not doctests)."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom) and node.module:
            if node.module.startswith(PREFIX):
                found.add(node.module.removeprefix(PREFIX).split(".")[0])
            elif node.module == "cc_drake.scenarios":
                found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.Import):
            found.update(
                alias.name.removeprefix(PREFIX).split(".")[0]
                for alias in node.names
                if alias.name.startswith(PREFIX)
            )
    return found


def import_graph() -> dict[str, set[str]]:
    modules = {path.stem: path for path in PACKAGE_DIR.glob("*.py") if path.stem != "__init__"}
    return {name: imported_modules(path) & set(modules) for name, path in modules.items()}


def test_the_package_import_graph_has_no_cycle():
    graph = import_graph()
    assert {"model", "cells", "validation", "io", "families", "lookup", "sampling"} <= set(graph)
    order = list(graphlib.TopologicalSorter(graph).static_order())  # raises CycleError
    assert order.index("model") < order.index("io") < order.index("families")
    assert order.index("families") < order.index("lookup")


def test_model_is_pure_data():
    tree = ast.parse((PACKAGE_DIR / "model.py").read_text(encoding="utf-8"))
    imported = {
        name.split(".")[0]
        for node in ast.walk(tree)
        if isinstance(node, (ast.Import, ast.ImportFrom))
        for name in (
            [alias.name for alias in node.names] if isinstance(node, ast.Import) else [node.module]
        )
    }
    assert imported == {"dataclasses"}


def test_every_exported_name_resolves():
    assert [name for name in package.__all__ if not hasattr(package, name)] == []
    assert package.load_scenario.__module__ == "cc_drake.scenarios.lookup"
    assert package.scenario_from_yaml.__module__ == "cc_drake.scenarios.io"
    assert package.Scenario.__module__ == "cc_drake.scenarios.model"


def test_every_import_of_the_package_in_the_repository_resolves():
    root = PACKAGE_DIR.parents[1]
    unresolved = []
    for folder in ("cc_drake", "tests", "experiments"):
        for path in (root / folder).rglob("*.py"):
            for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
                if isinstance(node, ast.ImportFrom) and (node.module or "").startswith(
                    "cc_drake.scenarios"
                ):
                    module = importlib.import_module(node.module)
                    unresolved += [
                        f"{path.relative_to(root)}: {node.module}.{alias.name}"
                        for alias in node.names
                        if not hasattr(module, alias.name)
                    ]
    assert unresolved == []
