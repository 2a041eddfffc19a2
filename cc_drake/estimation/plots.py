"""Plots of an evaluation (matplotlib Figure objects, Agg canvas; PNG and SVG).

- ``intervals``: per held-out cube, the returned interval against the true value: the
  tree at its full depth (both assignment rules) and sbi's 90 % credible intervals,
  one panel each; a covered cube is drawn in blue, a missed one in red.
- ``depth``: coverage and midpoint error against depth for the tree, sbi's values as
  horizontal lines (sbi has no depth).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from cc_drake.factors import FACTOR_UNITS
from cc_drake.viz.plots import save_figure

__all__ = ["write_evaluation_plots"]


def _panels(tree, per_cube) -> list[tuple[str, np.ndarray, np.ndarray]]:
    panels = []
    for rule in ("auto", "nearest", "threshold", "medoids"):
        entry = per_cube.get(f"tree_{rule}_d{tree.depth}")
        if entry is None:  # an evaluation made before the rule existed
            continue
        panels.append((f"tree ({rule}), depth {tree.depth}", np.array(entry["low"]),
                       np.array(entry["high"])))
    for key in ("sbi_0", "sbi_1"):
        if key in per_cube:
            entry = per_cube[key]
            panels.append((f"sbi NPE ({entry['name']}), 90 % CI", np.array(entry["low"]),
                           np.array(entry["high"])))
    return panels


def write_evaluation_plots(out: Path, tree, per_cube: dict, rows: list[dict]) -> list[Path]:
    """``out/intervals.{png,svg}`` and ``out/depth.{png,svg}``; returns the paths."""
    values = np.array(per_cube["value"])
    unit = FACTOR_UNITS[tree.factor]
    label = f"{tree.factor} ({unit})" if unit else tree.factor
    panels = _panels(tree, per_cube)
    figure = Figure(figsize=(4.0 * len(panels), 3.8), layout="constrained")
    for index, (title, low, high) in enumerate(panels):
        axes = figure.add_subplot(1, len(panels), index + 1)
        covered = (low <= values) & (values <= high)
        for c in np.argsort(values):
            colour = "tab:blue" if covered[c] else "tab:red"
            axes.plot([values[c]] * 2, [low[c], high[c]], color=colour, lw=2, alpha=0.7)
        span = tree.config.interval
        axes.plot(span, span, color="0.5", lw=0.8, ls="--")
        axes.set(title=f"{title}\ncoverage {np.mean(covered):.2f}", xlabel=f"true {label}",
                 ylabel=f"estimated interval ({unit})" if unit else "estimated interval")
    paths = save_figure(figure, out / "intervals")
    figure = Figure(figsize=(8.4, 3.6), layout="constrained")
    for index, (key, title) in enumerate((("coverage", "coverage"),
                                          ("mean_error", f"mean error ({unit})"))):
        axes = figure.add_subplot(1, 2, index + 1)
        for method in sorted({r["method"] for r in rows}):
            chosen = [r for r in rows if r["method"] == method]
            if chosen[0]["depth"] is None:
                axes.axhline(chosen[0][key], ls="--", lw=1, label=method,
                             color="tab:green" if "root" in method else "tab:olive")
            else:
                axes.plot([r["depth"] for r in chosen], [r[key] for r in chosen], marker="o",
                          label=method)
        if key == "coverage":
            axes.axhline(0.9, color="0.6", lw=0.8, ls=":")
            axes.set_ylim(0.0, 1.05)
        axes.set(xlabel="depth (decisions)", ylabel=title, title=title)
        axes.set_xticks(range(1, tree.depth + 1))
    axes.legend(fontsize=7)
    return paths + save_figure(figure, out / "depth")
