"""Plots of an identifier's evaluation (matplotlib Figures, Agg canvas; PNG and SVG).

- ``coverage``: per factor, the coverage of the 50 % and 90 % intervals with their
  binomial 95 % intervals, the nominal levels as lines; one marker per cube set
  (held-out Drake cubes, and a recording's cubes in the original and in Drake).
- ``sbc``: per factor, the histogram of the SBC ranks of the held-out cubes, with the
  band a uniform histogram stays in 95 % of the time (binomial, per bin).
- ``posteriors``: the marginal posteriors of the first four held-out cubes, the true
  value as a vertical line.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from cc_drake.factors import FACTOR_NAMES, FACTOR_RANGES
from cc_drake.viz.plots import save_figure

__all__ = ["write_plots"]

_SETS = (("heldout", "held-out (Drake)"), ("original", "recording: original"),
         ("drake", "recording: Drake"))


def _blocks(results: dict) -> list[tuple[str, dict]]:
    blocks = [(_SETS[0][1], results["heldout"])]
    if "recording" in results:
        blocks.append((_SETS[1][1], results["recording"]["original"]))
        if "drake" in results["recording"]:
            blocks.append((_SETS[2][1], results["recording"]["drake"]))
    return blocks


def _coverage(results: dict) -> Figure:
    figure = Figure(figsize=(9.0, 3.6), layout="constrained")
    axes = figure.subplots(1, 2, sharey=True)
    x = np.arange(len(FACTOR_NAMES))
    blocks = _blocks(results)
    for axis, level in zip(axes, (50, 90), strict=True):
        for offset, (label, block) in enumerate(blocks):
            values = np.array([r[f"coverage{level}"] for r in block["rows"]])
            ci = np.array([r[f"coverage{level}_ci"] for r in block["rows"]])
            shift = (offset - (len(blocks) - 1) / 2) * 0.2
            axis.errorbar(x + shift, values, yerr=[values - ci[:, 0], ci[:, 1] - values],
                          fmt="o", capsize=3, label=label)
        axis.axhline(level / 100, color="grey", linestyle="--", linewidth=1)
        axis.set_xticks(x, [n.replace("_", "\n") for n in FACTOR_NAMES], fontsize=8)
        axis.set_title(f"coverage of the {level} % interval")
        axis.set_ylim(0.0, 1.05)
    axes[0].legend(fontsize=7, loc="lower left")
    return figure


def _sbc(results: dict) -> Figure:
    from scipy.stats import binom

    figure = Figure(figsize=(12.0, 2.6), layout="constrained")
    axes = figure.subplots(1, len(FACTOR_NAMES), sharey=True)
    for axis, row in zip(axes, results["heldout"]["rows"], strict=True):
        counts = np.array(row["sbc_histogram"])
        total, bins = counts.sum(), len(counts)
        low, high = binom.ppf([0.025, 0.975], total, 1.0 / bins)
        axis.axhspan(low, high, color="grey", alpha=0.25)
        axis.bar(np.arange(bins), counts, width=0.9)
        axis.set_title(f"{row['factor']} (p = {row['sbc_p_value']:.2g})", fontsize=9)
        axis.set_xticks([])
    axes[0].set_ylabel("held-out cubes")
    return figure


def _posteriors(per_cube: dict, count: int = 4) -> Figure:
    values, draws, failures = per_cube["heldout"]
    shown = [i for i in range(len(values)) if failures[i] is None][:count]
    figure = Figure(figsize=(12.0, 1.9 * max(len(shown), 1)), layout="constrained")
    axes = np.atleast_2d(figure.subplots(max(len(shown), 1), len(FACTOR_NAMES)))
    for row, cube in enumerate(shown):
        for column, name in enumerate(FACTOR_NAMES):
            axis = axes[row, column]
            axis.hist(draws[cube, :, column], bins=30, range=FACTOR_RANGES[name], color="C0")
            axis.axvline(values[cube, column], color="C3")
            axis.set_yticks([])
            if row == 0:
                axis.set_title(name, fontsize=9)
        axes[row, 0].set_ylabel(f"cube {cube}", fontsize=8)
    return figure


def write_plots(out: Path, results: dict, per_cube: dict) -> list[Path]:
    """coverage, sbc and posteriors as PNG and SVG in ``out``."""
    paths = []
    for stem, figure in (("coverage", _coverage(results)), ("sbc", _sbc(results)),
                         ("posteriors", _posteriors(per_cube))):
        paths += save_figure(figure, Path(out) / stem)
    return paths
