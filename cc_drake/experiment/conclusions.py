"""The paper's conclusions, tested on results folders: our estimate, its 95 % interval,
a verdict, and how many seeds would settle what is not settled.

Each conclusion is a claim the paper's text draws from its tables, made testable:

=====================  ==================================================  ==============
key                    claim (the paper)                                   statistic
=====================  ==================================================  ==============
rq1_f1                 at the full range every factor is identified        F1 per factor
ppo_vs_cem             PPO gives better clustering scores than CEM         paired S diff.
rq2_f1                 F1 stays 1.00 at the finest granularity (level 6)   F1 per cell
rq2_s_rises            S rises from F to level 6 (+5.6 %, +6.7 %; PPO      change of S
                       +12.0 %, +14.4 %)
rq3_s_falls            S falls by about a quarter at the smallest gap      change of S
                       (−24.4 %, PPO −25.3 %)
rq4_spin_main          spinning friction as the main factor is not          F1 per pair
                       identified whatever the secondary (F1 0.55-0.75)
rq4_size_main          size is identified whatever the secondary (1.00)    F1 per pair
rq5_identified         the causal models' clusterings are identified       F1 per C1-C6
                       (F1 0.95-1.00)
spin_hardest           spinning friction is the hardest factor (RQ3, RQ4)  share right
=====================  ==================================================  ==============

Verdicts, from the 95 % intervals (:mod:`cc_drake.experiment.intervals`):

- "F1 ≥ 0.9" claims (identified): supported when every cell's interval lies above 0.9,
  contradicted when one lies below it, else not resolved;
  "not identified" the reverse.
- Sign claims (a difference, a change): supported when the interval excludes 0 on the
  paper's side, contradicted when on the other side, else not resolved. A magnitude the
  paper gives is reported as inside or outside our interval.
- Seeds to resolve, for what is not resolved: the seeds per cell at which the interval,
  shrinking as 1/√n around the same estimate (or, for F1, the Clopper-Pearson bound at
  the same share of cubes right), would exclude the threshold; "—" when the estimate
  sits on the threshold's wrong side or more than 100 seeds would be needed.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from cc_drake.experiment.intervals import (
    Interval,
    bootstrap_over_seeds,
    clopper_pearson,
    confusion_from_f1,
    paired_difference,
)
from cc_drake.experiment.paper import (
    FACTOR_LABELS,
    PAPER_TEXT_SUMMARIES,
    paper_results,
)
from cc_drake.experiment.tables import mean_relative_change

__all__ = ["Conclusion", "Runs", "conclusions", "conclusions_markdown"]

FACTORS: tuple[str, ...] = tuple(FACTOR_LABELS)
THRESHOLD = 0.9
"""The F1 above which a factor counts as identified (the project's target)."""
MAX_SEEDS = 100
SUPPORTED, CONTRADICTED, NOT_RESOLVED, NO_DATA = (
    "supported", "contradicted", "not resolved", "not run")


@dataclass(frozen=True)
class Conclusion:
    """One row of the conclusions table."""

    key: str
    claim: str
    estimate: str
    verdict: str
    seeds: str
    source: str


class Runs:
    """Per research question and planner, per cell, per seed: (F1, S), and per cell the
    test set's group sizes; built from :class:`cc_drake.viz.results.ResultsFolder`
    objects (the first folder of a research question and planner counts; the others
    are named in :attr:`skipped`)."""

    def __init__(self, folders: Sequence[Any]):
        self.values: dict[tuple[str, str], dict[str, dict[int, tuple[float, float]]]] = {}
        self.counts: dict[str, tuple[int, int]] = {}
        self.folders: dict[tuple[str, str], str] = {}
        self.skipped: list[str] = []
        for folder in folders:
            key = (folder.rq, folder.planner)
            if key in self.values:
                self.skipped.append(str(folder.path))
                continue
            self.folders[key] = str(folder.path)
            cells = self.values.setdefault(key, {})
            for row in folder.rows:
                f1, s = row["f1"], row["silhouette"]
                if f1 is None or s is None:
                    continue
                cells.setdefault(row["cell"], {})[int(row["seed"])] = (float(f1), float(s))
            for cell, scenario in folder.scenarios.items():
                self.counts.setdefault(cell, tuple(int(n) for n in scenario.objects.test))

    def cells(self, rq: str, planner: str) -> dict[str, dict[int, tuple[float, float]]]:
        """cell -> seed -> (F1, S) of a research question's folder ({} if none)."""
        return self.values.get((rq, planner), {})

    def cell(self, rq: str, planner: str, cell: str) -> dict[int, tuple[float, float]]:
        return self.cells(rq, planner).get(cell, {})

    def source(self, *keys: tuple[str, str]) -> str:
        names = [self.folders[key].rstrip("/").rsplit("/", 1)[-1] for key in keys
                 if key in self.folders]
        return ", ".join(f"`{name}`" for name in dict.fromkeys(names)) or "—"


def _right(runs: Runs, cell: str, seeds: Mapping[int, tuple[float, float]]) -> tuple[int, int]:
    """(cubes assigned right, cubes) of a cell's seeds (F1 -> confusion, module doc)."""
    n0, n1 = runs.counts.get(cell, (10, 10))
    right = 0
    for f1, _ in seeds.values():
        tp, fp = confusion_from_f1(f1, n0, n1)
        right += tp + n0 - fp
    return right, len(seeds) * (n0 + n1)


def _seeds_for_bound(right: int, cubes: int, seeds: int, *, above: bool) -> str:
    """Seeds per cell at which the Clopper-Pearson interval at the same share right would
    lie above (``above``) or below the threshold; "—" if never within MAX_SEEDS."""
    share, per_seed = right / cubes, cubes // seeds
    if (share <= THRESHOLD) if above else (share >= THRESHOLD):
        return "—"
    for n in range(seeds + 1, MAX_SEEDS + 1):
        low, high = clopper_pearson(round(share * per_seed * n), per_seed * n)
        if (low > THRESHOLD) if above else (high < THRESHOLD):
            return str(n)
    return "—"


def _identified(runs: Runs, planner_cells: Sequence[tuple[str, str, str]], *,
                identified: bool) -> tuple[str, str, str]:
    """(estimate text, verdict, seeds) of "every cell has F1 ≥ 0.9" (``identified``) or
    "every cell has F1 < 0.9" over (rq, planner, cell) triples."""
    parts, resolved, against, needs = [], 0, 0, []
    for rq, planner, cell in planner_cells:
        seeds = runs.cell(rq, planner, cell)
        if not seeds:
            continue
        right, cubes = _right(runs, cell, seeds)
        low, high = clopper_pearson(right, cubes)
        parts.append((low, high, planner, cell, right, cubes, len(seeds)))
        if (low > THRESHOLD) if identified else (high < THRESHOLD):
            resolved += 1
        elif (high < THRESHOLD) if identified else (low > THRESHOLD):
            against += 1
        else:
            needs.append(_seeds_for_bound(right, cubes, len(seeds), above=identified))
    if not parts:
        return "—", NO_DATA, "—"
    worst = min(parts) if identified else max(parts, key=lambda p: p[1])
    low, high, planner, cell, right, cubes, _ = worst
    text = (f"{resolved} of {len(parts)} cells with the interval {'above' if identified else 'below'} "
            f"0.9; {'lowest' if identified else 'highest'}: {planner.upper()} `{cell}` "
            f"{right}/{cubes} cubes right [{low:.2f}, {high:.2f}]")
    if against:
        return text, CONTRADICTED, "—"
    if resolved == len(parts):
        return text, SUPPORTED, "—"
    numbers = [int(n) for n in needs if n != "—"]
    seeds = "—" if "—" in needs or not numbers else str(max(numbers))
    return text, NOT_RESOLVED, seeds


def _sign_verdict(interval: Interval, positive: bool) -> str:
    if interval.low is None:
        return NOT_RESOLVED
    if (interval.low > 0) if positive else (interval.high < 0):
        return SUPPORTED
    if (interval.high < 0) if positive else (interval.low > 0):
        return CONTRADICTED
    return NOT_RESOLVED


def _seeds_to_exclude_zero(interval: Interval, seeds: int) -> str:
    """Seeds per cell at which the same estimate's interval (half-width ∝ 1/√n) would
    exclude 0; "—" without an interval, a zero estimate or beyond MAX_SEEDS."""
    if interval.low is None or interval.estimate == 0:
        return "—"
    half = (interval.high - interval.low) / 2
    n = math.ceil(seeds * (half / abs(interval.estimate)) ** 2)
    return str(max(n, seeds + 1)) if n <= MAX_SEEDS else "—"


def _ppo_vs_cem(runs: Runs) -> Conclusion:
    pairs_cem, pairs_ppo, seeds = [], [], []
    for rq in ("rq1", "rq2", "rq3", "rq4", "rq5"):
        cem, ppo = runs.cells(rq, "cem"), runs.cells(rq, "ppo")
        for cell in cem.keys() & ppo.keys():
            if cell.startswith("rq1/") and rq != "rq1":
                continue  # the F rows copied into RQ2/RQ3 folders: counted once, in RQ1
            common = sorted(cem[cell].keys() & ppo[cell].keys())
            pairs_cem += [cem[cell][s][1] for s in common]
            pairs_ppo += [ppo[cell][s][1] for s in common]
            seeds.append(len(common))
    claim = ("PPO's clustering scores are better than CEM's (RQ2, RQ5, the conclusions; "
             "RQ1: \"essentially equivalent\")")
    source = runs.source(*[(rq, p) for rq in ("rq1", "rq2", "rq5") for p in ("cem", "ppo")])
    if len(pairs_cem) < 2:
        return Conclusion("ppo_vs_cem", claim, "—", NO_DATA, "—", source)
    interval, p = paired_difference(pairs_cem, pairs_ppo)
    text = (f"S(PPO) − S(CEM) {interval.estimate:+.3f} {interval.text(3)} over "
            f"{interval.n} cell × seed pairs in {len(seeds)} cells (paired t, p = {p:.2f})")
    verdict = _sign_verdict(interval, positive=True)
    needed = "—" if verdict != NOT_RESOLVED else _seeds_to_exclude_zero(
        interval, round(float(np.mean(seeds))))
    return Conclusion("ppo_vs_cem", claim, text, verdict, needed, source)


def _change(runs: Runs, rq: str, planner: str, level_cell, paper: float | None,
            positive: bool, key: str, claim: str) -> Conclusion:
    cells: dict[str, list[float]] = {}
    for factor in FACTORS:
        base = runs.cell(rq, planner, f"rq1/{factor}")
        changed = runs.cell(rq, planner, level_cell(factor))
        if base and changed:
            cells[f"F {factor}"] = [s for _, s in base.values()]
            cells[f"level {factor}"] = [s for _, s in changed.values()]
    source = runs.source((rq, planner))
    if not cells:
        return Conclusion(key, claim, "—", NO_DATA, "—", source)

    def statistic(means):
        factors = [k.removeprefix("F ") for k in means if k.startswith("F ")]
        return mean_relative_change({f: means[f"F {f}"] for f in factors},
                                    {f: means[f"level {f}"] for f in factors})[0]

    interval = bootstrap_over_seeds(cells, statistic)
    factors = len(cells) // 2
    seeds = min(len(v) for v in cells.values())
    bracket = ("[—]" if interval.low is None
               else f"[{interval.low:+.1f}, {interval.high:+.1f}]")
    text = f"{interval.estimate:+.1f} % {bracket} over {factors} factors"
    if paper is not None and interval.low is not None:
        inside = interval.low <= paper <= interval.high
        text += f"; the paper's {paper:+.1f} % is {'inside' if inside else 'outside'} it"
    text += f" (fewest seeds in a cell: {seeds})"
    verdict = _sign_verdict(interval, positive)
    needed = (_seeds_to_exclude_zero(interval, seeds) if verdict == NOT_RESOLVED
              and interval.low is not None else "2" if interval.low is None else "—")
    return Conclusion(key, claim, text, verdict, needed, source)


def _share_difference(runs: Runs, triples_a, triples_b) -> tuple[Interval, int] | None:
    """Share of cubes right in cells ``a`` minus in cells ``b`` with Newcombe's
    (Wilson-score) interval for a difference of proportions, and the fewest seeds."""
    def pooled(triples):
        right = cubes = 0
        seeds = []
        for rq, planner, cell in triples:
            values = runs.cell(rq, planner, cell)
            if values:
                r, c = _right(runs, cell, values)
                right, cubes = right + r, cubes + c
                seeds.append(len(values))
        return right, cubes, seeds

    (ra, na, sa), (rb, nb, sb) = pooled(triples_a), pooled(triples_b)
    if not na or not nb:
        return None
    pa, pb = ra / na, rb / nb
    (la, ua), (lb, ub) = _wilson(ra, na), _wilson(rb, nb)
    d = pa - pb
    low = d - math.sqrt((pa - la) ** 2 + (ub - pb) ** 2)
    high = d + math.sqrt((ua - pa) ** 2 + (pb - lb) ** 2)
    return Interval(d, low, high, "Newcombe (Wilson score)", na + nb), min(sa + sb)


def _wilson(right: int, n: int, z: float = 1.959964) -> tuple[float, float]:
    p = right / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return centre - half, centre + half


def _spin_hardest(runs: Runs) -> Conclusion:
    claim = ("spinning friction is the hardest factor: the lowest F1 at the smallest gap "
             "(RQ3, with mass) and as the main factor of RQ4")
    spin, others = [], []
    for planner in ("cem", "ppo"):
        for factor in FACTORS:
            target = spin if factor == "spinning_friction" else others
            target.append(("rq3", planner, f"rq3/{factor}/4"))
            target += [("rq4", planner, f"rq4/{factor}/{s}") for s in FACTORS]
    source = runs.source(*[(rq, p) for rq in ("rq3", "rq4") for p in ("cem", "ppo")])
    found = _share_difference(runs, spin, others)
    if found is None:
        return Conclusion("spin_hardest", claim, "—", NO_DATA, "—", source)
    interval, seeds = found
    text = (f"share of test cubes right, spinning friction minus the other factors, over "
            f"RQ3 level 4 and RQ4: {interval.estimate:+.2f} {interval.text(2)}")
    verdict = _sign_verdict(interval, positive=False)
    needed = "—" if verdict != NOT_RESOLVED else _seeds_to_exclude_zero(interval, seeds)
    return Conclusion("spin_hardest", claim, text, verdict, needed, source)


def _f1_row(runs: Runs, key: str, claim: str, triples, identified: bool,
            keys: Sequence[tuple[str, str]]) -> Conclusion:
    text, verdict, seeds = _identified(runs, triples, identified=identified)
    return Conclusion(key, claim, text, verdict, seeds, runs.source(*keys))


def conclusions(folders: Sequence[Any]) -> list[Conclusion]:
    """Every conclusion of the module doc, from results folders
    (:class:`cc_drake.viz.results.ResultsFolder`), in the table's order."""
    runs = Runs(folders)
    planners = ("cem", "ppo")
    rows = [_f1_row(
        runs, "rq1_f1", "at the full range every factor is identified (F1 1.00, both "
        "planners)", [("rq1", p, f"rq1/{f}") for p in planners for f in FACTORS],
        True, [("rq1", p) for p in planners])]
    rows.append(_ppo_vs_cem(runs))
    rows.append(_f1_row(
        runs, "rq2_f1", "F1 stays 1.00 at the finest granularity (level 6, both chains)",
        [("rq2", p, f"rq2/{f}/{c}/6") for p in planners for f in FACTORS for c in "LR"],
        True, [("rq2", p) for p in planners]))
    paper2 = PAPER_TEXT_SUMMARIES["rq2_silhouette_change_percent"]
    for planner in planners:
        for chain in "LR":
            rows.append(_change(
                runs, "rq2", planner, lambda f, c=chain: f"rq2/{f}/{c}/6",
                paper2[planner][chain], True, f"rq2_s_rises_{planner}_{chain}",
                f"S rises from F to level 6, {planner.upper()} chain {chain} "
                f"(paper {paper2[planner][chain]:+.1f} %)"))
    paper3 = PAPER_TEXT_SUMMARIES["rq3_silhouette_change_percent"]
    for planner in planners:
        rows.append(_change(
            runs, "rq3", planner, lambda f: f"rq3/{f}/4", paper3[planner], False,
            f"rq3_s_falls_{planner}", f"S falls from F to the smallest gap (level 4), "
            f"{planner.upper()} (paper {paper3[planner]:+.1f} %)"))
    paper4 = paper_results()["rq4_multiple_factors"]["cem_f1"]
    rows.append(_f1_row(
        runs, "rq4_spin_main", "spinning friction as the main factor is not identified "
        "with any secondary factor (paper CEM F1 0.55-0.75)",
        [("rq4", p, f"rq4/spinning_friction/{s}") for p in planners
         for s in paper4["spinning_friction"]], False, [("rq4", p) for p in planners]))
    rows.append(_f1_row(
        runs, "rq4_size_main", "size is identified whatever the secondary factor "
        "(paper F1 1.00)", [("rq4", p, f"rq4/size/{s}") for p in planners
                            for s in paper4["size"]], True, [("rq4", p) for p in planners]))
    rows.append(_f1_row(
        runs, "rq5_identified", "the causal models' clusterings C1-C6 are identified "
        "(paper F1 0.95-1.00)", [("rq5", p, f"rq5/C{i}") for p in planners
                                 for i in range(1, 7)], True, [("rq5", p) for p in planners]))
    rows.append(_spin_hardest(runs))
    return rows


CRITERIA = (
    "How each verdict is made: an F1 claim (\"identified\") is supported when every "
    "cell's 95 % interval of the share of test cubes assigned right (Clopper-Pearson, "
    "pooled over the cell's seeds) lies above 0.9, contradicted when one lies below it, "
    "and not resolved otherwise (\"not identified\": the reverse); a sign claim (a "
    "difference, a change of S) is supported when its 95 % interval excludes 0 on the "
    "paper's side, contradicted when on the other side. Intervals: paired Student-t for "
    "PPO − CEM, a bootstrap over seeds for the change of S (a cell of one seed adds no "
    "spread), Newcombe's for a difference of shares. \"Seeds to resolve\": the seeds per "
    "cell at which the same estimate (the same share right) would give an interval that "
    "settles it (a half-width shrinking as 1/√n; for F1 the Clopper-Pearson bound); "
    "\"—\": settled, or not reachable within 100 seeds at this estimate; \"2\": one seed "
    "per cell, no interval yet.\n\n")


def conclusions_markdown(folders: Sequence[Any]) -> str:
    """The conclusions table as a Markdown section (``## ...``), with its criteria."""
    rows = conclusions(folders)
    lines = ["| conclusion (the paper) | ours, 95 % interval | verdict | seeds to resolve "
             "| folders |", "|---|---|---|---|---|"]
    lines += [f"| {r.claim} | {r.estimate} | {r.verdict} | {r.seeds} | {r.source} |"
              for r in rows]
    skipped = Runs(folders).skipped
    note = ("" if not skipped else "Not used (a folder of the same research question and "
            f"planner came first): {', '.join(f'`{s}`' for s in skipped)}.\n\n")
    return ("## The paper's conclusions, tested\n\n" + CRITERIA + note
            + "\n".join(lines) + "\n")
