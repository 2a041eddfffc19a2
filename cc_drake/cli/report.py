"""``cc-drake report``: every table of the paper, from results folders, on one page.

Example::

    cc-drake report results/rq1_cem results/rq1_ppo results/rq2_cem --out report.md

One section per research question found (RQ1 ... RQ5): a line per folder with its
config (planner, profile, seeds, budget, objects), the paper's tables regenerated from
the folders' results (``results.json``, or the cells' ``test_scores.json``; never
``table.md``) with a 95 % interval for every entry and statistic
(:mod:`cc_drake.experiment.intervals`), the paper's recipe beside our clustering score
where the seeds were rescored with it (:mod:`cc_drake.experiment.rescore`), a last
section testing the paper's conclusions on them (:mod:`cc_drake.experiment.conclusions`), the CEM and PPO folders of the question side by side as column groups,
and links to the folders' ``plots/**/*.png`` relative to the page's folder. Folders are
never pooled: a planner given in two folders of one question gets two column groups,
labelled by folder.

When a question has a CEM and a PPO folder, the page also links one figure per cell both
ran, ``<page folder>/<page stem>_curves/<rq>/<cell>.png``: every folder's search curve
(best so far, per-iteration reward) against the episodes simulated, so the planners meet
at equal simulation budget (:func:`cc_drake.viz.plots.write_planner_curves`; read from
the seeds' ``iterations.csv`` and ``config.yaml``, no simulation).
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

DESCRIPTION = (
    "Assemble the tables and plots of results folders written by 'cc-drake experiment' "
    "into one Markdown page: one section per research question, CEM and PPO side by side, "
    "the paper's value beside ours, each folder's config in one line, links to its "
    "plots and, per cell a CEM and a PPO folder both ran, their search curves on the same "
    "axes (PNG beside the page). The tables are regenerated from results.json / the cells."
)


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register the ``report`` subcommand; its ``func`` is :func:`run`."""
    parser = subparsers.add_parser(
        "report", help="one Markdown page with the paper's tables from results folders",
        description=DESCRIPTION,
    )
    parser.add_argument("folders", nargs="*", type=Path, metavar="DIR",
                        help="results folders of 'cc-drake experiment' (any rq, planner)")
    parser.add_argument("--out", type=Path, required=True, metavar="FILE.md",
                        help="the Markdown page to write (its folder is created)")
    parser.set_defaults(func=run)
    return parser


def run(args: argparse.Namespace) -> int:
    """Read the folders, write the page. Returns the exit code."""
    from cc_drake.files import write_text_atomic

    if not args.folders:
        raise ValueError("no results folder given: cc-drake report DIR [DIR ...] --out FILE.md")
    out = Path(args.out)
    page = report_markdown(args.folders, out_dir=out.parent,
                           curves_dir=out.parent / f"{out.stem}_curves")
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
        write_text_atomic(out, page)
    except OSError as error:
        raise PermissionError(f"{out}: can not be written: {error}") from None
    print(f"report: {out}", file=sys.stderr)
    return 0


def report_markdown(folders: Sequence[str | os.PathLike], *, out_dir: str | os.PathLike,
                    curves_dir: str | os.PathLike | None = None) -> str:
    """The report page for ``folders``, plot links relative to ``out_dir``.

    curves_dir: where the CEM-and-PPO search-curve figures go (``<rq>/<cell>.png``);
    None draws none (the page then has no such section).

    Raises:
        ValueError, FileNotFoundError: no folder, a folder given twice, or a folder that
            is not a results folder (the message names it).
    """
    from cc_drake.viz.results import read_results_folder

    if not folders:
        raise ValueError("no results folder given")
    read = []
    for folder in folders:
        result = read_results_folder(folder)
        if any(Path(other.path).resolve() == Path(folder).resolve() for other in read):
            raise ValueError(f"{folder}: given twice")
        read.append(result)
    by_rq: dict[str, list[Any]] = {}
    for result in read:
        by_rq.setdefault(result.rq, []).append(result)
    sections = [_section(rq, by_rq[rq], Path(out_dir),
                         None if curves_dir is None else Path(curves_dir) / rq)
                for rq in sorted(by_rq)]
    from cc_drake.experiment.conclusions import conclusions_markdown
    from cc_drake.experiment.rescore import like_with_like_markdown

    like = like_with_like_markdown(read)
    return (
        "# Causal Curiosity on Drake: results\n\n"
        f"{len(read)} results folder(s); every table regenerated from their results by "
        "`cc-drake report`, the paper's value beside ours.\n\n" + "\n".join(sections)
        + "\n" + (like + "\n" if like else "") + conclusions_markdown(read)
    )


def _ordered(results: Sequence[Any]) -> list[Any]:
    from cc_drake.experiment.tables import PLANNER_ORDER

    def key(result) -> int:
        planner = result.planner
        return PLANNER_ORDER.index(planner) if planner in PLANNER_ORDER else len(PLANNER_ORDER)

    return sorted(results, key=key)  # stable: the given order within a planner


def _names(results: Sequence[Any]) -> dict[int, str]:
    """A short name per folder: its own name, or its path when two names clash."""
    names = [Path(result.path).name for result in results]
    return {index: name if names.count(name) == 1 else str(results[index].path)
            for index, name in enumerate(names)}


def _section(rq: str, results: Sequence[Any], out_dir: Path, curves_dir: Path | None) -> str:
    from cc_drake.experiment.tables import columns_by_planner, render_tables

    results = _ordered(results)
    names = _names(results)
    planners = [result.planner for result in results]
    suffixes = [f" ({names[index]})" if planners.count(result.planner) > 1 else ""
                for index, result in enumerate(results)]
    columns = []
    for result, suffix in zip(results, suffixes, strict=True):
        columns += columns_by_planner(result.summary(), suffix=suffix, intervals=True)
    tables = render_tables(rq, columns)
    demoted = "\n".join("#" + line if line.startswith("#") else line
                        for line in tables.splitlines())
    title, _, body = demoted.partition("\n")
    folders = "".join(f"- {config_line(result, names[i])}\n" for i, result in enumerate(results))
    plots = "".join(_plot_lines(result, names[i], out_dir) for i, result in enumerate(results))
    labels = [result.planner.upper() + suffix for result, suffix in zip(results, suffixes,
                                                                          strict=True)]
    curves = "" if curves_dir is None else _curve_lines(results, labels, out_dir, curves_dir)
    return (f"{title}\n\nFolders:\n\n{folders}{body.rstrip()}\n\n" + curves
            + (f"### Plots\n\n{plots}" if plots else ""))


def _budget(config: dict[str, Any]) -> str:
    if config.get("planner") in ("ppo", "ppo-frozen"):
        ppo = config.get("ppo") or {}
        frozen = " without updates" if config.get("planner") == "ppo-frozen" else ""
        return f"{ppo.get('n_iterations', '?')} PPO iterations{frozen}"
    cem = config.get("cem") or config.get("search") or {}
    return f"{cem.get('n_plans', '?')} plans × {cem.get('n_iterations', '?')} iterations"


def _objects(config: dict[str, Any]) -> str:
    objects = config.get("objects") or {}
    counts = [
        f"{name} " + "+".join(str(n) for n in objects[name])
        for name in ("fit", "eval", "test") if isinstance(objects.get(name), list)
    ]
    return ", ".join(counts) if counts else "?"


def config_line(result: Any, name: str) -> str:
    """One line: the folder, planner, profile, seeds, budget, objects, selection."""
    config = result.config
    seed, seeds = config.get("seed", 0), config.get("seeds", "?")
    seed_text = (f"seeds {seed}..{seed + seeds - 1} ({seeds})" if isinstance(seeds, int)
                 and isinstance(seed, int) else f"seeds {seeds}")
    parts = [f"`{name}`: {str(config['planner']).upper()}",
             f"profile {config.get('profile', '?')}", seed_text, f"budget {_budget(config)}",
             f"objects {_objects(config)}"]
    time_step = ((config.get("scene") or {}).get("plant") or {}).get("time_step")
    if isinstance(time_step, int | float):
        parts.append(f"time step {1000 * time_step:g} ms")
    parts += [f"{key} {config[key]}" for key in ("factor", "levels", "chains", "cells")
              if config.get(key) is not None]
    cells = {row["cell"] for row in result.rows}
    parts.append(f"{len(result.rows)} finished cell × seed in {len(cells)} cells")
    return ", ".join(parts)


def _curve_lines(results: Sequence[Any], labels: Sequence[str], out_dir: Path,
                 curves_dir: Path) -> str:
    """The search-curve subsection: one figure per cell a CEM and a PPO folder both ran
    (none, and no text, for a question of one planner)."""
    if not {"cem", "ppo"} <= {result.planner for result in results}:
        return ""
    from cc_drake.viz.plots import write_planner_curves

    title = "### Search curves, CEM and PPO at equal simulation budget\n\n"
    try:
        written = write_planner_curves(
            [(label, result.path, result.config) for label, result in zip(labels, results,
                                                                            strict=True)],
            curves_dir)
    except ValueError as error:  # e.g. a config without the budget: the tables still count
        return f"{title}Not drawn: {error}.\n\n"
    if not written:
        return ""
    links = "".join(
        f"- `{cell}`: [search curves]"
        f"({Path(os.path.relpath(path.resolve(), out_dir.resolve())).as_posix()})\n"
        for cell, path in written.items())
    return (f"{title}Per cell both ran: every folder's best R so far (line) and its "
            "per-iteration reward (markers) against the episodes simulated (one cube under "
            "one plan, fit + eval objects), per seed and, with two seeds or more, as the "
            f"median over the seeds both ran.\n\n{links}\n")


def _plot_lines(result: Any, name: str, out_dir: Path) -> str:
    """Per plot folder (a cell) one line of links, relative to ``out_dir``."""
    by_folder: dict[str, list[Path]] = {}
    plots_dir = Path(result.path) / "plots"
    for path in result.plots():
        by_folder.setdefault(path.parent.relative_to(plots_dir).as_posix(), []).append(path)
    lines = []
    for folder, paths in by_folder.items():
        links = " · ".join(
            f"[{path.stem}]({Path(os.path.relpath(path.resolve(), out_dir.resolve())).as_posix()})"
            for path in paths)
        where = "" if folder == "." else f" {folder}"
        lines.append(f"- `{name}`{where}: {links}\n")
    return "".join(lines)
