"""Pictures of the fidelity benchmark: the original beside ours, for a few plans.

Per factor set, for the plans that move the cube furthest in the original (and one
that does not move it, when there is one): ``joints_set<i>.png`` (the nine joint
angles over the episode, original solid, ours dashed) and ``paths_set<i>.png``
(the cube's xy path, original beside ours).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from cc_drake.episode import FRAME_PERIOD, NUM_FRAMES
from cc_drake.fidelity.metrics import JOINT_TYPES, max_displacement

ORIGINAL_COLOUR, OURS_COLOUR = "#000000", "#D55E00"


def _Plans(original, index: int, count: int) -> list[int]:
    displacement = max_displacement(original.cube_position[index])
    order = [int(i) for i in np.argsort(-displacement)]
    chosen = order[: max(count - 1, 1)]
    if count > 1 and order[-1] not in chosen:
        chosen.append(order[-1])
    return chosen


def _Title(recording, index: int) -> str:
    factors = recording.factor_sets[index]
    return ", ".join(f"{k} {v:g}" for k, v in factors.as_dict().items())


def plot_joint_traces(ours, original, index: int, plans: list[int], stem: Path) -> list[Path]:
    from cc_drake.viz.plots import save_figure

    time = (np.arange(NUM_FRAMES) + 1) * FRAME_PERIOD
    figure = Figure(figsize=(4.0 * 3, 2.4 * len(plans)), layout="constrained")
    axes = figure.subplots(len(plans), 3, squeeze=False, sharex=True)
    colours = ("#0072B2", "#009E73", "#CC79A7")
    for row, plan in enumerate(plans):
        for joint_type in range(3):
            ax = axes[row, joint_type]
            for finger in range(3):
                column = 3 * finger + joint_type
                ax.plot(time, original.q[index, plan, :, column], color=colours[finger], lw=1.2)
                ax.plot(time, ours.q[index, plan, :, column], color=colours[finger], lw=1.2,
                        ls="--")
            ax.set_title(f"plan {plan}: {JOINT_TYPES[joint_type]} joints", fontsize=9)
            ax.set_ylabel("q (rad)")
    for ax in axes[-1]:
        ax.set_xlabel("t (s)")
    figure.suptitle(f"{_Title(original, index)}\nsolid: original, dashed: ours; "
                    "colours: fingers 0 / 120 / 240", fontsize=9)
    return save_figure(figure, stem)


def plot_cube_paths(ours, original, index: int, plans: list[int], stem: Path) -> list[Path]:
    from cc_drake.viz.plots import save_figure

    figure = Figure(figsize=(3.2 * len(plans), 3.4), layout="constrained")
    axes = figure.subplots(1, len(plans), squeeze=False)[0]
    for ax, plan in zip(axes, plans, strict=True):
        for recording, colour, label in ((original, ORIGINAL_COLOUR, "original"),
                                         (ours, OURS_COLOUR, "ours")):
            path = 1e3 * recording.cube_position[index, plan]
            ax.plot(path[:, 0], path[:, 1], color=colour, label=label)
            ax.plot(path[-1, 0], path[-1, 1], "o", color=colour, ms=4)
        ax.plot(0, 0, "+", color="grey")
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_title(f"plan {plan}", fontsize=9)
        ax.set_xlabel("x (mm)")
    axes[0].set_ylabel("y (mm)")
    axes[0].legend(fontsize=8)
    figure.suptitle(f"cube xy path: {_Title(original, index)}", fontsize=9)
    return save_figure(figure, stem)


def write_fidelity_plots(ours, original, out: Path, *, plans_per_set: int = 3) -> list[Path]:
    """Both plots for every factor set; returns the files written."""
    if plans_per_set < 1:
        return []
    paths = []
    for index in range(original.num_sets):
        plans = _Plans(original, index, min(plans_per_set, original.num_plans))
        paths += plot_joint_traces(ours, original, index, plans, out / f"joints_set{index}")
        paths += plot_cube_paths(ours, original, index, plans, out / f"paths_set{index}")
    return paths
