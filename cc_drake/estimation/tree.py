"""The plan tree: nodes on disk, the descent, and the estimate of one cube.

A depth-d tree has 2**d - 1 nodes (ids "r", "r0", "r1", "r00", ... breadth first; a
node's children append its half, 0 or 1) and 2**d leaf intervals. Estimating a cube
runs the root's plan on it, assigns its trajectory with the root's q_M, moves into the
chosen half's node and repeats: d episodes. Stopping after k < d decisions gives the
depth-k estimate, so one tree gives every depth 1..d.

Folder layout (written by :func:`cc_drake.estimation.build_tree`)::

    DIR/config.yaml                 the TreeConfig (Drake's typed YAML)
    DIR/versions.json, build.json   software versions; budget and time (when complete)
    DIR/nodes/<id>/scenario.yaml    the node's scenario (Drake typed YAML)
    DIR/nodes/<id>/search/          CEM checkpoint.json and iterations.csv
    DIR/nodes/<id>/plan.npy         (6, 9) the node's plan
    DIR/nodes/<id>/references.npy   (N, 198, 3) its trajectories on the reference objects
    DIR/nodes/<id>/reference_factors.npy (N, 5), reference_labels.npy (N,)
    DIR/nodes/<id>/node.json        interval, medoids, search scores
    DIR/nodes/<id>/manifest.json    every file of the node, size and SHA-256 (written last)

q_M is refitted from the references on load (exhaustive k-medoids: deterministic), and
the medoids found are checked against ``node.json``, so a loaded tree gives exactly the
estimates of the tree that was saved.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from cc_drake.estimation.config import TreeConfig, check_value
from cc_drake.estimation.node import ROOT, Decision, NodeClassifier, child_id, node_ids, split
from cc_drake.experiment.manifest import check_manifest
from cc_drake.factors import FACTOR_NAMES
from cc_drake.files import read_json
from cc_drake.scoring import Scorer
from cc_drake.typed_yaml import load_typed

__all__ = ["NODE_FILES", "Estimate", "PlanTree", "TreeNode", "read_tree_config",
           "rollout_engines", "scene_recorded"]

NODE_FILES = ("plan.npy", "references.npy", "reference_factors.npy",
              "reference_labels.npy", "node.json")
"""What a finished node's folder holds; node.json is written last."""


def rollout_engines(*, backend: str = "threads", workers: int | None = None, config=None):
    """The default simulator: ``factor_sets -> RolloutEngine`` (Drake), every engine in the
    scene ``config`` (a :class:`cc_drake.scene.SceneConfig`; a tree's is
    ``TreeConfig.scene``).

    Anything with the same shape plugs in (see :mod:`cc_drake.estimation.synthetic`):
    a callable taking a list of :class:`cc_drake.Factors` and returning a context
    manager with ``len()`` and ``run(plans) -> [result]``, each result with
    ``trajectories`` (N, 198, 3), ``failures`` (N,) and ``num_failed``.
    """

    def make(factor_sets):
        from cc_drake.rollout import RolloutEngine

        return RolloutEngine(factor_sets, backend=backend, workers=workers, config=config)

    return make


@dataclass(frozen=True)
class TreeNode:
    """A finished node: its id, interval, plan, references and q_M (see the module doc)."""

    id: str
    interval: tuple[float, float]
    plan: np.ndarray
    references: np.ndarray
    reference_factors: np.ndarray
    reference_labels: np.ndarray
    info: dict[str, Any]
    classifier: NodeClassifier


@dataclass(frozen=True)
class Estimate:
    """The estimate of one cube.

    interval: (low, high) of the node reached. path: the ids of the nodes that decided,
    root first; halves: their decisions (0 low half, 1 high half); decisions: each with
    its margin; leaf: the id of the interval returned. failure: why the descent stopped
    early (a failed episode), else None.
    """

    factor: str
    interval: tuple[float, float]
    path: list[str]
    halves: list[int]
    decisions: list[Decision]
    leaf: str
    failure: str | None = None

    @property
    def midpoint(self) -> float:
        return 0.5 * (self.interval[0] + self.interval[1])

    def to_dict(self) -> dict[str, Any]:
        return {"factor": self.factor, "interval": list(self.interval),
                "midpoint": self.midpoint, "path": list(self.path), "halves": self.halves,
                "leaf": self.leaf, "depth": len([h for h in self.halves if h >= 0]),
                "margins": [d.margin for d in self.decisions],
                "decisions": [d.to_dict() for d in self.decisions], "failure": self.failure}


class PlanTree:
    """A finished plan tree: :meth:`load` a folder, :meth:`estimate` a cube.

    config: the :class:`TreeConfig`; nodes: id -> :class:`TreeNode`.
    """

    def __init__(self, config: TreeConfig, nodes: Mapping[str, TreeNode],
                 directory: Path | None = None):
        missing = [n for n in node_ids(config.depth) if n not in nodes]
        if missing:
            raise ValueError(f"PlanTree: nodes {missing} are missing")
        self.config = config
        self.nodes = dict(nodes)
        self.directory = directory

    @property
    def depth(self) -> int:
        return self.config.depth

    @property
    def factor(self) -> str:
        return self.config.factor

    def plans(self) -> np.ndarray:
        """(n_nodes, 6, 9) the nodes' plans, breadth first (the order of node_ids)."""
        return np.stack([self.nodes[n].plan for n in node_ids(self.depth)])

    def leaf_intervals(self, depth: int | None = None) -> list[tuple[float, float]]:
        """The 2**depth intervals of a depth (default: the tree's), low to high."""
        depth = self.depth if depth is None else depth
        intervals = [tuple(self.config.interval)]
        for _ in range(depth):
            intervals = [split(i, half) for i in intervals for half in (0, 1)]
        return intervals

    def descend(self, decide: Callable[[str], Decision], *, depth: int | None = None) -> Estimate:
        """The estimate from ``decide(node_id) -> Decision``, stopping after ``depth``
        decisions (default: the tree's depth) or at a failed episode."""
        depth = self.depth if depth is None else depth
        if not (isinstance(depth, int) and 1 <= depth <= self.depth):
            raise ValueError(f"depth {depth!r} is invalid: must be from 1 to {self.depth}")
        node, interval, decisions = ROOT, self.config.interval, []
        failure = None
        for _ in range(depth):
            decision = decide(node)
            decisions.append(decision)
            if decision.half < 0:
                failure = decision.failure
                break
            interval = split(interval, decision.half)
            node = child_id(node, decision.half)
        return Estimate(factor=self.factor, interval=(float(interval[0]), float(interval[1])),
                        path=[d.node for d in decisions], halves=[d.half for d in decisions],
                        decisions=decisions, leaf=node, failure=failure)

    def estimate(self, factors, *, engines=None, depth: int | None = None,
                 assignment: str | None = None) -> Estimate:
        """Estimate the factor of one cube (:class:`cc_drake.Factors`) by simulation.

        The cube's factor must lie in the root interval (ValueError otherwise, before
        anything is simulated). engines: the simulator (default :func:`rollout_engines`
        in the tree's scene). assignment: the nodes' rule (default: the config's). Runs
        one episode per decision on one engine built for the cube.
        """
        assignment = self.config.assignment if assignment is None else assignment
        check_value(self.factor, getattr(factors, self.factor), self.config.interval)
        if engines is None:
            engines = rollout_engines(backend="serial", config=self.config.scene)
        with engines([factors]) as engine:
            def decide(node: str) -> Decision:
                result = engine.run(self.nodes[node].plan)[0]
                return self.nodes[node].classifier.decide(
                    node, result.trajectories, result.failures, assignment=assignment)[0]

            return self.descend(decide, depth=depth)

    @classmethod
    def load(cls, directory: str | os.PathLike) -> PlanTree:
        """Load a finished tree; FileNotFoundError naming every missing file, ValueError
        for a corrupt one or one that differs from its node's manifest."""
        directory = Path(directory)
        config = read_tree_config(directory)
        missing = [f"nodes/{n}/{name}" for n in node_ids(config.depth) for name in NODE_FILES
                   if not (directory / "nodes" / n / name).is_file()]
        if missing:
            shown = ", ".join(missing[:6]) + (f" and {len(missing) - 6} more"
                                              if len(missing) > 6 else "")
            raise FileNotFoundError(
                f"tree folder {directory} is incomplete: missing {shown}; finish it by "
                "rerunning the same `cc-drake estimate build` command")
        damaged = {n: check_manifest(directory / "nodes" / n) for n in node_ids(config.depth)}
        damaged = {n: d for n, d in damaged.items() if d}
        if damaged:
            shown = "; ".join(f"nodes/{n}/{d}" for n, ds in damaged.items() for d in ds)
            raise ValueError(f"tree folder {directory} is damaged: {shown}; rerun the same "
                             "`cc-drake estimate build` command to rebuild what is damaged")
        scorer = Scorer(config.scorer)
        nodes = {n: load_node(directory / "nodes" / n, n, scorer) for n in node_ids(config.depth)}
        return cls(config, nodes, directory=directory)


def read_tree_config(directory: Path) -> TreeConfig:
    """The TreeConfig of a tree folder; FileNotFoundError / ValueError naming the file.

    A config.yaml written before trees recorded their scene loads with the default
    scene (:func:`scene_recorded` tells them apart)."""
    path = Path(directory) / "config.yaml"
    if not Path(directory).is_dir():
        raise FileNotFoundError(f"tree folder {directory} does not exist")
    if not path.is_file():
        raise FileNotFoundError(f"tree folder {directory} has no config.yaml: not a tree "
                                "built by `cc-drake estimate build`")
    data = _saved_data(path)
    if isinstance(data, dict) and "rq" in data and "depth" not in data:
        raise ValueError(f"{directory} is a results folder of `cc-drake experiment` (its "
                         "config.yaml has rq, cem, scene, ...), not a plan-tree folder; give "
                         "a folder built by `cc-drake estimate build`")
    try:
        return load_typed(path.read_text(encoding="utf-8"), schema=TreeConfig)
    except ValueError as error:
        raise ValueError(f"{path} is corrupt: {error}") from None


def scene_recorded(directory: Path) -> bool:
    """Whether a tree folder's config.yaml records the scene its tree was built in (one
    written before trees recorded theirs does not)."""
    data = _saved_data(Path(directory) / "config.yaml")
    return isinstance(data, dict) and "scene" in data


def _saved_data(path: Path) -> Any:
    """A config.yaml as plain data; ValueError naming a corrupt file."""
    try:
        return yaml.safe_load(path.read_text(encoding="utf-8"))
    except (yaml.YAMLError, UnicodeDecodeError) as error:
        raise ValueError(f"{path} is corrupt: {error}") from None


def load_node(folder: Path, node: str, scorer) -> TreeNode:
    """One finished node from its folder; ValueError naming the file if inconsistent."""
    info = read_json(folder / "node.json", what="node")
    arrays = {}
    for name in NODE_FILES[:-1]:
        try:
            arrays[name] = np.load(folder / name, allow_pickle=False)
        except (ValueError, OSError) as error:
            raise ValueError(f"{folder / name} is corrupt: {error}") from None
    plan, references = arrays["plan.npy"], arrays["references.npy"]
    labels = arrays["reference_labels.npy"]
    if plan.shape != (6, 9) or references.ndim != 3 or labels.shape != references.shape[:1]:
        raise ValueError(f"node {folder} is corrupt: plan {plan.shape}, references "
                         f"{references.shape}, labels {labels.shape}")
    values = arrays["reference_factors.npy"][:, FACTOR_NAMES.index(info["factor"])]
    classifier = NodeClassifier(references, labels, scorer=scorer, values=values,
                                split_value=split(tuple(info["interval"])))
    if classifier.medoid_indices.tolist() != list(info.get("medoid_indices", [])):
        raise ValueError(f"{folder / 'node.json'} does not match its references: medoids "
                         f"{info.get('medoid_indices')} saved, "
                         f"{classifier.medoid_indices.tolist()} refitted")
    return TreeNode(id=node, interval=tuple(info["interval"]), plan=plan, references=references,
                    reference_factors=arrays["reference_factors.npy"], reference_labels=labels,
                    info=info, classifier=classifier)
