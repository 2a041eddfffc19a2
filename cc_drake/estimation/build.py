"""Build a plan tree node by node, resumably (the CEM inside a node from its checkpoint).

For each node, breadth first (a child needs nothing from its parent but its interval):

1. the node's scenario: half 0 ``[low, mid]`` against half 1 ``(mid, high]`` of the
   factor (with ``gap`` > 0, a band of that fraction of the width around mid is left
   out of the search), the nuisance factors drawn from their ranges in both halves;
   fit and eval objects drawn by the scenario layer with the node's own seed
   (:func:`cc_drake.experiment.derived_seeds` of the build seed and
   ``"estimate/<factor>/<node id>"``);
2. CEM through the experiment layer (:class:`CEMPlanner`, :class:`PlanObjective`,
   :class:`CheckpointStore` in ``nodes/<id>/search/``): R = C + 0.1 S on the eval set,
   checkpointed after every iteration;
3. the best plan re-run on the fit and eval objects and on ``references`` new objects
   per half (the scenario's test set; they sharpen the boundary q_M learns): the node's
   references, q_M fitted on them (:class:`~cc_drake.estimation.node.NodeClassifier`);
4. the node's files, ``node.json``, then ``manifest.json`` over them all (the node is
   finished while its manifest holds: :mod:`cc_drake.experiment.manifest`).

One build at a time writes into a folder (:class:`~cc_drake.experiment.lock.FolderLock`).
On a rerun every finished node is checked against its manifest: a damaged node is
rebuilt (from its search checkpoint when that is intact, which gives the same node), a
node finished without a manifest (built before manifests, or killed just before it) is
loaded and checked and then adopted, or rebuilt.

A build killed at any moment resumes from the last finished CEM iteration of the
unfinished node and ends with the files of an uninterrupted build (tested). Episodes
are counted exactly: every CEM plan on every fit + eval object, plus the references.
"""

from __future__ import annotations

import math
import os
import shutil
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from cc_drake.estimation.config import TreeConfig
from cc_drake.estimation.node import NodeClassifier, node_ids, split
from cc_drake.estimation.tree import (
    NODE_FILES,
    PlanTree,
    read_tree_config,
    rollout_engines,
    scene_recorded,
)
from cc_drake.experiment import CheckpointStore, PlanObjective
from cc_drake.experiment.config import derived_seeds
from cc_drake.experiment.lock import FolderLock
from cc_drake.experiment.manifest import check_manifest, remove_manifest, write_manifest
from cc_drake.factors import FACTOR_NAMES
from cc_drake.files import write_json_atomic, write_npy_atomic, write_text_atomic
from cc_drake.planners import CEMPlanner, SearchProblem
from cc_drake.scoring import Scorer
from cc_drake.typed_yaml import config_differences

__all__ = ["build_tree", "node_episodes", "node_scenario"]


def node_seeds(config: TreeConfig, node: str) -> tuple[int, int]:
    """(objects seed, planner seed) of a node."""
    return derived_seeds(config.seed, f"estimate/{config.factor}/{node}")


def node_scenario(config: TreeConfig, node: str, interval: tuple[float, float]):
    """The scenario of a node: its two halves as groups, nuisance in both."""
    from cc_drake.scenarios import Cell, Group, ObjectCounts, Scenario

    low, high = interval
    mid = split(interval)
    band = 0.5 * config.gap * (high - low)
    halves = ([low, mid - band], [mid + band if band > 0 else float(np.nextafter(mid, high)),
                                  high])
    nuisance = {name: list(r) for name, r in config.nuisance.items()}
    counts = [config.objects, config.objects]
    return Scenario(
        name=f"estimate/{config.factor}/{node}",
        description=f"plan tree node {node}: {config.factor} in {halves[0]} vs {halves[1]}",
        groups=[Group(cells=[Cell(ranges={config.factor: half, **nuisance})]) for half in halves],
        seed=node_seeds(config, node)[0],
        objects=ObjectCounts(fit=counts, eval=counts,
                             test=[max(config.references, 1)] * 2),
    )


def node_episodes(config: TreeConfig, iterations: int | None = None) -> int:
    """Episodes one node simulates: CEM's plans on 4 x objects, then the references
    (the search's objects and 2 x references more)."""
    iterations = config.search.n_iterations if iterations is None else iterations
    objects = 4 * config.objects
    return iterations * config.search.n_plans * objects + objects + 2 * config.references


def build_tree(
    *,
    config: TreeConfig,
    out: str | os.PathLike,
    engines=None,
    quiet: bool = False,
    callback: Callable[[str, object], None] | None = None,
) -> PlanTree:
    """Build (or resume) a tree into ``out``; returns the loaded :class:`PlanTree`.

    engines: the simulator, ``factor_sets -> engine`` (default: Drake's rollout engine in
    ``config.scene``, threads, its default workers). callback(node_id, IterationRow)
    after every CEM iteration. Raises ValueError / PermissionError before any simulation
    for a folder holding another tree (the scene included) or one that is not writable.
    """
    engines = rollout_engines(config=config.scene) if engines is None else engines
    out = _make_folder(Path(out))
    with FolderLock(out):
        _prepare_folder(out, config)
        return _build(config, out, engines, quiet=quiet, callback=callback)


def _build(config: TreeConfig, out: Path, engines, *, quiet: bool, callback) -> PlanTree:
    ids = node_ids(config.depth)
    planner = CEMPlanner(config.search)
    stores = {n: CheckpointStore(out / "nodes" / n / "search", identity=_identity(config, n))
              for n in ids}
    for store in stores.values():  # a corrupt or foreign checkpoint fails before any work
        if (store.directory.parent / "node.json").is_file():
            continue  # a finished node: checked with its manifest below
        state = store.load()
        if state is not None:
            planner.check_state(state, seed=node_seeds(config, store.identity["node"])[1])
    _settle_nodes(config, out, ids, stores, planner, quiet=quiet)
    done_iterations = sum(len(s.rows) for s in stores.values())
    from tqdm import tqdm

    with tqdm(total=len(ids) * planner.n_iterations, initial=done_iterations, disable=quiet,
              desc=f"tree {config.factor} depth {config.depth}", unit="it", file=sys.stderr,
              dynamic_ncols=True) as bar:
        intervals = {"r": config.interval}
        for node in ids:
            for half in (0, 1):
                intervals[node + str(half)] = split(intervals[node], half)
            folder = out / "nodes" / node
            if (folder / "node.json").is_file():
                continue
            bar.set_description(f"tree {config.factor} node {node}")

            def on_row(row, node=node):
                bar.update(1)
                bar.set_postfix(best=f"{row.best_so_far:.3f}", f1=f"{row.f1:.2f}")
                if callback is not None:
                    callback(node, row)

            _build_node(config, node, intervals[node], folder, stores[node], planner,
                        engines, on_row)
    tree = PlanTree.load(out)
    _write_build_summary(out, tree)
    return tree


NODE_RECOMPUTABLE = (*NODE_FILES, "scenario.yaml", "search/iterations.csv", "manifest.json")
"""The files of a finished node that a resume from its finished search rewrites."""


def _settle_nodes(config, out: Path, ids, stores, planner, *, quiet: bool) -> None:
    """Check every finished node: intact ones stay, legacy ones are adopted after a
    full load, damaged ones are cleared for a rebuild (keeping an intact finished
    search checkpoint)."""
    from cc_drake.estimation.tree import load_node

    scorer = Scorer(config.scorer)
    for node in ids:
        folder = out / "nodes" / node
        if not (folder / "node.json").is_file() and not (folder / "manifest.json").exists():
            continue
        damages = check_manifest(folder)
        if damages == []:
            continue
        if damages is None:
            try:
                load_node(folder, node, scorer)
            except (ValueError, KeyError, TypeError, OSError) as error:
                damages = [f"node.json or its arrays: {error}"]
            else:
                write_manifest(folder)
                if not quiet:
                    print(f"node {node}: finished before manifests were written; it loads "
                          "and checks out, manifest.json written", file=sys.stderr)
                continue
        names = [getattr(d, "name", None) for d in damages]
        keep = all(name in NODE_RECOMPUTABLE for name in names)
        if keep:
            try:
                state = stores[node].load()
                keep = state is not None and len(stores[node].rows) == planner.n_iterations
                if keep:
                    planner.check_state(state, seed=node_seeds(config, node)[1])
            except ValueError:
                keep = False
        remove_manifest(folder)
        (folder / "node.json").unlink(missing_ok=True)
        if keep:
            for name in NODE_RECOMPUTABLE:
                (folder / name).unlink(missing_ok=True)
        else:
            shutil.rmtree(folder)
            stores[node] = CheckpointStore(folder / "search", identity=_identity(config, node))
        if not quiet:
            how = "from its search checkpoint" if keep else "from the start"
            print(f"node {node}: damaged ({'; '.join(map(str, damages))}): rebuilding it "
                  f"{how}", file=sys.stderr)


def _identity(config: TreeConfig, node: str) -> dict:
    objects_seed, planner_seed = node_seeds(config, node)
    return {"node": node, "factor": config.factor, "seed": config.seed,
            "objects_seed": objects_seed, "planner_seed": planner_seed}


def _build_node(config, node, interval, folder, store, planner, engines, on_row) -> None:
    from cc_drake.scenarios import sample_object_sets, scenario_to_yaml

    folder.mkdir(parents=True, exist_ok=True)
    for stale in folder.rglob(".*.tmp"):  # left by a run killed mid-write
        stale.unlink()
    scenario = node_scenario(config, node, interval)
    write_text_atomic(folder / "scenario.yaml", scenario_to_yaml(scenario))
    sets = sample_object_sets(scenario)
    scorer = Scorer(config.scorer)
    start = time.perf_counter()
    with engines(sets.fit.factors + sets.eval.factors) as engine:
        objective = PlanObjective(engine=engine, scorer=scorer, fit_labels=sets.fit.labels,
                                  eval_labels=sets.eval.labels)
        problem = SearchProblem(objective=objective, engine=engine, scorer=scorer,
                                fit=sets.fit, eval=sets.eval, seed=node_seeds(config, node)[1],
                                cell=scenario.name)
        outcome = planner.search(problem, checkpoint=store, callback=on_row)
        plan = np.asarray(outcome.best_plan, dtype=float)
        searched = engine.run(plan)[0].trajectories
    extra = [sets.test] if config.references > 0 else []
    trajectories = [searched]
    for objects in extra:
        with engines(objects.factors) as engine:
            trajectories.append(engine.run(plan)[0].trajectories)
    references = np.concatenate(trajectories)
    labels = np.concatenate([sets.fit.labels, sets.eval.labels] + [o.labels for o in extra])
    factors = np.concatenate([sets.fit.values(), sets.eval.values()]
                             + [o.values() for o in extra])
    classifier = NodeClassifier(references, labels, scorer=scorer,
                                values=factors[:, FACTOR_NAMES.index(config.factor)],
                                split_value=split(interval))
    write_npy_atomic(folder / "plan.npy", plan)
    write_npy_atomic(folder / "references.npy", references)
    write_npy_atomic(folder / "reference_factors.npy", factors)
    write_npy_atomic(folder / "reference_labels.npy", labels)
    write_json_atomic(folder / "node.json", {
        "node": node, "factor": config.factor, "interval": list(interval),
        "split": split(interval), "halves": [g.cells[0].ranges[config.factor]
                                             for g in scenario.groups],
        "medoid_indices": classifier.medoid_indices.tolist(),
        "cluster_to_group": classifier.cluster_to_group.tolist(),
        "reference_accuracy": classifier.reference_accuracy,
        "threshold": classifier.threshold,
        "degenerate": classifier.degenerate, "reference_failures": classifier.n_failed,
        "best_reward": outcome.best_reward, "best_f1": outcome.best_info.get("f1", math.nan),
        "best_silhouette": outcome.best_info.get("silhouette", math.nan),
        "best_iteration": outcome.best_iteration,
        "episodes": node_episodes(config), "factor_columns": list(FACTOR_NAMES),
        "search_seconds": sum(r.seconds for r in store.rows),
        "seconds_this_session": time.perf_counter() - start,
    })
    assert all((folder / name).is_file() for name in NODE_FILES)
    write_manifest(folder)


def _make_folder(out: Path) -> Path:
    """Create ``out`` (PermissionError naming it if that fails); its resolved path."""
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise PermissionError(f"output folder {out} is not writable: {error}") from None
    return out.resolve()


def _prepare_folder(out: Path, config: TreeConfig) -> None:
    """Write ``out``'s config.yaml and versions.json; refuse a folder holding another
    tree (ValueError naming what differs, the scene included; a failed write is a
    WriteError naming the file)."""
    if (out / "config.yaml").exists():
        differences = _differences(out, config)
        if differences:
            raise ValueError(
                f"{out} holds a tree with a different config ({'; '.join(differences)}); "
                "rerun with the same options to resume it, or choose another --out")
    elif (out / "nodes").exists():
        raise ValueError(f"{out} has a nodes/ folder but no config.yaml: not a tree folder "
                         "of this program; choose another --out")
    write_text_atomic(out / "config.yaml", config.to_yaml())
    if not (out / "versions.json").exists():
        from cc_drake.experiment.results import software_versions

        write_json_atomic(out / "versions.json", software_versions())


def _differences(out: Path, config: TreeConfig) -> list[str]:
    """What differs between the tree config in ``out`` and ``config``. A folder whose
    config.yaml does not record its scene (written before trees recorded theirs) was
    built in a scene unknown now: that is a difference too."""
    old, new = read_tree_config(out).to_dict(), config.to_dict()
    if scene_recorded(out):
        return config_differences(old, new)
    del old["scene"], new["scene"]
    return [*config_differences(old, new),
            "scene: not recorded (folder: built before trees recorded their scene) vs "
            "recorded (now); to resume it, add the scene it was built in to its config.yaml"]


def _write_build_summary(out: Path, tree: PlanTree) -> None:
    nodes = [tree.nodes[n].info for n in node_ids(tree.depth)]
    write_json_atomic(out / "build.json", {
        "factor": tree.factor, "depth": tree.depth, "nodes": len(nodes),
        "episodes": int(sum(info["episodes"] for info in nodes)),
        "episodes_per_node": nodes[0]["episodes"],
        "search_seconds": float(sum(info["search_seconds"] for info in nodes)),
        "node_scores": {info["node"]: {"f1": info["best_f1"],
                                       "silhouette": info["best_silhouette"],
                                       "reference_accuracy": info["reference_accuracy"],
                                       "degenerate": info["degenerate"]} for info in nodes},
    })

