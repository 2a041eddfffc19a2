"""Evaluate a plan tree on held-out cubes, beside sbi's NPE at equal budget.

Held-out cubes: the test set of a scenario whose groups are the two halves of the root
interval (so half the cubes in each), the nuisance factors drawn from their ranges when
asked; seeded by ``derived_seeds(seed, "estimate/<factor>/heldout")``, so every tree of
a factor is tested on the same cubes. Every node's plan is run on every cube (one
engine call; 2**d - 1 episodes a cube), so the estimates of every depth 1..d and of both
assignment rules come from the same episodes; an estimate itself uses d of them.

Per depth k: coverage (the value inside the returned interval), the midpoint's absolute
error, the interval's width. The sbi rows: the posterior mean's error, the 90 %
credible interval's coverage and width (:mod:`cc_drake.estimation.baseline`).

Files in ``DIR/evaluation`` (``DIR/evaluation_nuisance`` with nuisance): heldout.npz
(cubes and trajectories: reused by a rerun with the same cubes and plans),
sbi_train/chunk_*.npz (the baseline's training episodes, reused likewise),
results.json, per_cube.csv, table.md and the plots.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from cc_drake.estimation.config import default_nuisance
from cc_drake.estimation.node import ASSIGNMENTS, RULES, node_ids
from cc_drake.estimation.tree import PlanTree, rollout_engines
from cc_drake.experiment.config import derived_seeds
from cc_drake.factors import FACTOR_NAMES, Factors
from cc_drake.files import read_json, write_json_atomic, write_text_atomic

__all__ = ["BASELINES", "EvaluationReport", "evaluate_tree", "heldout_cubes", "random_plan"]

BASELINES = ("sbi", "none")
CHUNK = 50
"""Training cubes per engine when simulating the baseline's training set."""


@dataclass(frozen=True)
class EvaluationReport:
    """A finished evaluation: its folder, the table rows and table.md's text."""

    out: Path
    rows: list[dict[str, Any]]
    table: str


def heldout_cubes(tree: PlanTree, count: int, nuisance: dict, seed: int):
    """``count`` held-out cubes (LabelledObjects): half in each half of the root."""
    from cc_drake.estimation.build import node_scenario
    from cc_drake.scenarios import sample_object_sets

    config = dataclasses.replace(tree.config, nuisance=nuisance)
    scenario = node_scenario(config, "heldout", tree.config.interval)
    counts = (count // 2, count - count // 2)
    if min(counts) < 1:
        raise ValueError(f"cubes {count!r} is invalid: must be an integer >= 2")
    objects_seed = derived_seeds(seed, f"estimate/{tree.factor}/heldout")[0]
    return sample_object_sets(scenario, seed=objects_seed, test=counts).test


def random_plan(seed: int) -> np.ndarray:
    """The baseline's random fixed plan (6, 9), uniform in [-1, 1], seeded."""
    return np.random.default_rng(derived_seeds(seed, "estimate/random_plan")[1]).uniform(
        -1.0, 1.0, (6, 9))


def evaluate_tree(*, directory, cubes: int = 50, nuisance: bool = False,
                  baseline: str = "sbi", seed: int = 0, engines=None,
                  quiet: bool = False) -> EvaluationReport:
    """Evaluate the tree in ``directory`` (see the module doc); everything is checked
    (the tree's files, the options, sbi's presence) before anything is simulated."""
    if baseline not in BASELINES:
        raise ValueError(f"baseline {baseline!r} is unknown; choose one of {', '.join(BASELINES)}")
    if isinstance(cubes, bool) or not isinstance(cubes, int) or cubes < 2:
        raise ValueError(f"cubes {cubes!r} is invalid: must be an integer >= 2")
    tree = PlanTree.load(directory)
    if baseline == "sbi":
        from cc_drake.estimation.baseline import require_sbi

        require_sbi()
    if engines is None:
        engines = rollout_engines(config=tree.config.scene)
    ranges = (dict(tree.config.nuisance) or default_nuisance(tree.factor)) if nuisance else {}
    out = Path(directory) / ("evaluation_nuisance" if nuisance else "evaluation")
    out.mkdir(parents=True, exist_ok=True)
    objects = heldout_cubes(tree, cubes, ranges, seed)
    plans = tree.plans()
    if baseline == "sbi":
        plans = np.concatenate([plans, random_plan(seed)[None]])
    trajectories, failures = _heldout_episodes(out, objects, plans, engines, quiet)
    values = objects.values()[:, FACTOR_NAMES.index(tree.factor)]
    decisions = _decisions(tree, trajectories, failures)
    per_cube, rows = _tree_rows(tree, values, decisions)
    nodes = _node_accuracy(tree, values, trajectories, decisions)
    build = read_json(Path(directory) / "build.json", what="build summary")
    if baseline == "sbi":
        rows += _sbi_rows(tree, out, values, trajectories[[0, -1]], ranges, build["episodes"],
                          seed, engines, quiet, per_cube)
    for row in rows:
        row.setdefault("train_episodes", build["episodes"])
    table = _table(tree, rows, cubes=cubes, ranges=ranges, build=build, nodes=nodes)
    write_json_atomic(out / "results.json", {
        "factor": tree.factor, "depth": tree.depth, "cubes": cubes, "nuisance": ranges,
        "baseline": baseline, "seed": seed, "build": build, "rows": rows, "nodes": nodes,
        "per_cube": per_cube})
    write_text_atomic(out / "table.md", table)
    _write_per_cube_csv(out, per_cube)
    from cc_drake.estimation.plots import write_evaluation_plots

    write_evaluation_plots(out, tree, per_cube, rows)
    return EvaluationReport(out=out, rows=rows, table=table)


def _digest(*arrays) -> str:
    h = hashlib.sha256()
    for a in arrays:
        h.update(np.ascontiguousarray(a, dtype=np.float64).tobytes())
    return h.hexdigest()[:16]


def _simulate(path: Path, factor_sets, plans, engines, bar) -> tuple[np.ndarray, list]:
    """Every plan on every cube, cached in ``path`` (an .npz) by a digest of both."""
    values = np.array([[getattr(f, n) for n in FACTOR_NAMES] for f in factor_sets])
    digest = _digest(values, plans)
    if path.is_file():
        with np.load(path, allow_pickle=False) as saved:
            if str(saved["digest"]) == digest:
                bar.update(len(plans) * len(factor_sets))
                return saved["trajectories"], json.loads(str(saved["failures"]))
    with engines(list(factor_sets)) as engine:
        results = engine.run(plans)
    trajectories = np.stack([r.trajectories for r in results])
    failures = [list(r.failures) for r in results]
    temporary = path.with_name(f".{path.stem}.tmp.npz")
    np.savez(temporary, digest=digest, trajectories=trajectories,
             failures=json.dumps(failures))
    temporary.replace(path)
    bar.update(len(plans) * len(factor_sets))
    return trajectories, failures


def _bar(total: int, desc: str, quiet: bool):
    from tqdm import tqdm

    return tqdm(total=total, disable=quiet, desc=desc, unit="ep", file=sys.stderr,
                dynamic_ncols=True)


def _heldout_episodes(out, objects, plans, engines, quiet):
    with _bar(len(plans) * len(objects), "held-out cubes", quiet) as bar:
        return _simulate(out / "heldout.npz", objects.factors, plans, engines, bar)


def _decisions(tree, trajectories, failures) -> dict[str, dict[str, list]]:
    """rule -> node -> the node's :class:`Decision` on every cube (its plan's episodes).

    Each rule of :data:`RULES` decides once; "auto" reuses, per node, the decisions of
    the rule that node chose.
    """
    ids = node_ids(tree.depth)
    decisions = {rule: {node: tree.nodes[node].classifier.decide(
        node, trajectories[i], failures[i], assignment=rule) for i, node in enumerate(ids)}
        for rule in RULES}
    decisions["auto"] = {node: decisions[tree.nodes[node].classifier.auto_rule][node]
                         for node in ids}
    return decisions


def _tree_rows(tree, values, decisions):
    """Per-cube estimates of every depth and rule; one table row per rule and depth."""
    per_cube: dict[str, Any] = {"value": values.tolist()}
    rows = []
    for rule in ASSIGNMENTS:
        for depth in range(1, tree.depth + 1):
            estimates = [tree.descend(lambda node, c=c, table=decisions[rule]: table[node][c],
                                      depth=depth) for c in range(len(values))]
            low = np.array([e.interval[0] for e in estimates])
            high = np.array([e.interval[1] for e in estimates])
            key = f"tree_{rule}_d{depth}"
            per_cube[key] = {"low": low.tolist(), "high": high.tolist(),
                             "path": ["".join(map(str, e.halves)) for e in estimates],
                             "margins": [[d.margin for d in e.decisions] for e in estimates]}
            rows.append(_row(f"tree ({rule})", depth, values, 0.5 * (low + high), low, high,
                             episodes_per_estimate=depth))
    return per_cube, rows


def _node_accuracy(tree, values, trajectories, decisions) -> list[dict[str, Any]]:
    """Per node: how often it sends a held-out cube of its interval to the right half
    (each rule), and the cubes' median xy displacement under its plan (mm)."""
    out = []
    for index, node in enumerate(node_ids(tree.depth)):
        low, high = tree.nodes[node].interval
        inside = np.flatnonzero((values >= low) & (values <= high))
        truth = (values[inside] > 0.5 * (low + high)).astype(int)
        row = {"node": node, "interval": [low, high], "cubes": int(inside.size)}
        for rule in ASSIGNMENTS:
            halves = np.array([decisions[rule][node][c].half for c in inside])
            row[rule] = float(np.mean(halves == truth)) if inside.size else float("nan")
        row["auto_rule"] = tree.nodes[node].classifier.auto_rule
        moved = trajectories[index][inside][:, -1, :2] - trajectories[index][inside][:, 0, :2]
        row["median_displacement_mm"] = (float(np.nanmedian(np.linalg.norm(moved, axis=1)))
                                         * 1000.0 if inside.size else float("nan"))
        out.append(row)
    return out


def _row(method, depth, values, point, low, high, *, episodes_per_estimate) -> dict[str, Any]:
    covered = (low <= values) & (values <= high)
    error = np.abs(point - values)
    return {"method": method, "depth": depth, "coverage": float(np.mean(covered)),
            "mean_error": float(np.nanmean(error)), "median_error": float(np.nanmedian(error)),
            "mean_width": float(np.nanmean(high - low)),
            "no_estimate": int(np.count_nonzero(np.isnan(point))),
            "episodes_per_estimate": episodes_per_estimate}


def _sbi_rows(tree, out, values, heldout, ranges, n_train, seed, engines, quiet, per_cube):
    """Train NPE on n_train episodes of the root plan and of the random plan."""
    from cc_drake.estimation.baseline import summaries, train_and_infer

    rng = np.random.default_rng(derived_seeds(seed, f"estimate/{tree.factor}/sbi_train")[0])
    low, high = tree.config.interval
    theta = low + rng.random(n_train) * (high - low)
    others = {name: r[0] + rng.random(n_train) * (r[1] - r[0]) for name, r in ranges.items()}
    factor_sets = [Factors(**{tree.factor: float(theta[i]),
                              **{n: float(v[i]) for n, v in others.items()}})
                   for i in range(n_train)]
    plans = np.stack([tree.nodes["r"].plan, random_plan(seed)])
    (out / "sbi_train").mkdir(exist_ok=True)
    parts = []
    start = time.perf_counter()
    with _bar(2 * n_train, "sbi training episodes", quiet) as bar:
        for k in range(0, n_train, CHUNK):
            parts.append(_simulate(out / "sbi_train" / f"chunk_{k // CHUNK:03d}.npz",
                                   factor_sets[k : k + CHUNK], plans, engines, bar)[0])
    train = np.concatenate(parts, axis=1)  # (2 plans, n_train, 198, 3)
    sim_seconds = time.perf_counter() - start
    resolution = tree.config.scorer.resolution
    rows = []
    for index, name in enumerate(("root plan", "random plan")):
        start = time.perf_counter()
        result = train_and_infer(theta, summaries(train[index], resolution=resolution),
                                 summaries(heldout[index], resolution=resolution),
                                 interval=tree.config.interval, seed=seed, quiet=quiet)
        row = _row(f"sbi NPE ({name})", None, values, result.mean, result.low, result.high,
                   episodes_per_estimate=1)
        row.update(train_episodes=n_train, trained_on=result.n_train, epochs=result.epochs,
                   uninformative=result.uninformative,
                   train_seconds=time.perf_counter() - start, sim_seconds=sim_seconds)
        rows.append(row)
        per_cube[f"sbi_{index}"] = {"name": name, "mean": result.mean.tolist(),
                                    "low": result.low.tolist(), "high": result.high.tolist()}
    return rows


def _table(tree, rows, *, cubes, ranges, build, nodes) -> str:
    nuisance = ", ".join(f"{n} in [{r[0]:g}, {r[1]:g}]" for n, r in ranges.items()) or "none"
    lines = [
        f"Estimating {tree.factor} over [{tree.config.interval[0]:g}, "
        f"{tree.config.interval[1]:g}] on {cubes} held-out cubes (nuisance: {nuisance}).",
        f"Tree: depth {tree.depth}, {build['episodes']} simulated episodes to build; sbi: "
        "trained on as many episodes of one plan.", "",
        "| method | depth | coverage | mean error | median error | mean width | "
        "episodes per estimate |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        depth = "-" if r["depth"] is None else r["depth"]
        if r.get("uninformative"):
            depth += " (no summary varied: the prior)"
        lines.append(f"| {r['method']} | {depth} | {r['coverage']:.2f} | {r['mean_error']:.4g} "
                     f"| {r['median_error']:.4g} | {r['mean_width']:.4g} | "
                     f"{r['episodes_per_estimate']} |")
    lines += ["", "Per node: share of the held-out cubes of its interval sent to the right "
              "half, by rule; median xy displacement under its plan.", "",
              "| node | interval | cubes | " + " | ".join(ASSIGNMENTS) + " | displacement (mm) |",
              "|---|---|---|" + "---|" * len(ASSIGNMENTS) + "---|"]
    for n in nodes:
        lines.append(f"| {n['node']} | [{n['interval'][0]:.4g}, {n['interval'][1]:.4g}] | "
                     f"{n['cubes']} | " + " | ".join(_accuracy_cell(n, r) for r in ASSIGNMENTS)
                     + f" | {n['median_displacement_mm']:.1f} |")
    return "\n".join(lines) + "\n"


def _accuracy_cell(node: dict, rule: str) -> str:
    """A per-node table cell: the rule's accuracy ("auto" with the rule it chose)."""
    text = f"{node[rule]:.2f}"
    return f"{text} ({node['auto_rule']})" if rule == "auto" and "auto_rule" in node else text


def _write_per_cube_csv(out: Path, per_cube: dict) -> None:
    from cc_drake.files import write_csv_atomic

    keys = [k for k in per_cube if k != "value"]
    header = ["value"] + [f"{k}_{p}" for k in keys for p in ("low", "high")]
    rows = []
    for c, value in enumerate(per_cube["value"]):
        row = [repr(value)]
        for k in keys:
            entry = per_cube[k]
            row += [repr(entry["low"][c]), repr(entry["high"][c])]
        rows.append(row)
    write_csv_atomic(out / "per_cube.csv", header, rows)
