"""Plots of a results folder (matplotlib, PNG and SVG).

:func:`write_result_plots` reads every ``cells/<cell>/seed_<k>/`` of a results
folder (see :mod:`cc_drake.viz.results`) and writes, per cell, into
``DIR/plots/<cell>/``:

- ``xy_paths.{png,svg}``: the cube's xy path on the table for every test
  object, one panel per seed, coloured by true group (group 0 blue, group 1
  orange); a dot marks where each path ends.
- ``displacement.{png,svg}``: the cube's distance (mm) from where it was at the
  first frame (t = 4 ms) over time, one panel per seed, one line per test
  object, coloured by group.
- ``search_curve.{png,svg}``: the planner's best and mean reward per
  iteration and the best so far, one colour per seed.
- ``dag.{dot,svg,png}``: the scenario's causal DAG (the ``.dot`` always; the
  pictures when Graphviz is installed, else a warning).

:func:`write_planner_curves` (used by ``cc-drake report``) draws several folders
of one research question, CEM and PPO, on the same axes: per cell both ran, one PNG
with each planner's best so far and per-iteration reward against the episodes
simulated (:func:`episodes_per_iteration`), so equal x is equal simulation budget.

A seed without the files a plot needs is left out of that plot; a plot no seed
can feed is not written. Failed test episodes (NaN trajectories) are left out
and counted in the panel title. Matplotlib is used through ``Figure`` objects
with the Agg canvas: no pyplot state, no display needed.
"""

from __future__ import annotations

import dataclasses
import os
import warnings
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from cc_drake.episode import FRAME_PERIOD
from cc_drake.viz import GROUP_COLOURS
from cc_drake.viz.results import (
    SeedRun,
    find_runs,
    group_descriptions,
    runs_by_cell,
    score_summary,
)

FORMATS: tuple[str, ...] = ("png", "svg")


def save_figure(figure: Figure, stem: Path) -> list[Path]:
    """Writes ``stem.png`` (150 dpi) and ``stem.svg``; returns both paths."""
    stem.parent.mkdir(parents=True, exist_ok=True)
    paths = []
    for format_name in FORMATS:
        path = stem.with_suffix(f".{format_name}")
        metadata = {"Date": None} if format_name == "svg" else {}
        figure.savefig(path, dpi=150, bbox_inches="tight", metadata=metadata)
        paths.append(path)
    return paths


def _Panels(count: int, *, width: float = 4.2, height: float = 3.8):
    columns = min(count, 3)
    rows = -(-count // columns)
    figure = Figure(figsize=(width * columns, height * rows), layout="constrained")
    axes = figure.subplots(rows, columns, squeeze=False).ravel()
    for extra in axes[count:]:
        extra.set_visible(False)
    return figure, axes[:count]


def _GroupLegend(figure: Figure, scenario) -> None:
    descriptions = group_descriptions(scenario) if scenario is not None else ("", "")
    handles = [
        Line2D(
            [],
            [],
            color=GROUP_COLOURS[label],
            lw=2,
            label=f"group {label}" + (f": {descriptions[label]}" if descriptions[label] else ""),
        )
        for label in (0, 1)
    ]
    figure.legend(handles=handles, loc="outside lower center", ncols=2, frameon=False)


def _TestData(runs: list[SeedRun]):
    """``[(run, trajectories (N, 198, 3), labels (N,)), ...]`` for runs that have them."""
    data = []
    for run in runs:
        if run.files.test_trajectories.is_file() and run.files.test_labels.is_file():
            data.append((run, run.test_trajectories(), run.test_labels()))
    return data


def _PanelTitle(run: SeedRun, trajectories: np.ndarray) -> str:
    failed = int(np.sum(~np.all(np.isfinite(trajectories), axis=(1, 2))))
    scores = score_summary(run.test_scores()) if run.files.test_scores.is_file() else ""
    parts = [f"seed {run.seed}"] + ([scores] if scores else [])
    parts += [f"{failed} failed"] if failed else []
    return ", ".join(parts)


def plot_xy_paths(runs: list[SeedRun], stem: Path, *, scenario=None) -> list[Path]:
    """The test objects' cube xy paths (mm), one panel per seed; see the module docstring."""
    data = _TestData(runs)
    if not data:
        return []
    figure, axes = _Panels(len(data))
    for ax, (run, trajectories, labels) in zip(axes, data, strict=True):
        for path, label in zip(trajectories * 1e3, labels, strict=True):
            if not np.all(np.isfinite(path)):
                continue
            colour = GROUP_COLOURS[int(label)]
            ax.plot(path[:, 0], path[:, 1], color=colour, lw=1.2, alpha=0.8)
            ax.plot(path[-1, 0], path[-1, 1], "o", color=colour, ms=3)
        ax.plot(0.0, 0.0, "k+", ms=8)
        ax.set_aspect("equal", adjustable="datalim")
        ax.set(title=_PanelTitle(run, trajectories), xlabel="x (mm)", ylabel="y (mm)")
        ax.grid(alpha=0.3)
    figure.suptitle(f"Cube paths on the table, test objects: {runs[0].cell} (+: start)")
    _GroupLegend(figure, scenario)
    return save_figure(figure, stem)


def plot_displacement(runs: list[SeedRun], stem: Path, *, scenario=None) -> list[Path]:
    """Each test cube's distance from its first-frame position over time, per seed."""
    data = _TestData(runs)
    if not data:
        return []
    figure, axes = _Panels(len(data), height=3.2)
    for ax, (run, trajectories, labels) in zip(axes, data, strict=True):
        time = (np.arange(trajectories.shape[1]) + 1) * FRAME_PERIOD
        distance = np.linalg.norm(trajectories - trajectories[:, :1], axis=2) * 1e3
        for label in (0, 1):
            group = distance[labels == label]
            for line in group:
                ax.plot(time, line, color=GROUP_COLOURS[label], lw=1.0, alpha=0.6)
            finite = group[np.all(np.isfinite(group), axis=1)]
            if len(finite):
                ax.plot(time, np.median(finite, axis=0), color=GROUP_COLOURS[label], lw=2.5)
        ax.set(title=_PanelTitle(run, trajectories), xlabel="time (s)", ylabel="displacement (mm)")
        ax.grid(alpha=0.3)
    figure.suptitle(f"Cube displacement from t = 4 ms: {runs[0].cell} (thick: group median)")
    _GroupLegend(figure, scenario)
    return save_figure(figure, stem)


def plot_search_curve(runs: list[SeedRun], stem: Path) -> list[Path]:
    """Best and mean reward per iteration and the best so far, one colour per seed."""
    curves = [(run, run.iterations()) for run in runs if run.files.iterations.is_file()]
    curves = [(run, columns) for run, columns in curves if "iteration" in columns]
    if not curves:
        return []
    figure = Figure(figsize=(7.5, 4.2), layout="constrained")
    ax = figure.subplots()
    colours = [f"C{index % 10}" for index in range(len(curves))]
    for colour, (run, columns) in zip(colours, curves, strict=True):
        iteration = np.asarray(columns["iteration"], dtype=float)
        for name, style in (
            ("best_reward", dict(ls="none", marker=".", ms=4, alpha=0.6)),
            ("mean_reward", dict(ls=":", lw=1.0)),
            ("best_so_far", dict(ls="-", lw=2.0)),
        ):
            values = columns.get(name)
            if isinstance(values, np.ndarray):
                ax.plot(iteration, values, color=colour, **style)
        ax.plot([], [], color=colour, lw=2, label=f"seed {run.seed}")
    for name, style in (
        ("best of the iteration", dict(ls="none", marker=".")),
        ("mean of the iteration", dict(ls=":")),
        ("best so far", dict(ls="-")),
    ):
        ax.plot([], [], color="0.3", label=name, **style)
    ax.set(xlabel="iteration", ylabel="reward R = C + k·S", title=f"Search: {runs[0].cell}")
    ax.grid(alpha=0.3)
    ax.legend(loc="lower right", fontsize=8, ncols=2)
    return save_figure(figure, stem)


def write_scenario_dag(scenario, out_dir: Path) -> list[Path]:
    """``dag.dot`` always, ``dag.svg`` and ``dag.png`` when Graphviz is installed."""
    from cc_drake.scenarios.dag import GraphvizNotFoundError, scenario_dag, write_dag

    graph = scenario_dag(scenario)
    paths = write_dag(graph, out_dir / "dag.dot")
    for format_name in ("svg", "png"):
        try:
            paths += write_dag(graph, out_dir / f"dag.{format_name}")[1:]
        except GraphvizNotFoundError as error:
            warnings.warn(f"causal DAG not rendered: {error}", stacklevel=2)
            break
    return paths


def write_result_plots(result_dir: str | os.PathLike) -> list[Path]:
    """Writes every plot of a results folder into ``DIR/plots/<cell>/``.

    Args:
        result_dir: a folder written by the experiment runner
            (``DIR/cells/<cell>/seed_<k>/...``).
    Returns:
        The files written (sorted by cell; PNG and SVG of each plot, and the DAG).
    Raises:
        FileNotFoundError: ``result_dir`` holds no ``cells/<cell>/seed_<k>`` folder.
    """
    result_dir = Path(result_dir)
    written: list[Path] = []
    for cell, runs in runs_by_cell(find_runs(result_dir)).items():
        out_dir = result_dir / "plots" / cell
        with_scenario = [run for run in runs if run.files.scenario.is_file()]
        scenario = with_scenario[0].scenario() if with_scenario else None
        written += plot_xy_paths(runs, out_dir / "xy_paths", scenario=scenario)
        written += plot_displacement(runs, out_dir / "displacement", scenario=scenario)
        written += plot_search_curve(runs, out_dir / "search_curve")
        if scenario is not None:
            written += write_scenario_dag(scenario, out_dir)
    return written


PLANNER_COLOURS: tuple[str, ...] = ("#009E73", "#D55E00", "#CC79A7", "#56B4E9", "#000000")
"""Colour of the 1st, 2nd, ... folder in a combined search-curve figure (Okabe-Ito, apart
from the group colours; CEM folders come first in ``cc-drake report``)."""


def _PlansPerIteration(config: Mapping[str, Any]) -> tuple[str, Any]:
    """(its key, the plans or batch episodes one iteration evaluates, unchecked)."""
    planner = config.get("planner")
    if planner in ("cem", "random"):  # random search: CEM's budget (--planner random)
        section = "cem" if "cem" in config else "search"
        return f"{section}.n_plans", (config.get(section) or {}).get("n_plans")
    if planner in ("ppo", "ppo-frozen"):  # PPO, with or without updates
        return "ppo.episodes_per_update", (config.get("ppo") or {}).get("episodes_per_update")
    raise ValueError(f"config: planner {planner!r} is none of cem, ppo, random, ppo-frozen")


def episodes_per_iteration(config: Mapping[str, Any]) -> int:
    """Episodes (one cube simulated under one 6-knot plan) one runner iteration costs.

    Every plan a planner evaluates runs on all fit and eval objects at once (CEM:
    ``PlanObjective`` on the engine of fit + eval objects; PPO: one batch episode of
    ``CausalCuriosityEnv`` on the same engine), so a CEM iteration costs ``cem.n_plans``
    x objects and a PPO iteration (one update) ``ppo.episodes_per_update`` x objects.
    Not counted, the same for every planner or outside its budget: the test episodes
    after the search and PPO's one deterministic-policy batch episode after its last
    update (docs/ppo.md, "Cost").

    config: a results folder's ``config.yaml`` as a mapping (planner, cem / ppo, objects;
    an older folder's ``search`` stands for ``cem``). Raises ValueError naming the
    missing or invalid key.

    >>> episodes_per_iteration({"planner": "cem", "cem": {"n_plans": 5},
    ...                         "objects": {"fit": [10, 10], "eval": [10, 10]}})
    200
    """
    key, per_iteration = _PlansPerIteration(config)
    objects = config.get("objects") or {}
    counts = [n for name in ("fit", "eval") for n in (objects.get(name) or [None])]
    if not (isinstance(per_iteration, int) and per_iteration >= 1):
        raise ValueError(f"config: {key} = {per_iteration!r} is not an integer >= 1")
    if not all(isinstance(n, int) and n >= 1 for n in counts) or len(counts) != 4:
        raise ValueError(f"config: objects.fit / objects.eval = {objects!r} are not two "
                         "integers >= 1 each")
    return per_iteration * sum(counts)


def episodes_so_far(config: Mapping[str, Any], iteration: np.ndarray) -> np.ndarray:
    """(I,) episodes simulated when each 0-based runner iteration ended (int64).

    >>> config = {"planner": "ppo", "ppo": {"episodes_per_update": 3},
    ...           "objects": {"fit": [2, 2], "eval": [2, 2]}}
    >>> episodes_so_far(config, np.array([0, 1]))
    array([24, 48])
    """
    iteration = np.asarray(iteration)
    if iteration.size and not np.array_equal(iteration, np.round(iteration)):
        raise ValueError(f"iterations {iteration!r} are not whole numbers")
    return (iteration.astype(np.int64) + 1) * episodes_per_iteration(config)


@dataclasses.dataclass(frozen=True)
class SearchCurve:
    """One planner's search on one cell and seed, on the episode axis.

    label: the folder's name in the legend ("CEM", or "CEM (folder)" when a planner
    comes in two folders). planner: "cem" or "ppo". per_iteration: what ``reward`` is,
    for the legend. episodes, reward, best_so_far: (I,) episodes simulated at the end
    of each iteration (:func:`episodes_so_far`), the iteration's ``best_reward`` and
    ``best_so_far`` of ``iterations.csv`` (R = F1 + k·S on the eval objects, q_M fitted
    on the fit objects). finished: the seed has its ``test_scores.json``. colour: its
    lines' colour, the same for a folder in every panel.
    """

    label: str
    planner: str
    per_iteration: str
    episodes: np.ndarray
    reward: np.ndarray
    best_so_far: np.ndarray
    finished: bool
    colour: str = PLANNER_COLOURS[0]


def search_curve(run: SeedRun, config: Mapping[str, Any], *, label: str,
                 colour: str = PLANNER_COLOURS[0]) -> SearchCurve | None:
    """The curve of one seed's ``iterations.csv`` (None without one or without rows).

    config: the run's folder's ``config.yaml`` mapping (planner, budget, objects).
    """
    if not run.files.iterations.is_file():
        return None
    columns = run.iterations()
    if not isinstance(columns.get("iteration"), np.ndarray) or not len(columns["iteration"]):
        return None
    planner, plans = str(config["planner"]), _PlansPerIteration(config)[1]
    per_iteration = (
        f"best of the iteration's {plans} plans" if planner in ("cem", "random") else
        f"best of the update's {plans} batch episodes (actions sampled from the policy "
        "in training)")
    return SearchCurve(
        label=label, planner=planner, per_iteration=per_iteration,
        episodes=episodes_so_far(config, columns["iteration"]),
        reward=np.asarray(columns["best_reward"], dtype=float),
        best_so_far=np.asarray(columns["best_so_far"], dtype=float),
        finished=run.files.test_scores.is_file(), colour=colour,
    )


def draw_search_curves(ax, curves: Sequence[SearchCurve], *, title: str = "") -> None:
    """One cell and seed: every planner's curve on the same axes ``ax``.

    x: episodes simulated so far (equal x = equal simulation budget); y: R. A bold
    step line per planner for its best so far, light markers for its per-iteration
    reward (``SearchCurve.per_iteration``). The title names a folder whose seed is still
    running (no ``test_scores.json`` yet).
    """
    for curve in curves:
        ax.plot(curve.episodes, curve.best_so_far, color=curve.colour, lw=2.0,
                drawstyle="steps-post", label=f"{curve.label}: best so far")
        ax.plot(curve.episodes, curve.reward, color=curve.colour, ls="none", marker="o",
                ms=3.5, alpha=0.45, label=f"{curve.label}: {curve.per_iteration}")
    running = [curve.label for curve in curves if not curve.finished]
    title = ", ".join([title] * bool(title) + [f"{label} still running" for label in running])
    ax.set(xlabel="simulated episodes (cube × plan, fit + eval objects)",
           ylabel="reward R = F1 + k·S (eval objects)", title=title)
    ax.set_xlim(left=0)
    ax.grid(alpha=0.3)


def _MedianPanel(ax, by_seed: Mapping[int, Sequence[SearchCurve]]) -> None:
    """Each seed's best so far thin, the median over seeds bold, per folder label.

    The median runs over the iterations every seed has (an unfinished seed shortens it).
    """
    by_label: dict[str, list[SearchCurve]] = {}
    for curves in by_seed.values():
        for curve in curves:
            by_label.setdefault(curve.label, []).append(curve)
    for label, curves in by_label.items():
        for curve in curves:
            ax.plot(curve.episodes, curve.best_so_far, color=curve.colour, lw=0.8,
                    alpha=0.5, drawstyle="steps-post")
        length = min(len(curve.episodes) for curve in curves)
        median = np.median([curve.best_so_far[:length] for curve in curves], axis=0)
        ax.plot(curves[0].episodes[:length], median, color=curves[0].colour, lw=2.5,
                drawstyle="steps-post", label=f"{label}: median over {len(curves)} seeds")
    ax.set(xlabel="simulated episodes (cube × plan, fit + eval objects)",
           ylabel="best so far R", title="all seeds: best so far (thin: each seed)")
    ax.set_xlim(left=0)
    ax.grid(alpha=0.3)
    ax.legend(loc="lower right", fontsize=7)


def plot_cell_curves(cell: str, by_seed: Mapping[int, Sequence[SearchCurve]],
                     path: Path) -> Path:
    """One cell's figure (PNG, 120 dpi): the planners' searches at equal simulation budget.

    With two seeds or more the first panel shows every seed's best so far (thin) and
    the median over seeds (bold), per planner folder; then one panel per seed
    (:func:`draw_search_curves`). by_seed: seed -> its curves, one per folder.
    """
    seeds = sorted(by_seed)
    summary = len(seeds) > 1
    figure, axes = _Panels(len(seeds) + summary, height=3.6)
    if summary:
        _MedianPanel(axes[0], {seed: by_seed[seed] for seed in seeds})
    seed_axes = axes[1:] if summary else axes
    for ax, seed in zip(seed_axes, seeds, strict=True):
        draw_search_curves(ax, by_seed[seed], title=f"seed {seed}")
    legend: dict[str, Any] = {}
    for ax in seed_axes:
        for handle, label in zip(*ax.get_legend_handles_labels(), strict=True):
            legend.setdefault(label, handle)
    figure.legend(list(legend.values()), list(legend), loc="outside lower center",
                  ncols=1 + summary, fontsize=8, frameon=False)
    figure.suptitle(f"Search curves at equal simulation budget: {cell}")
    path.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(path, dpi=120, bbox_inches="tight")
    return path


def paired_search_curves(
    folders: Sequence[tuple[str, str | os.PathLike, Mapping[str, Any]]],
) -> dict[str, dict[int, list[SearchCurve]]]:
    """cell -> seed -> one curve per folder, for the seeds a CEM and a PPO folder both ran.

    folders: ``(label, results folder, its config.yaml mapping)`` each. Cells pair by
    their folder under ``cells/`` and seeds by ``seed_<k>``; a seed counts once its
    ``iterations.csv`` has a row. A cell with no such seed is left out. Raises
    ValueError naming the folder whose config does not give its budget.
    """
    found: dict[str, dict[int, list[SearchCurve]]] = {}
    for index, (label, folder, config) in enumerate(folders):
        colour = PLANNER_COLOURS[index % len(PLANNER_COLOURS)]
        try:
            runs = find_runs(folder)
        except FileNotFoundError:  # no cells/<cell>/seed_<k> yet: nothing to pair
            runs = []
        for run in runs:
            try:
                curve = search_curve(run, config, label=label, colour=colour)
            except ValueError as error:
                raise ValueError(f"{folder}: {error}") from None
            if curve is not None:
                found.setdefault(run.cell, {}).setdefault(run.seed, []).append(curve)
    paired: dict[str, dict[int, list[SearchCurve]]] = {}
    for cell, by_seed in found.items():
        seeds = {seed: curves for seed, curves in by_seed.items()
                 if {"cem", "ppo"} <= {curve.planner for curve in curves}}
        if seeds:
            paired[cell] = seeds
    return paired


def write_planner_curves(
    folders: Sequence[tuple[str, str | os.PathLike, Mapping[str, Any]]], out_dir: Path,
) -> dict[str, Path]:
    """``out_dir/<cell>.png`` per cell a CEM and a PPO folder both ran (see
    :func:`paired_search_curves`, :func:`plot_cell_curves`); returns cell -> file."""
    return {cell: plot_cell_curves(cell, by_seed, Path(out_dir) / f"{cell}.png")
            for cell, by_seed in sorted(paired_search_curves(folders).items())}
