"""Designs compared on the same cubes: each evaluated identifier's error per factor, and
its paired difference from a baseline's (``cc-drake identify compare``).

Every ``identify evaluate`` draws its held-out cubes with the same seed, whatever the
design or budget (:func:`cc_drake.identify.evaluate.heldout_values`), and a recording's
cubes are its factor sets, so two evaluated folders can be compared cube by cube: per
factor, the absolute error of the posterior mean as a fraction of the factor's range,
``e = |mean - true| / range``, and per cube the difference ``e_design - e_baseline``.
The mean difference gets a 95 % interval (normal, from the paired differences' standard
error); a difference is *resolved* when that interval excludes zero.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

from cc_drake.factors import FACTOR_NAMES, FACTOR_RANGES

__all__ = ["compare_designs", "format_comparison", "read_errors"]

Z95 = 1.959963984540054


def read_errors(folder) -> dict[str, dict[str, np.ndarray]]:
    """{set: {factor: (cubes,) errors as fractions of the range}} of an evaluated
    identifier folder (``evaluation/per_cube.csv``; NaN for a cube whose push failed)."""
    path = Path(folder) / "evaluation" / "per_cube.csv"
    try:
        with open(path, newline="", encoding="utf-8") as file:
            rows = list(csv.DictReader(file))
    except OSError as error:
        raise ValueError(f"{path}: not readable ({error.strerror or error}); run "
                         f"`cc-drake identify evaluate {folder}` first") from None
    out: dict[str, dict[str, list[float]]] = {}
    for row in rows:
        errors = out.setdefault(row["set"], {name: [] for name in FACTOR_NAMES})
        for name in FACTOR_NAMES:
            low, high = FACTOR_RANGES[name]
            try:
                error = abs(float(row[f"{name}_mean"]) - float(row[f"{name}_true"]))
            except (KeyError, ValueError):
                raise ValueError(f"{path}: not a per-cube table (column {name}_mean or "
                                 f"{name}_true missing or not a number)") from None
            errors[name].append(error / (high - low))
    return {s: {n: np.asarray(v) for n, v in f.items()} for s, f in out.items()}


def _paired(errors: np.ndarray, baseline: np.ndarray) -> dict:
    both = np.isfinite(errors) & np.isfinite(baseline)
    differences = errors[both] - baseline[both]
    n = len(differences)
    mean = float(differences.mean()) if n else math.nan
    se = float(differences.std(ddof=1) / math.sqrt(n)) if n > 1 else math.nan
    low, high = mean - Z95 * se, mean + Z95 * se
    resolved = bool(n > 1 and (high < 0 or low > 0))
    verdict = ("better" if high < 0 else "worse") if resolved else "not resolved"
    return {"cubes": n, "difference": mean, "interval95": [low, high], "verdict": verdict}


def compare_designs(folders: dict[str, str | Path], baseline: str) -> dict:
    """Per set (``heldout``, ``recording``) and factor: each folder's mean error (and its
    standard error) and, for every folder but ``baseline``, the paired difference from
    the baseline's. folders: {label: evaluated identifier folder}."""
    if baseline not in folders:
        raise ValueError(f"baseline {baseline!r} is not one of the folders {list(folders)}")
    errors = {label: read_errors(folder) for label, folder in folders.items()}
    result: dict = {"baseline": baseline, "folders": {k: str(v) for k, v in folders.items()},
                    "sets": {}}
    for set_name in errors[baseline]:
        labels = [label for label in folders if set_name in errors[label]]
        rows = []
        for name in FACTOR_NAMES:
            reference = errors[baseline][set_name][name]
            row = {"factor": name, "designs": {}}
            for label in labels:
                values = errors[label][set_name][name]
                if len(values) != len(reference):
                    raise ValueError(f"{folders[label]} has {len(values)} {set_name} cubes and "
                                     f"{folders[baseline]} {len(reference)}: evaluate both on "
                                     "the same cubes (the same --cubes and recording)")
                finite = values[np.isfinite(values)]
                entry = {"error": float(finite.mean()),
                         "se": float(finite.std(ddof=1) / math.sqrt(len(finite)))}
                if label != baseline:
                    entry["versus_baseline"] = _paired(values, reference)
                row["designs"][label] = entry
            rows.append(row)
        result["sets"][set_name] = {"designs": labels, "rows": rows}
    return result


def format_comparison(result: dict) -> str:
    """The comparison as Markdown tables, one per set."""
    lines = []
    for set_name, table in result["sets"].items():
        labels = table["designs"]
        lines += [f"## {set_name} cubes: error / range, mean ± se; paired difference from "
                  f"{result['baseline']} [95 % interval]", ""]
        lines.append("| factor | " + " | ".join(labels) + " |")
        lines.append("|---|" + "---|" * len(labels))
        for row in table["rows"]:
            cells = []
            for label in labels:
                entry = row["designs"][label]
                cell = f"{entry['error']:.3f} ± {entry['se']:.3f}"
                if "versus_baseline" in entry:
                    paired = entry["versus_baseline"]
                    low, high = paired["interval95"]
                    cell += (f"; {paired['difference']:+.3f} [{low:+.3f}, {high:+.3f}] "
                             f"{paired['verdict']}")
                cells.append(cell)
            lines.append(f"| {row['factor']} | " + " | ".join(cells) + " |")
        lines.append("")
    return "\n".join(lines)

