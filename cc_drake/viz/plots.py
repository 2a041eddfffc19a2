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

A seed without the files a plot needs is left out of that plot; a plot no seed
can feed is not written. Failed test episodes (NaN trajectories) are left out
and counted in the panel title. Matplotlib is used through ``Figure`` objects
with the Agg canvas: no pyplot state, no display needed.
"""

from __future__ import annotations

import os
import warnings
from pathlib import Path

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
        if run.has("test_trajectories.npy") and run.has("test_labels.npy"):
            data.append((run, run.test_trajectories(), run.test_labels()))
    return data


def _PanelTitle(run: SeedRun, trajectories: np.ndarray) -> str:
    failed = int(np.sum(~np.all(np.isfinite(trajectories), axis=(1, 2))))
    scores = score_summary(run.test_scores()) if run.has("test_scores.json") else ""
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
    curves = [(run, run.iterations()) for run in runs if run.has("iterations.csv")]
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
    from cc_drake.dag import GraphvizNotFoundError, scenario_dag, write_dag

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
        with_scenario = [run for run in runs if run.has("scenario.yaml")]
        scenario = with_scenario[0].scenario() if with_scenario else None
        written += plot_xy_paths(runs, out_dir / "xy_paths", scenario=scenario)
        written += plot_displacement(runs, out_dir / "displacement", scenario=scenario)
        written += plot_search_curve(runs, out_dir / "search_curve")
        if scenario is not None:
            written += write_scenario_dag(scenario, out_dir)
    return written
