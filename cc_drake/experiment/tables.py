"""The paper's tables from results summaries (:func:`~cc_drake.experiment.results.summarize`).

One Markdown page per research question, rows and columns in the paper's order:

- RQ1, Table 2: per factor its F row; a last row "mean ± std over factors" of the
  clustering score (mean and sample std, ddof 1, over the factors of each cell's mean
  over seeds: the paper's 0.896 ± 0.038 CEM, 0.873 ± 0.045 PPO).
- RQ2, Table 3: per factor F, L (level 6), R (level 6); then every level run; then the
  change of the clustering score from F to each level (:func:`mean_relative_change`).
- RQ3, Table 4: per factor F and G (gap level 4); every level run; the change from F.
- RQ4, Tables 5-8: per column group an F1, a clustering-score and a seeds matrix, main
  factor (row) x secondary factor (column), blank where the paper ran no such pair.
- RQ5, Table 9: C1..C6 with the paper's model and what is clustered.

A table has one column group (:class:`Column`) per planner or results folder: F1,
clustering score and "seeds (degenerate/failed)". An entry reads
``0.98 ± 0.03 (paper 1.00)``: mean ± std over the cell's seeds (ddof 0), the paper's
value for that planner; "—" for a cell not run. A column with ``intervals`` (``cc-drake
report``'s) adds the 95 % interval of each entry and statistic,
``0.98 ± 0.03 [0.93, 1.00] (paper 1.00)``, made as :mod:`cc_drake.experiment.intervals`
says (F1: Clopper-Pearson on the cubes assigned right; clustering score: Student-t over
seeds; the statistics over factors: a bootstrap over seeds). The F row of RQ2/RQ3 is the cell
``rq1/F`` of the run (level 0 of every chain), else a legacy ``rq2/F/L/0``,
``rq2/F/R/0`` or ``rq3/F/0``. Cells the layout has no place for are listed in a last
table, so nothing in a summary goes unshown.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from cc_drake.experiment.intervals import (
    Interval,
    bootstrap_over_seeds,
    f1_interval,
    mean_interval,
)
from cc_drake.experiment.paper import (
    FACTOR_LABELS,
    FACTOR_SHORT_LABELS,
    PAPER_TEXT_SUMMARIES,
    format_range_groups,
    paper_range,
    paper_results,
    paper_values,
)

__all__ = [
    "Column",
    "columns_by_planner",
    "mean_relative_change",
    "mean_std_over_factors",
    "render_tables",
]

FACTORS: tuple[str, ...] = tuple(FACTOR_LABELS)
PLANNER_ORDER: tuple[str, ...] = ("cem", "ppo", "random", "ppo-frozen")
RQ2_TABLE_LEVEL = 6
RQ3_TABLE_LEVEL = 4
TITLES: dict[str, str] = {
    "rq1": "RQ1, full range (the paper's Table 2)",
    "rq2": "RQ2, granularity (the paper's Table 3)",
    "rq3": "RQ3, gap between the groups (the paper's Table 4)",
    "rq4": "RQ4, multiple factors (the paper's Tables 5-8)",
    "rq5": "RQ5, causal models (the paper's Table 9)",
}
SEEDS_HEADER = "seeds (degenerate/failed)"

Row = Mapping[str, Any]


@dataclass(frozen=True)
class Column:
    """One column group: its label ("CEM", or "CEM (folder)" when a planner comes from
    several folders), its planner (for the paper's values), its summary rows by cell, and
    whether its entries show their 95 % intervals (the rows' per-seed values)."""

    label: str
    planner: str
    rows: Mapping[str, Row]
    intervals: bool = False


def columns_by_planner(summary: Sequence[Row], *, suffix: str = "",
                       intervals: bool = False) -> list[Column]:
    """One column per planner of the summary, CEM then PPO then the controls; labels are
    the planner in capitals followed by ``suffix``; ``intervals``: see :class:`Column`."""
    planners = list(dict.fromkeys(row["planner"] for row in summary))
    planners.sort(key=lambda p: PLANNER_ORDER.index(p) if p in PLANNER_ORDER else len(PLANNER_ORDER))
    return [Column(label=f"{planner.upper()}{suffix}", planner=planner,
                   rows={row["cell"]: row for row in summary if row["planner"] == planner},
                   intervals=intervals)
            for planner in planners]


def entry_interval(row: Row, which: str) -> Interval | None:
    """The 95 % interval of a summary row's F1 (``which="f1"``) or clustering score
    (``"silhouette"``), or None when the row has no per-seed values (e.g. a hand-made row).
    F1: Clopper-Pearson on the test cubes assigned right when the row knows the test
    set's group sizes, else Student-t over seeds; clustering score: Student-t."""
    values = row.get("f1_values" if which == "f1" else "silhouette_values")
    if not values:
        return None
    values = [math.nan if v is None else float(v) for v in values]
    if not all(math.isfinite(v) for v in values):
        return None
    counts = row.get("test_counts")
    if which == "f1" and counts:
        try:
            return f1_interval(values, int(counts[0]), int(counts[1]))
        except ValueError as error:
            raise ValueError(f"{row.get('cell')} ({row.get('planner')}): {error}") from None
    return mean_interval(values, bounds=(0.0, 1.0) if which == "f1" else (-1.0, 1.0))


def mean_std_over_factors(values: Sequence[float]) -> tuple[float, float]:
    """Mean and sample standard deviation (ddof 1) of per-factor values, the paper's
    RQ1 statistic.

    >>> mean, std = mean_std_over_factors([0.909, 0.879, 0.949, 0.846, 0.896])
    >>> round(mean, 3), round(std, 3)
    (0.896, 0.038)
    """
    array = np.asarray(values, dtype=float)
    if array.size < 2:
        raise ValueError(f"a mean ± std over factors needs at least 2 factors, got {array.size}")
    return float(array.mean()), float(array.std(ddof=1))


def mean_relative_change(base: Mapping[str, float], changed: Mapping[str, float]
                         ) -> tuple[float | None, list[str], list[str]]:
    """The mean over factors of ``(changed - base) / base`` in percent, the paper's RQ2
    and RQ3 comparison (its Table 3 gives +5.6 % for CEM's chain L).

    Only factors in both mappings count; a factor whose base is not > 0 (a relative
    change of it means nothing) is left out and returned as such.

    Returns:
        (percent or None when no factor counts, factors used, factors left out).

    >>> percent, used, left_out = mean_relative_change({"mass": 0.8, "size": 0.5},
    ...                                                {"mass": 0.88, "size": 0.5})
    >>> round(percent, 6), used, left_out
    (5.0, ['mass', 'size'], [])
    """
    used, left_out, changes = [], [], []
    for factor, value in base.items():
        if factor not in changed:
            continue
        if not (math.isfinite(value) and value > 0 and math.isfinite(changed[factor])):
            left_out.append(factor)
            continue
        used.append(factor)
        changes.append(100.0 * (changed[factor] - value) / value)
    return (float(np.mean(changes)) if changes else None), used, left_out


def _markdown(header: Sequence[str], body: Sequence[Sequence[str]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(cells) + " |" for cells in body]
    return "\n".join(lines) + "\n"


def _paper_text(value: float | None, digits: int) -> str:
    return "(paper —)" if value is None else f"(paper {value:.{digits}f})"


def _entry(row: Row | None, which: str, planner: str, cell: str,
           intervals: bool = False) -> str:
    """"0.98 ± 0.03 (paper 1.00)": F1 with 2 decimals, the clustering score with 3;
    "— (paper 1.00)" for a cell not run; with ``intervals`` the 95 % interval after the
    std (``[—]`` for one seed of a clustering score)."""
    index, key, digits = (0, "f1", 2) if which == "f1" else (1, "silhouette", 3)
    if row is None:
        paper = paper_values(cell, planner)[index]
        return "—" if paper is None else f"— {_paper_text(paper, digits)}"
    text = f"{row[f'{key}_mean']:.{digits}f} ± {row[f'{key}_std']:.{digits}f}"
    interval = entry_interval(row, which) if intervals else None
    if interval is not None:
        text += f" {interval.text(digits)}"
    return f"{text} {_paper_text(row[f'paper_{key}'], digits)}"


def _seeds(row: Row | None) -> str:
    """"3 (1/0)": seeds, of them degenerate / with failed episodes; "?" when unknown."""
    if row is None:
        return "—"

    def known(value: Any) -> str:
        return "?" if value is None else str(value)

    return f"{row['n_seeds']} ({known(row['n_degenerate'])}/{known(row['n_failed_seeds'])})"


def _range(reference: str, picks: Sequence[Row | None]) -> str:
    """Our range (from the cells' scenario.yaml), the paper's beside it where they
    differ; the paper's for a cell not run; "—" when neither is known."""
    groups = paper_range(reference)
    paper = None if groups is None else format_range_groups(groups)
    ours = list(dict.fromkeys(p["range"] for p in picks if p is not None and p.get("range")))
    if not ours:
        return paper or "—"
    text = " / ".join(ours)
    if any(p is not None and p.get("range_matches_paper") is False for p in picks):
        text += f" (paper {paper})"
    return text


@dataclass(frozen=True)
class _Line:
    """A table row: its label cells, the cell naming its paper values and ranges, and
    the summary row each column shows (None: not run)."""

    labels: list[str]
    reference: str
    picks: list[Row | None]


def _score_table(labels: Sequence[str], lines: Sequence[_Line], columns: Sequence[Column],
                 extra: Sequence[Sequence[str]] = ()) -> str:
    """Label columns, range, then per column F1, clustering score, seeds."""
    header = [*labels, "range"]
    for column in columns:
        header += [f"{column.label} F1", f"{column.label} clustering score",
                   f"{column.label} {SEEDS_HEADER}"]
    body = []
    for line in lines:
        cells = [*line.labels, _range(line.reference, line.picks)]
        for column, pick in zip(columns, line.picks, strict=True):
            cells += [_entry(pick, "f1", column.planner, line.reference, column.intervals),
                      _entry(pick, "silhouette", column.planner, line.reference, column.intervals),
                      _seeds(pick)]
        body.append(cells)
    return _markdown(header, [*body, *extra])


def _line(labels: list[str], cell: str, columns: Sequence[Column]) -> _Line:
    return _Line(labels, cell, [column.rows.get(cell) for column in columns])


def _f_cell(column: Column, rq: str, factor: str) -> str | None:
    """The cell of the column that is the F row (level 0) of ``factor``, or None."""
    legacy = ([f"rq2/{factor}/L/0", f"rq2/{factor}/R/0"] if rq == "rq2"
              else [f"rq3/{factor}/0"] if rq == "rq3" else [])
    return next((cell for cell in [f"rq1/{factor}", *legacy] if cell in column.rows), None)


def _f_line(labels: list[str], rq: str, factor: str, columns: Sequence[Column]) -> _Line:
    cells = [_f_cell(column, rq, factor) for column in columns]
    return _Line(labels, f"rq1/{factor}",
                 [None if cell is None else column.rows[cell]
                  for column, cell in zip(columns, cells, strict=True)])


def _caption(rq: str, columns: Sequence[Column]) -> str:
    labels = ", ".join(column.label for column in columns)
    return (
        f"# {TITLES[rq]}\n\n"
        f"{labels}: test-set F1 and clustering score (the silhouette S of the test set "
        "under q_M's assignment) of each cell's best plan, mean ± std over the cell's seeds "
        "(std with ddof 0); the paper's value in brackets; \"—\": not run. "
        f"{SEEDS_HEADER}: the cell's seeds, of them those whose test clustering was "
        "degenerate (scored F1 = 0, S = −1, kept in the mean) and those with failed "
        "episodes (\"?\": the folder does not say). Range: the two groups' ranges as the "
        "paper writes them: ours, from the cells' scenario.yaml (the paper's in brackets "
        "where they differ), or the paper's where we have none.\n\n"
        + (_INTERVAL_NOTE if any(column.intervals for column in columns) else "")
    )


_INTERVAL_NOTE = (
    "In brackets after the std: the 95 % interval. F1: the exact Clopper-Pearson "
    "interval of the share of test cubes assigned to their true group, pooled over the "
    "cell's seeds (each seed's misassigned cubes recovered from its F1 and the test "
    "set's group sizes; a degenerate seed counts every cube wrong); for equal groups "
    "with errors split evenly F1 equals that share. Clustering score: the Student-t "
    "interval of the mean over seeds, clipped to [−1, 1] (\"[—]\": one seed). The "
    "statistics over factors: a percentile bootstrap over seeds (10 000 resamples, each "
    "cell's seeds resampled independently); a cell of one seed adds no spread to it.\n\n"
)


def _rq1(columns: Sequence[Column]) -> tuple[str, set[str]]:
    lines = [_line([FACTOR_LABELS[f], "F"], f"rq1/{f}", columns) for f in FACTORS]
    mean_row = ["mean ± std over factors", "", ""]
    for column in columns:
        mean_row += ["", _factor_mean_text(column), ""]
    return _score_table(["causal factor", ""], lines, columns, [mean_row]), _placed(lines)


def _factor_mean_text(column: Column) -> str:
    values = [column.rows[f"rq1/{f}"]["silhouette_mean"] for f in FACTORS if f"rq1/{f}" in column.rows]
    paper = PAPER_TEXT_SUMMARIES["rq1_silhouette_mean_std"].get(column.planner)
    paper_text = "(paper —)" if paper is None else f"(paper {paper[0]:.3f} ± {paper[1]:.3f})"
    if not values:
        return f"— {paper_text}"
    if len(values) == 1:
        return f"{values[0]:.3f} (1 factor: no std) {paper_text}"
    mean, std = mean_std_over_factors(values)
    over = "" if len(values) == len(FACTORS) else f" over {len(values)} factors"
    interval = _over_factors_interval(column) if column.intervals else None
    bracket = "" if interval is None else f" {interval.text(3)}"
    return f"{mean:.3f} ± {std:.3f}{bracket}{over} {paper_text}"


def _seed_values(row: Row) -> list[float] | None:
    values = row.get("silhouette_values")
    if not values or any(v is None or not math.isfinite(float(v)) for v in values):
        return None
    return [float(v) for v in values]


def _over_factors_interval(column: Column) -> Interval | None:
    """The bootstrap interval of the mean over factors of the cells' clustering scores."""
    cells = {f: _seed_values(column.rows[f"rq1/{f}"]) for f in FACTORS
             if f"rq1/{f}" in column.rows}
    if not cells or any(values is None for values in cells.values()):
        return None
    return bootstrap_over_seeds(cells, lambda means: float(np.mean(list(means.values()))))


def change_interval(column: Column, rq: str, cell_of: Callable[[str], str]) -> Interval | None:
    """The mean relative change of S from F over factors (:func:`mean_relative_change`)
    with its bootstrap-over-seeds interval, or None without per-seed values or factors."""
    cells: dict[str, list[float]] = {}
    for factor in FACTORS:
        f_cell = _f_cell(column, rq, factor)
        if f_cell is None or cell_of(factor) not in column.rows:
            continue
        base, changed = _seed_values(column.rows[f_cell]), _seed_values(
            column.rows[cell_of(factor)])
        if base is None or changed is None:
            return None
        cells[f"F {factor}"], cells[f"level {factor}"] = base, changed
    if not cells:
        return None

    def statistic(means: Mapping[str, float]) -> float | None:
        factors = [key.removeprefix("F ") for key in means if key.startswith("F ")]
        return mean_relative_change({f: means[f"F {f}"] for f in factors},
                                    {f: means[f"level {f}"] for f in factors})[0]

    try:
        return bootstrap_over_seeds(cells, statistic)
    except ValueError:  # no factor with S_F > 0
        return None


def _placed(lines: Sequence[_Line]) -> set[str]:
    return {pick["cell"] for line in lines for pick in line.picks if pick is not None}


def _any(columns: Sequence[Column], cell: str) -> bool:
    return any(cell in column.rows for column in columns)


def _change_text(column: Column, rq: str, cell_of: Callable[[str], str],
                 paper: float | None) -> str:
    base, changed = {}, {}
    for factor in FACTORS:
        f_cell = _f_cell(column, rq, factor)
        if f_cell is not None and cell_of(factor) in column.rows:
            base[factor] = column.rows[f_cell]["silhouette_mean"]
            changed[factor] = column.rows[cell_of(factor)]["silhouette_mean"]
    percent, used, left_out = mean_relative_change(base, changed)
    paper_text = "" if paper is None else f" (paper {paper:+.1f} %)"
    interval = change_interval(column, rq, cell_of) if column.intervals else None
    if percent is None:
        text = "—"
    else:
        bracket = ("" if interval is None or interval.low is None else
                   f" [{interval.low:+.1f}, {interval.high:+.1f}]")
        text = (f"{percent:+.1f} %{bracket} over {len(used)} "
                f"factor{'s' if len(used) != 1 else ''}")
    if left_out:
        text += f"; left out (S_F ≤ 0): {', '.join(left_out)}"
    return text + paper_text


_CHANGE_NOTE = (
    "Per factor the relative change "
    "(S_level − S_F) / S_F of the cells' clustering scores (each the mean over its seeds), "
    "then the mean over the factors run at both F and that level, in %; factors whose "
    "S_F is not > 0 are left out and named. This is the paper's statistic: computed from "
    "its table it gives the numbers of its text, {paper}.\n\n"
)


def _rq2(columns: Sequence[Column]) -> tuple[str, set[str]]:
    main = []
    for factor in FACTORS:
        main.append(_f_line([FACTOR_LABELS[factor], "F"], "rq2", factor, columns))
        main += [_line(["", chain], f"rq2/{factor}/{chain}/{RQ2_TABLE_LEVEL}", columns)
                 for chain in ("L", "R")]
    levels = []
    for factor in FACTORS:
        if _any(columns, f"rq1/{factor}"):
            levels.append(_line([FACTOR_LABELS[factor], "F", "0"], f"rq1/{factor}", columns))
        levels += [_line([FACTOR_LABELS[factor], chain, str(level)],
                         f"rq2/{factor}/{chain}/{level}", columns)
                   for chain in ("L", "R") for level in range(RQ2_TABLE_LEVEL + 1)
                   if _any(columns, f"rq2/{factor}/{chain}/{level}")]
    paper = PAPER_TEXT_SUMMARIES["rq2_silhouette_change_percent"]
    changes = []
    for chain in ("L", "R"):
        for level in range(1, RQ2_TABLE_LEVEL + 1):
            if not any(_any(columns, f"rq2/{f}/{chain}/{level}") for f in FACTORS):
                continue
            changes.append([chain, str(level)] + [_change_text(
                column, "rq2", lambda f, c=chain, k=level: f"rq2/{f}/{c}/{k}",
                paper.get(column.planner, {}).get(chain) if level == RQ2_TABLE_LEVEL else None)
                for column in columns])
    text = (
        "F: the full range (level 0 of both chains); L, R: level 6 of the chains that "
        "refine the left and the right group.\n\n"
        + _score_table(["causal factor", ""], main, columns)
        + "\n## Every level run\n\n"
        + _score_table(["causal factor", "chain", "level"], levels, columns)
        + _change_section(changes, columns, "CEM +5.6 % (L), +6.7 % (R); PPO +12.0 %, +14.4 %",
                          ["chain", "level"])
    )
    return text, _placed(main) | _placed(levels)


def _change_section(changes: Sequence[Sequence[str]], columns: Sequence[Column], paper: str,
                    labels: Sequence[str]) -> str:
    if not changes:
        return ""
    return ("\n## Change of the clustering score from F\n\n" + _CHANGE_NOTE.format(paper=paper)
            + _markdown([*labels, *(column.label for column in columns)], changes))


def _rq3(columns: Sequence[Column]) -> tuple[str, set[str]]:
    main = []
    for factor in FACTORS:
        main.append(_f_line([FACTOR_LABELS[factor], "F"], "rq3", factor, columns))
        main.append(_line(["", "G"], f"rq3/{factor}/{RQ3_TABLE_LEVEL}", columns))
    levels = []
    for factor in FACTORS:
        if _any(columns, f"rq1/{factor}"):
            levels.append(_line([FACTOR_LABELS[factor], "F (0)"], f"rq1/{factor}", columns))
        levels += [_line([FACTOR_LABELS[factor], str(level)], f"rq3/{factor}/{level}", columns)
                   for level in range(RQ3_TABLE_LEVEL + 1)
                   if _any(columns, f"rq3/{factor}/{level}")]
    paper = PAPER_TEXT_SUMMARIES["rq3_silhouette_change_percent"]
    changes = [[str(level)] + [_change_text(
        column, "rq3", lambda f, k=level: f"rq3/{f}/{k}",
        paper.get(column.planner) if level == RQ3_TABLE_LEVEL else None) for column in columns]
        for level in range(1, RQ3_TABLE_LEVEL + 1)
        if any(_any(columns, f"rq3/{f}/{level}") for f in FACTORS)]
    text = (
        "F: the full range (gap level 0, a gap as wide as each group); G: the shortest "
        "gap, level 4 (4.2 % of a group's width).\n\n"
        + _score_table(["causal factor", ""], main, columns)
        + "\n## Every level run\n\n"
        + _score_table(["causal factor", "level"], levels, columns)
        + _change_section(changes, columns, "CEM −24.4 %, PPO −25.3 % at level 4",
                          ["level"])
    )
    return text, _placed(main) | _placed(levels)


def _rq4(columns: Sequence[Column]) -> tuple[str, set[str]]:
    numbers = {"cem": (5, 6), "ppo": (7, 8)}
    paper = paper_results()["rq4_multiple_factors"]
    header = ["main \\ secondary", *(FACTOR_SHORT_LABELS[f] for f in FACTORS)]
    parts, placed = [], set()
    for column in columns:
        def entry(main: str, secondary: str, which: str, column=column) -> str:
            cell = f"rq4/{main}/{secondary}"
            row = column.rows.get(cell)
            in_paper = secondary in paper.get("cem_f1", {}).get(main, {})
            if row is None and not in_paper:
                return ""  # the paper's blanks: the diagonal and the mass/gravity pairs
            return _seeds(row) if which == "seeds" else _entry(row, which, column.planner, cell,
                                                                 column.intervals)

        tables = numbers.get(column.planner)
        for which, name, number in (("f1", "F1", tables and tables[0]),
                                    ("silhouette", "clustering score", tables and tables[1]),
                                    ("seeds", SEEDS_HEADER, None)):
            where = f" (the paper's Table {number})" if number else ""
            body = [[FACTOR_SHORT_LABELS[main]] + [entry(main, s, which) for s in FACTORS]
                    for main in FACTORS]
            parts.append(f"## {column.label}: {name}{where}\n\n" + _markdown(header, body))
        placed |= {cell for cell in column.rows if cell.startswith("rq4/")}
    ranges = {}
    for column in columns:
        for cell, row in column.rows.items():
            if cell in placed and row.get("range"):
                ranges.setdefault(cell, row["range"])
    notes = "".join(f"- {cell.removeprefix('rq4/')}: {text}\n" for cell, text in ranges.items())
    text = ("Rows: the main factor, whose two ranges make the groups; columns: the "
            "secondary factor, drawn from its own two ranges in each group.\n\n"
            + "\n".join(parts)
            + (f"\nRanges of the cells run (main, then secondary):\n\n{notes}" if notes else ""))
    return text, placed


def _rq5(columns: Sequence[Column]) -> tuple[str, set[str]]:
    causal = paper_results()["rq5_causal"]
    lines = []
    for clustering in ("C1", "C2", "C3", "C4", "C5", "C6"):
        model = causal[clustering]["model"].replace("->", "→")
        label = f"{clustering} {model}, cluster {causal[clustering]['cluster']}"
        lines.append(_line([label], f"rq5/{clustering}", columns))
    return _score_table(["causal factors"], lines, columns), _placed(lines)


_LAYOUTS: dict[str, Callable[[Sequence[Column]], tuple[str, set[str]]]] = {
    "rq1": _rq1, "rq2": _rq2, "rq3": _rq3, "rq4": _rq4, "rq5": _rq5,
}


def _others(columns: Sequence[Column], placed: set[str]) -> str:
    cells = [cell for column in columns for cell in column.rows if cell not in placed]
    cells = list(dict.fromkeys(cells))
    if not cells:
        return ""
    lines = [_line([f"`{cell}`"], cell, columns) for cell in cells]
    return ("\n## Other cells (not in this research question's table)\n\n"
            + _score_table(["cell"], lines, columns))


def render_tables(rq: str, columns: Sequence[Column]) -> str:
    """The Markdown page of ``rq``'s table(s), one column group per :class:`Column`
    (see the module docstring for each layout). Headings start at "#".

    Raises:
        ValueError: an unknown rq, or no column with a row.
    """
    if rq not in _LAYOUTS:
        raise ValueError(f"rq {rq!r} is unknown; tables exist for {', '.join(_LAYOUTS)}")
    columns = [column for column in columns if column.rows]
    if not columns:
        raise ValueError(f"{rq}: no results to tabulate (no column has a finished cell)")
    body, placed = _LAYOUTS[rq](columns)
    return _caption(rq, columns) + body + _others(columns, placed)
