"""The paper's reported values (its Tables 2-9), shipped as ``paper_results.json``.

The file is a copy of the project's transcription of the paper's tables; the values come
from the original PyBullet system, so a Drake run is expected to match them in protocol
and trend, not digit for digit.
"""

from __future__ import annotations

import functools
import json
from importlib import resources
from typing import Any

__all__ = ["cell_metadata", "paper_results", "paper_values"]


@functools.cache
def _paper_text() -> str:
    return (resources.files("cc_drake.experiment") / "paper_results.json").read_text("utf-8")


def paper_results() -> dict[str, Any]:
    """The whole transcription (a fresh copy)."""
    return json.loads(_paper_text())


def cell_metadata(cell: str) -> dict[str, Any]:
    """What a scenario name says: rq, factor, and chain/level/secondary/clustering.

    >>> cell_metadata("rq2/mass/L/6")
    {'rq': 'rq2', 'factor': 'mass', 'chain': 'L', 'level': 6}
    >>> cell_metadata("rq5/C3")
    {'rq': 'rq5', 'factor': '', 'clustering': 'C3'}
    """
    parts = cell.split("/")
    rq = parts[0]
    if rq == "rq1":
        return {"rq": rq, "factor": parts[1]}
    if rq == "rq2":
        return {"rq": rq, "factor": parts[1], "chain": parts[2], "level": int(parts[3])}
    if rq == "rq3":
        return {"rq": rq, "factor": parts[1], "level": int(parts[2])}
    if rq == "rq4":
        return {"rq": rq, "factor": parts[1], "secondary": parts[2]}
    if rq == "rq5":
        return {"rq": rq, "factor": "", "clustering": parts[1]}
    raise ValueError(f"cell {cell!r} is not a built-in scenario name")


def paper_values(cell: str, planner: str) -> tuple[float | None, float | None]:
    """The paper's (F1, clustering score) for a cell and planner, or (None, None) when
    the paper has no such entry (e.g. an RQ2 level other than 6).

    >>> paper_values("rq1/mass", "cem")
    (1.0, 0.909)
    >>> paper_values("rq4/spinning_friction/size", "cem")
    (0.55, 0.701)
    >>> paper_values("rq3/mass/2", "cem")
    (None, None)
    """
    meta = cell_metadata(cell)
    results = paper_results()
    entry = None
    if meta["rq"] == "rq1":
        entry = results["rq1_full_range"].get(meta["factor"])
    elif meta["rq"] == "rq2" and meta["level"] == 6:
        entry = results["rq2_granularity_level6"].get(meta["factor"], {}).get(meta["chain"])
    elif meta["rq"] == "rq3" and meta["level"] == 4:
        entry = results["rq3_gap_level4"].get(meta["factor"])
    elif meta["rq"] == "rq4":
        table = results["rq4_multiple_factors"]
        f1 = table.get(f"{planner}_f1", {}).get(meta["factor"], {}).get(meta["secondary"])
        clust = table.get(f"{planner}_clust", {}).get(meta["factor"], {}).get(meta["secondary"])
        return f1, clust
    elif meta["rq"] == "rq5":
        entry = results["rq5_causal"].get(meta["clustering"])
    if entry is None or planner not in entry:
        return None, None
    return entry[planner]["f1"], entry[planner]["clust"]
