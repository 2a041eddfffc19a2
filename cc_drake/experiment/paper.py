"""The paper's reported values (its Tables 2-9), shipped as ``paper_results.json``.

The file is a copy of the project's transcription of the paper's tables; the values come
from the original PyBullet system, so a Drake run is expected to match them in protocol
and trend, not digit for digit.

Besides the tables, the paper's text reports four summary numbers
(:data:`PAPER_TEXT_SUMMARIES`); :mod:`cc_drake.experiment.results` recomputes each from
the tables' values the way it computes ours, and the tests check that this reproduces
the text (so "ours" and "the paper's" are the same statistic).

Ranges are written as the paper writes them (:func:`range_text`): each group's
``[start,end]`` in the factor's paper orientation (gravity from weak to strong,
``[-1.0,-4.5]``), groups side by side, 4 decimals unless more are needed to tell the
ends apart (``[0.05,0.05002][0.05005,0.05007]``).
"""

from __future__ import annotations

import functools
import json
import re
from collections.abc import Sequence
from importlib import resources
from typing import Any

__all__ = [
    "FACTOR_LABELS",
    "FACTOR_SHORT_LABELS",
    "PAPER_TEXT_SUMMARIES",
    "cell_metadata",
    "format_range_groups",
    "paper_range",
    "paper_results",
    "paper_values",
    "range_groups",
    "range_text",
    "ranges_agree",
]

FACTOR_LABELS: dict[str, str] = {
    "mass": "Mass", "size": "Size", "lateral_friction": "Lateral Friction",
    "spinning_friction": "Spinning Friction", "gravity": "Gravity",
}
"""The factors as the paper's Tables 2-4 name them, in the paper's row order."""

FACTOR_SHORT_LABELS: dict[str, str] = {
    "mass": "Mass", "size": "Size", "lateral_friction": "Lat. Frict.",
    "spinning_friction": "Spin. Frict.", "gravity": "Gravity",
}
"""The factors as the paper's Tables 5-8 (RQ4) name them."""

_RANGE_PREFIXES = {"gravity": "G", "lateral_friction": "L", "spinning_friction": "S"}
"""The paper's one-letter names in RQ5's Range column."""

PAPER_TEXT_SUMMARIES: dict[str, dict[str, Any]] = {
    "rq1_silhouette_mean_std": {"cem": (0.896, 0.038), "ppo": (0.873, 0.045)},
    "rq2_silhouette_change_percent": {"cem": {"L": 5.6, "R": 6.7}, "ppo": {"L": 12.0, "R": 14.4}},
    "rq3_silhouette_change_percent": {"cem": -24.4, "ppo": -25.3},
}
"""Numbers of the paper's text, not of its tables. rq1: mean ± std over the five factors
of the clustering score (section "Comparison of different causal factors"); rq2: the mean
over factors of the relative change of the clustering score from F to level 6, per chain
("they increase on average by 5.6% and 6.7% ... 12.0% and 14.4%"); rq3: the same from F
to gap level 4 ("decreasing on average ... by 24.4% and 25.3%"; "about 25%")."""

_CELL_PATTERNS: tuple[tuple[str, re.Pattern[str], tuple[str, ...]], ...] = (
    ("rq1", re.compile(r"rq1/(\w+)"), ("factor",)),
    ("rq2", re.compile(r"rq2/(\w+)/([LR])/(\d+)"), ("factor", "chain", "level")),
    ("rq3", re.compile(r"rq3/(\w+)/(\d+)"), ("factor", "level")),
    ("rq4", re.compile(r"rq4/(\w+)/(\w+)"), ("factor", "secondary")),
    ("rq5", re.compile(r"rq5/(C\d+)"), ("clustering",)),
)


@functools.cache
def _paper_text() -> str:
    return (resources.files("cc_drake.experiment") / "paper_results.json").read_text("utf-8")


def paper_results() -> dict[str, Any]:
    """The whole transcription (a fresh copy)."""
    return json.loads(_paper_text())


def cell_metadata(cell: str) -> dict[str, Any]:
    """What a scenario name says: rq, factor, and chain/level/secondary/clustering.

    ``rq1/F`` is also the F row (level 0) of RQ2 and RQ3, whose runs contain it; the
    legacy names ``rq2/F/C/0`` and ``rq3/F/0`` are the same ranges.

    >>> cell_metadata("rq2/mass/L/6")
    {'rq': 'rq2', 'factor': 'mass', 'chain': 'L', 'level': 6}
    >>> cell_metadata("rq5/C3")
    {'rq': 'rq5', 'factor': '', 'clustering': 'C3'}

    Raises:
        ValueError: not a built-in scenario name (the message names it).
    """
    for rq, pattern, keys in _CELL_PATTERNS:
        match = pattern.fullmatch(cell) if isinstance(cell, str) else None
        if match:
            meta: dict[str, Any] = {"rq": rq, "factor": ""}
            for key, value in zip(keys, match.groups(), strict=True):
                meta[key] = int(value) if key == "level" else value
            return meta
    raise ValueError(
        f"cell {cell!r} is not a built-in scenario name (rq1/F, rq2/F/C/K, rq3/F/J, "
        "rq4/M/S or rq5/CN)"
    )


def _is_full_range(meta: dict[str, Any]) -> bool:
    """rq1/F, rq2/F/C/0 and rq3/F/0 are the same ranges: the paper's F row."""
    return meta["rq"] == "rq1" or (meta["rq"] in ("rq2", "rq3") and meta["level"] == 0)


def _paper_entry(cell: str) -> dict[str, Any] | None:
    """The paper's entry (groups, cem, ppo) of a cell of Tables 2-4 or 9, or None."""
    meta = cell_metadata(cell)
    results = paper_results()
    if _is_full_range(meta):
        return results["rq1_full_range"].get(meta["factor"])
    if meta["rq"] == "rq2" and meta["level"] == 6:
        return results["rq2_granularity_level6"].get(meta["factor"], {}).get(meta["chain"])
    if meta["rq"] == "rq3" and meta["level"] == 4:
        return results["rq3_gap_level4"].get(meta["factor"])
    if meta["rq"] == "rq5":
        return results["rq5_causal"].get(meta["clustering"])
    return None


def paper_values(cell: str, planner: str) -> tuple[float | None, float | None]:
    """The paper's (F1, silhouette-based clustering score) for a cell and planner, or
    (None, None) when the paper has no such entry (e.g. an RQ2 level other than 0 and 6).
    Level 0 of RQ2 and RQ3 is the paper's F row, RQ1's value. (The transcription keys
    the second ``clust``, as the paper's tables do.)

    >>> paper_values("rq1/mass", "cem")
    (1.0, 0.909)
    >>> paper_values("rq2/mass/R/0", "ppo")
    (1.0, 0.836)
    >>> paper_values("rq4/spinning_friction/size", "cem")
    (0.55, 0.701)
    >>> paper_values("rq3/mass/2", "cem")
    (None, None)
    """
    meta = cell_metadata(cell)
    if meta["rq"] == "rq4":
        table = paper_results()["rq4_multiple_factors"]
        f1 = table.get(f"{planner}_f1", {}).get(meta["factor"], {}).get(meta["secondary"])
        silhouette = table.get(f"{planner}_clust", {}).get(meta["factor"], {}).get(
            meta["secondary"])
        return f1, silhouette
    entry = _paper_entry(cell)
    if entry is None or planner not in entry:
        return None, None
    return entry[planner]["f1"], entry[planner]["clust"]


def paper_range(cell: str) -> list[list[float]] | None:
    """The paper's two groups' ranges ``[[start, end], [start, end]]`` (paper
    orientation) of an RQ1-RQ3 cell of its tables, or None (other levels, RQ4, RQ5:
    the paper gives RQ5's ranges per model, not per clustering).

    >>> paper_range("rq2/gravity/L/0")
    [[-1.0, -4.5], [-8.0, -11.5]]
    """
    if cell_metadata(cell)["rq"] not in ("rq1", "rq2", "rq3"):
        return None
    entry = _paper_entry(cell)
    return None if entry is None else entry["groups"]


def _reversed_in_paper(factor: str) -> bool:
    """Whether the paper writes the factor's ranges high to low (gravity: -1.0 to -11.5)."""
    start, end = paper_results()["factors"][factor]["range"]
    return start > end


def _number(value: float, decimals: int) -> str:
    """The paper's style: at most ``decimals`` decimals, at least one (1.0, 0.1733)."""
    text = f"{value:.{decimals}f}".rstrip("0")
    return text + "0" if text.endswith(".") else text


def format_range_groups(groups: Sequence[Sequence[float]]) -> str:
    """Intervals written side by side as the paper does, with 4 decimals, or more until
    different ends read differently.

    >>> format_range_groups([[0.05, 0.0500229], [0.0500457, 0.0500686]])
    '[0.05,0.05002][0.05005,0.05007]'
    >>> format_range_groups([[-1.0, -4.5], [-8.0, -11.5]])
    '[-1.0,-4.5][-8.0,-11.5]'
    """
    values = sorted({float(v) for interval in groups for v in interval})
    decimals = 4
    while decimals < 12 and len({_number(v, decimals) for v in values}) < len(values):
        decimals += 1
    return "".join(
        "[" + ",".join(_number(float(v), decimals) for v in interval) + "]" for interval in groups
    )


def ranges_agree(ours: Sequence[Sequence[float]], paper: Sequence[Sequence[float]]) -> bool:
    """Whether our intervals round to the paper's: every end within half a unit of the
    last decimal the paper printed (0.1733 covers 0.17325 .. 0.17335).

    >>> ranges_agree([[0.01, 0.173333], [0.336667, 0.5]], [[0.01, 0.1733], [0.3367, 0.5]])
    True
    >>> ranges_agree([[0.01, 0.18], [0.33, 0.5]], [[0.01, 0.1733], [0.3367, 0.5]])
    False
    """
    ours_flat = [float(v) for interval in ours for v in interval]
    paper_flat = [float(v) for interval in paper for v in interval]
    if len(ours_flat) != len(paper_flat):
        return False
    for mine, theirs in zip(ours_flat, paper_flat, strict=True):
        printed = repr(theirs)
        decimals = len(printed.split(".")[1]) if "." in printed and "e" not in printed else 0
        if abs(mine - theirs) > 0.5 * 10.0**-decimals + 1e-12:
            return False
    return True


def _paper_interval(factor: str, interval: Sequence[float]) -> list[float]:
    low, high = float(min(interval)), float(max(interval))
    return [high, low] if _reversed_in_paper(factor) else [low, high]


def range_groups(scenario) -> dict[str, list[list[float]]]:
    """Per factor a scenario sets (in the order its cells name them), its distinct
    intervals over both groups' cells, in paper orientation, in the order they appear
    (group 0 first): for rq1/mass ``{"mass": [[0.01, 0.1733..], [0.3366.., 0.5]]}``."""
    from cc_drake.scenarios import compiled_groups

    found: dict[str, list[list[float]]] = {}
    for cells in compiled_groups(scenario):
        for cell in cells:
            for factor, interval in cell.ranges.items():
                written = _paper_interval(factor, interval)
                if written not in found.setdefault(factor, []):
                    found[factor].append(written)
    return found


def range_text(scenario) -> str:
    """A scenario's Range column as the paper writes it: the intervals of the one factor
    it varies (``[0.01,0.1733][0.3367,0.5]``), or per factor with a prefix when it varies
    several: ``G:[-1.0,-4.5][-8.0,-11.5] L:[0.1,0.28][0.46,0.64][0.82,1.0]`` with the
    paper's letters in RQ5 (its Table 9 writes them), else the factors' names (RQ4:
    ``spinning_friction:[..] gravity:[..]``)."""
    groups = range_groups(scenario)
    if len(groups) == 1:
        return format_range_groups(next(iter(groups.values())))
    short = scenario.name.startswith("rq5/") and all(f in _RANGE_PREFIXES for f in groups)
    return " ".join(f"{_RANGE_PREFIXES[factor] if short else factor}:"
                    f"{format_range_groups(intervals)}" for factor, intervals in groups.items())
