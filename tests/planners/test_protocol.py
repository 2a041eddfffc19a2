"""The planners' side of the runner's interface (cc_drake.planners.protocol), and the
layering it allows: nothing under cc_drake/planners imports the experiment layer."""

import ast
import json
import math
from pathlib import Path

import cc_drake.planners as package
from cc_drake.planners import IterationRow

PACKAGE_DIR = Path(package.__file__).parent
ABOVE = ("cc_drake.experiment", "cc_drake.cli", "pydrake")
"""What a planner never imports: the runner and the command line hand it all it needs
(objective, engine, seed, checkpoint), and it never builds a Drake diagram."""


def imported_modules(path: Path) -> set[str]:
    """Every module ``path`` imports anywhere in its code (not doctests), relative
    imports resolved."""
    package_parts = ["cc_drake", "planners", *path.relative_to(PACKAGE_DIR).parent.parts]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom):
            base = package_parts[:len(package_parts) - node.level + 1] if node.level else []
            found.add(".".join([*base, *([node.module] if node.module else [])]))
        elif isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
    return found


def test_iteration_row_round_trips_exactly():
    row = IterationRow(iteration=3, best_reward=1.0 / 3.0, mean_reward=math.nan,
                       elite_rewards=(0.1, 0.2), f1=1.0, silhouette=-1.0, best_so_far=2.0 / 3.0,
                       n_failed=2, seconds=0.5)
    again = IterationRow.from_dict(json.loads(json.dumps(row.to_dict())))
    assert again.best_reward == row.best_reward and math.isnan(again.mean_reward)
    assert again.elite_rewards == row.elite_rewards and again.n_failed == 2


def test_no_planner_module_imports_the_experiment_layer_or_drake():
    modules = sorted(PACKAGE_DIR.rglob("*.py"))
    assert {"protocol.py", "algorithm.py", "adapter.py", "config.py"} <= {m.name for m in modules}
    above = {str(path.relative_to(PACKAGE_DIR)): sorted(name for name in imported_modules(path)
                                                      if name.startswith(ABOVE))
             for path in modules}
    assert {path: names for path, names in above.items() if names} == {}
