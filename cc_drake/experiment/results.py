"""The results folder (SPEC §10): versions, per-seed rows, the summary and ``table.md``.

::

    DIR/config.yaml                 the resolved ExperimentConfig (plain YAML)
    DIR/versions.json               cc_drake, drake, numpy, torch, python, git sha
    DIR/cells/<cell>/seed_<k>/      scenario.yaml, checkpoint.json, iterations.csv,
                                    best_plan.npy, test_scores.json,
                                    test_trajectories.npy, test_labels.npy
    DIR/results.json, results.csv   one row per cell x seed
    DIR/summary.csv                 per cell: mean ± std over seeds, the paper's values
    DIR/table.md                    the paper's table layout, the paper's value beside ours

Standard deviations are over seeds with ddof = 0 (0 for a single seed).
"""

from __future__ import annotations

import platform
import subprocess
from collections.abc import Sequence
from importlib import metadata
from pathlib import Path
from typing import Any

import numpy as np

from cc_drake.experiment.files import write_csv_atomic, write_json_atomic, write_text_atomic
from cc_drake.experiment.paper import cell_metadata, paper_results, paper_values

__all__ = [
    "RESULT_COLUMNS",
    "SUMMARY_COLUMNS",
    "cell_folder_name",
    "render_table",
    "software_versions",
    "summarize",
    "write_results",
]

RESULT_COLUMNS: tuple[str, ...] = (
    "rq", "cell", "factor", "planner", "seed", "f1", "silhouette", "reward", "best_search_reward", "seconds",
)
SUMMARY_COLUMNS: tuple[str, ...] = (
    "rq", "cell", "factor", "planner", "n_seeds", "f1_mean", "f1_std", "clust_mean",
    "clust_std", "r_mean", "r_std", "paper_f1", "paper_clust",
)


def cell_folder_name(cell: str) -> str:
    """The folder of a cell: its scenario name with "/" replaced by "_" (rq1_mass)."""
    return cell.replace("/", "_")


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
        dirty = subprocess.run(["git", "-C", str(source), "status", "--porcelain"],
                               capture_output=True, text=True, timeout=10)
    except (OSError, subprocess.SubprocessError):
        return versions
    if sha.returncode == 0:
        versions["git_sha"] = sha.stdout.strip()
        versions["git_dirty"] = bool(dirty.stdout.strip())
    return versions


def _stats(values: Sequence[float]) -> tuple[float, float]:
    array = np.asarray(values, dtype=float)
    return float(array.mean()), float(array.std())


def summarize(rows: Sequence[dict[str, Any]]) -> list[dict[str, Any]]:
    """Per cell (first-seen order): mean ± std of c, s, r over its seeds and the paper's
    F1 and clustering score for the row's planner (None when the paper has none)."""
    cells: dict[tuple[str, str], list[dict[str, Any]]] = {}
    for row in rows:
        cells.setdefault((row["cell"], row["planner"]), []).append(row)
    summary = []
    for (cell, planner), group in cells.items():
        (f1_mean, f1_std), (cl_mean, cl_std), (r_mean, r_std) = (
            _stats([row[key] for row in group]) for key in ("f1", "silhouette", "reward")
        )
        paper_f1, paper_clust = paper_values(cell, planner)
        summary.append({
            "rq": group[0]["rq"], "cell": cell, "factor": group[0]["factor"],
            "planner": planner, "n_seeds": len(group), "f1_mean": f1_mean, "f1_std": f1_std,
            "clust_mean": cl_mean, "clust_std": cl_std, "r_mean": r_mean, "r_std": r_std,
            "paper_f1": paper_f1, "paper_clust": paper_clust,
        })
    return summary


def _csv_value(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, float):
        return repr(value)
    return str(value)


def write_results(out: Path, rows: Sequence[dict[str, Any]], *, rq: str) -> str:
    """Write results.json/.csv, summary.csv and table.md; returns the table text."""
    out = Path(out)
    write_json_atomic(out / "results.json", list(rows))
    write_csv_atomic(out / "results.csv", RESULT_COLUMNS,
                     [[_csv_value(row[k]) for k in RESULT_COLUMNS] for row in rows])
    summary = summarize(rows)
    write_csv_atomic(out / "summary.csv", SUMMARY_COLUMNS,
                     [[_csv_value(row[k]) for k in SUMMARY_COLUMNS] for row in summary])
    table = render_table(rq, summary)
    write_text_atomic(out / "table.md", table)
    return table


def _entry(row: dict[str, Any] | None, which: str) -> str:
    """"0.98 ± 0.03 (paper 1.00)": F1 with 2 decimals, the clustering score with 3."""
    if row is None:
        return "—"
    key, digits = ("f1", 2) if which == "f1" else ("clust", 3)
    paper = row[f"paper_{key}"]
    text = f"{row[f'{key}_mean']:.{digits}f} ± {row[f'{key}_std']:.{digits}f}"
    return text + (f" (paper {paper:.{digits}f})" if paper is not None else " (paper —)")


def _markdown(header: Sequence[str], body: Sequence[Sequence[str]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(cells) + " |" for cells in body]
    return "\n".join(lines) + "\n"


def _caption(title: str, summary: Sequence[dict[str, Any]]) -> str:
    seeds = sorted({row["n_seeds"] for row in summary})
    planners = ", ".join(sorted({row["planner"].upper() for row in summary}))
    return (
        f"# {title}\n\n{planners}: test-set F1 and clustering score (silhouette S of the "
        f"test set), mean ± std over {'/'.join(map(str, seeds))} seed(s); the paper's "
        "value in brackets.\n\n"
    )


def render_table(rq: str, summary: Sequence[dict[str, Any]]) -> str:
    """The summary as Markdown in the layout of the paper's table for ``rq``."""
    if not summary:
        return "# No finished cells yet\n"
    planners = list(dict.fromkeys(row["planner"] for row in summary))
    by_cell = {(row["cell"], row["planner"]): row for row in summary}
    if rq == "rq4":
        return _caption("RQ4, multiple factors (the paper's Tables 5-8)", summary) + "\n".join(
            _rq4_matrix(summary, by_cell, planner, which)
            for planner in planners for which in ("f1", "clust")
        )
    header, body = [_first_column(rq)], []
    for planner in planners:
        header += [f"{planner.upper()} F1", f"{planner.upper()} clustering score"]
    for cell in dict.fromkeys(row["cell"] for row in summary):
        cells = [_row_label(rq, cell)]
        for planner in planners:
            row = by_cell.get((cell, planner))
            cells += [_entry(row, "f1"), _entry(row, "clust")]
        body.append(cells)
    titles = {"rq1": "RQ1, full range (the paper's Table 2)",
              "rq2": "RQ2, granularity (the paper's Table 3)",
              "rq3": "RQ3, gap between the groups (the paper's Table 4)",
              "rq5": "RQ5, causal models (the paper's Table 9)"}
    return _caption(titles[rq], summary) + _markdown(header, body)


def _first_column(rq: str) -> str:
    return {"rq1": "factor", "rq2": "factor (chain, level)", "rq3": "factor (level)",
            "rq5": "clustering (model: clustered by)"}[rq]


def _row_label(rq: str, cell: str) -> str:
    meta = cell_metadata(cell)
    if rq == "rq2":
        return f"{meta['factor']} ({meta['chain']}, {meta['level']})"
    if rq == "rq3":
        return f"{meta['factor']} ({meta['level']})"
    if rq == "rq5":
        entry = paper_results()["rq5_causal"].get(meta["clustering"], {})
        return f"{meta['clustering']} ({entry.get('model', '?')}: {entry.get('cluster', '?')})"
    return meta["factor"]


def _rq4_matrix(summary, by_cell, planner: str, which: str) -> str:
    """Rows: main factor; columns: secondary factor (the paper's RQ4 layout)."""
    mains = list(dict.fromkeys(cell_metadata(r["cell"])["factor"] for r in summary))
    seconds = list(dict.fromkeys(cell_metadata(r["cell"])["secondary"] for r in summary))
    body = [[main] + [_entry(by_cell.get((f"rq4/{main}/{s}", planner)), which) for s in seconds]
            for main in mains]
    name = "F1" if which == "f1" else "clustering score"
    return f"## {planner.upper()} {name}\n\n" + _markdown(["main \\ secondary", *seconds], body)
