"""The results folder's contents: versions, per-seed rows, the summary and ``table.md``.

Its paths are :mod:`cc_drake.experiment.layout`'s; ``results.json`` and ``results.csv``
hold one row per cell x seed (RESULT_COLUMNS), ``summary.csv`` per cell the mean ± std
over seeds, the paper's values, seed counts and ranges (SUMMARY_COLUMNS). Standard deviations are over seeds with ddof = 0 (0 for a single seed). The scores are
``f1``, ``silhouette`` and ``reward`` everywhere (rows, test_scores.json, the summary's
``<score>_mean``/``<score>_std``). The tables themselves are :mod:`cc_drake.experiment.tables`.

summary.csv's columns beyond the means: ``n_degenerate`` (seeds whose test clustering
was degenerate, ``degenerate`` not null in test_scores.json) and ``n_failed_seeds``
(seeds with failed episodes, ``n_failed`` > 0), both empty when the rows do not say;
``range`` (our two groups' ranges as the paper writes them, from the cell's
scenario.yaml), ``paper_range`` and ``range_matches_paper`` (whether ours round to the
paper's; empty where the paper gives no range).
"""

from __future__ import annotations

import platform
import subprocess
from collections.abc import Iterable, Mapping, Sequence
from importlib import metadata
from pathlib import Path
from typing import Any

import numpy as np

from cc_drake.experiment.layout import ResultsPaths, SeedPaths
from cc_drake.experiment.paper import (
    format_range_groups,
    paper_range,
    paper_values,
    range_groups,
    range_text,
    ranges_agree,
)
from cc_drake.files import (
    read_json,
    write_csv_atomic,
    write_json_atomic,
    write_text_atomic,
)

__all__ = [
    "RESULT_COLUMNS",
    "SCORES",
    "SUMMARY_COLUMNS",
    "attach_seed_details",
    "cell_scenarios",
    "finished_seeds",
    "render_table",
    "software_versions",
    "summarize",
    "write_results",
]

RESULT_COLUMNS: tuple[str, ...] = (
    "rq", "cell", "factor", "planner", "seed", "f1", "silhouette", "reward", "best_search_reward",
    "seconds", "degenerate", "n_failed",
)
SUMMARY_COLUMNS: tuple[str, ...] = (
    "rq", "cell", "factor", "planner", "n_seeds", "f1_mean", "f1_std", "silhouette_mean",
    "silhouette_std", "reward_mean", "reward_std", "paper_f1", "paper_silhouette",
    "n_degenerate", "n_failed_seeds", "range", "paper_range", "range_matches_paper",
)
SCORES: tuple[str, ...] = ("f1", "silhouette", "reward")
"""The test scores of a seed, by the names every file and message of a results folder uses."""
REQUIRED_KEYS: tuple[str, ...] = ("rq", "cell", "planner", "seed", *SCORES)


def software_versions() -> dict[str, Any]:
    """Versions of cc_drake, drake, numpy, torch (if installed; not imported), Python,
    and the git commit of the source checkout (if it is one)."""
    import cc_drake

    versions: dict[str, Any] = {
        "cc_drake": cc_drake.__version__,
        "drake": metadata.version("drake"),
        "numpy": np.__version__,
        "python": platform.python_version(),
    }
    try:
        versions["torch"] = metadata.version("torch")
    except metadata.PackageNotFoundError:
        pass
    source = Path(cc_drake.__file__).resolve().parent
    try:
        sha = subprocess.run(["git", "-C", str(source), "rev-parse", "HEAD"],
                             capture_output=True, text=True, timeout=10)
        # --no-optional-locks: a run killed during it must not leave .git/index.lock
        dirty = subprocess.run(["git", "--no-optional-locks", "-C", str(source), "status",
                                "--porcelain"],
                               capture_output=True, text=True, timeout=10)
    except (OSError, subprocess.SubprocessError):
        return versions
    if sha.returncode == 0:
        versions["git_sha"] = sha.stdout.strip()
        versions["git_dirty"] = bool(dirty.stdout.strip())
    return versions


def attach_seed_details(out: Path, rows: Iterable[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """The rows with ``degenerate`` and ``n_failed`` taken from each seed's
    ``test_scores.json`` where the row lacks them (rows of older runners did); left out
    when that file lacks them too (unknown, shown as "?")."""
    completed, folder = [], ResultsPaths(out)
    for row in rows:
        row = dict(row)
        path = folder.seed(row["cell"], row["seed"]).test_scores
        if ("degenerate" not in row or "n_failed" not in row) and path.is_file():
            scores = read_json(path, what="test scores")
            if isinstance(scores, Mapping):
                for key in ("degenerate", "n_failed"):
                    if key in scores:
                        row.setdefault(key, scores[key])
        completed.append(row)
    return completed


def cell_scenarios(out: Path, cells: Iterable[str]) -> dict[str, Any]:
    """Each cell's scenario, read from the ``scenario.yaml`` of its lowest seed that has
    one (the ranges are the same for every seed); cells without one are left out."""
    from cc_drake.scenarios import read_scenario

    scenarios, folder = {}, ResultsPaths(out)
    for cell in dict.fromkeys(cells):
        seeds = sorted((SeedPaths(path) for path in folder.cell(cell).glob("seed_*")),
                       key=lambda seed: seed.number)
        files = [seed.scenario for seed in seeds if seed.scenario.is_file()]
        if files:
            scenarios[cell] = read_scenario(files[0])
    return scenarios


def finished_seeds(result_dir, *, cells: Iterable[str] | None = None,
                   seeds: Iterable[int] | None = None) -> list[SeedPaths]:
    """The ``cells/<cell>/seed_<k>`` folders of a results folder (or its docs copy) whose
    search finished (``best_plan.npy`` and ``test_scores.json``), sorted by cell then seed.

    Args:
        cells: cell folder names to keep (e.g. ``["rq4_spinning_friction_mass"]``);
            ``None`` for every finished cell.
        seeds: seed numbers to keep; ``None`` for all.
    Raises:
        ValueError: ``result_dir`` has no ``config.yaml`` or ``cells/``, a named cell
            has no finished seed (the message lists those that do), or nothing is left.
    """
    folder = ResultsPaths(result_dir)
    if not folder.config.is_file() or not folder.cells.is_dir():
        raise ValueError(f"{result_dir} is not a results folder of cc-drake experiment "
                         "(no config.yaml or cells/)")

    found = [seed for seed in folder.seed_folders() if seed.searched_and_tested()]
    if cells is not None:
        cells = set(cells)
        unknown = sorted(cells - {seed.cell_folder for seed in found})
        if unknown:
            raise ValueError(f"cells {unknown}: not finished in {result_dir} (finished: "
                             f"{sorted({seed.cell_folder for seed in found})})")
        found = [seed for seed in found if seed.cell_folder in cells]
    if seeds is not None:
        seeds = set(seeds)
        found = [seed for seed in found if seed.number in seeds]
    if not found:
        raise ValueError(f"{result_dir}: no finished cell (no best_plan.npy with "
                         f"test_scores.json{' for seeds ' + str(sorted(seeds)) if seeds else ''})")
    return found


def _stats(values: Sequence[Any]) -> tuple[float, float]:
    array = np.asarray(values, dtype=float)  # None (a NaN written as null) -> NaN
    return float(array.mean()), float(array.std())


def _count(group: Sequence[Mapping[str, Any]], key: str, flagged) -> int | None:
    """How many rows are flagged, or None when a row does not say."""
    if any(key not in row for row in group):
        return None
    return sum(1 for row in group if flagged(row[key]))


def _ranges(cell: str, scenario) -> dict[str, Any]:
    paper = paper_range(cell)
    entry = {"range": None, "paper_range": None if paper is None else format_range_groups(paper),
             "range_matches_paper": None}
    if scenario is not None:
        entry["range"] = range_text(scenario)
        ours = range_groups(scenario)
        if paper is not None:
            entry["range_matches_paper"] = len(ours) == 1 and ranges_agree(
                next(iter(ours.values())), paper)
    return entry


def _seed_values(group: Sequence[Mapping[str, Any]], scenario) -> dict[str, Any]:
    """The per-seed values behind a summary row, for the intervals of
    :mod:`cc_drake.experiment.intervals` (not written to summary.csv): F1 and silhouette
    per seed, and the test set's group sizes (None without the scenario)."""
    return {"f1_values": [row["f1"] for row in group],
            "silhouette_values": [row["silhouette"] for row in group],
            "test_counts": None if scenario is None else list(scenario.objects.test)}


def summarize(rows: Sequence[Mapping[str, Any]], *,
              scenarios: Mapping[str, Any] | None = None) -> list[dict[str, Any]]:
    """Per cell and planner (first-seen order): mean ± std of F1, silhouette and reward
    over its seeds, the paper's F1 and silhouette-based clustering score for the row's
    planner (None when the paper has none), the seed counts and the ranges
    (SUMMARY_COLUMNS); besides, the per-seed values ``f1_values``, ``silhouette_values``
    and the test set's ``test_counts`` (for intervals; not in summary.csv).
    ``scenarios``: cell -> scenario (:func:`cell_scenarios`) for the ranges."""
    cells: dict[tuple[str, str], list[dict[str, Any]]] = {}
    for row in rows:
        cells.setdefault((row["cell"], row["planner"]), []).append(row)
    summary = []
    for (cell, planner), group in cells.items():
        stats = {}
        for score in SCORES:
            stats[f"{score}_mean"], stats[f"{score}_std"] = _stats([row[score] for row in group])
        paper_f1, paper_silhouette = paper_values(cell, planner)
        summary.append({
            "rq": group[0]["rq"], "cell": cell, "factor": group[0].get("factor", ""),
            "planner": planner, "n_seeds": len(group), **stats,
            "paper_f1": paper_f1, "paper_silhouette": paper_silhouette,
            "n_degenerate": _count(group, "degenerate", lambda value: value is not None),
            "n_failed_seeds": _count(group, "n_failed", lambda value: bool(value)),
            **_ranges(cell, (scenarios or {}).get(cell)),
            **_seed_values(group, (scenarios or {}).get(cell)),
        })
    return summary


def _csv_value(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, float):
        return repr(value)
    return str(value)


def write_results(out: Path, rows: Sequence[Mapping[str, Any]], *, rq: str) -> str:
    """Write results.json/.csv, summary.csv and table.md; returns the table text.

    ``degenerate`` and ``n_failed`` are filled in from the seeds' test_scores.json when a
    row lacks them. Raises ValueError for no rows.
    """
    folder = ResultsPaths(out)
    if not rows:
        raise ValueError(f"{out}: no finished cell x seed to write results for")
    rows = attach_seed_details(out, rows)
    write_json_atomic(folder.results_json, rows)
    write_csv_atomic(folder.results_csv, RESULT_COLUMNS,
                     [[_csv_value(row.get(k)) for k in RESULT_COLUMNS] for row in rows])
    summary = summarize(rows, scenarios=cell_scenarios(out, [row["cell"] for row in rows]))
    write_csv_atomic(folder.summary, SUMMARY_COLUMNS,
                     [[_csv_value(row[k]) for k in SUMMARY_COLUMNS] for row in summary])
    table = render_table(rq, summary)
    write_text_atomic(folder.table, table)
    return table


def render_table(rq: str, summary: Sequence[Mapping[str, Any]]) -> str:
    """The summary as Markdown in the layout of the paper's table(s) for ``rq``, one
    column group per planner (CEM, then PPO); see :func:`cc_drake.experiment.tables
    .render_tables`."""
    from cc_drake.experiment.tables import columns_by_planner, render_tables

    if not summary:
        raise ValueError(f"{rq}: no summary rows to render (no finished cell)")
    return render_tables(rq, columns_by_planner(summary))
