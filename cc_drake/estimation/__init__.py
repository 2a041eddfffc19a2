"""Estimating a factor's value with a tree of experiments (plans), and a baseline.

- :class:`TreeConfig`, :func:`resolve_tree_config`, :func:`read_tree_config`: which
  factor, depth, budget and scene.
- :func:`build_tree`: every node's plan searched by CEM to split its interval in two
  halves; resumable node by node. :class:`PlanTree`: load a tree folder, estimate a
  cube (interval, path, per-decision margin).
- :func:`evaluate_tree`: held-out cubes, coverage and midpoint error per depth, beside
  sbi's neural posterior estimation at equal simulation budget (optional: ``sbi``).

See ``docs/estimation.md``.
"""

from cc_drake.estimation.build import build_tree, node_episodes, node_scenario
from cc_drake.estimation.config import (
    MAX_DEPTH,
    TreeConfig,
    check_value,
    default_nuisance,
    resolve_tree_config,
)
from cc_drake.estimation.node import Decision, NodeClassifier, node_ids
from cc_drake.estimation.tree import (
    Estimate,
    PlanTree,
    TreeNode,
    read_tree_config,
    rollout_engines,
)

__all__ = [
    "MAX_DEPTH",
    "Decision",
    "Estimate",
    "NodeClassifier",
    "PlanTree",
    "TreeConfig",
    "TreeNode",
    "build_tree",
    "check_value",
    "default_nuisance",
    "node_episodes",
    "node_ids",
    "node_scenario",
    "read_tree_config",
    "resolve_tree_config",
    "rollout_engines",
]
