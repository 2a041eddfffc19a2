"""95 % intervals for the tables' entries and for the statistics computed from them.

What a committed results folder keeps per cell and seed is its test F1 and clustering
score (``test_scores.json``), not the per-cube assignments, so the intervals are made
from those, and each says what it is:

- **F1**: the exact Clopper-Pearson interval of the share of test cubes assigned to their
  true group, pooled over the cell's seeds (:func:`f1_interval`). Each seed's count of
  misassigned cubes is recovered from its F1 and the test set's group sizes
  (:func:`confusion_from_f1`; where two counts give the same F1, which happens only for
  F1 ≤ 0.6 with 10 + 10 cubes, the larger one is taken). For two groups of equal size
  whose errors split evenly between them, F1 equals that share; it is the interval the
  claim "F1 1.00" needs (60 of 60 cubes right: the share is above 0.94 with 95 %
  confidence).
- **Clustering score** (and any per-seed value): the Student-t interval of the mean over
  seeds, ``mean ± t(0.975, n-1) · sd / √n`` with the sample sd, clipped to the score's
  range [-1, 1] (:func:`mean_interval`); none for a single seed. With 3 seeds t is 4.30:
  the intervals are wide, as the seed spread is.
- **Statistics over cells** (the mean over factors of the relative change of S from F,
  the mean over factors of S): a percentile bootstrap over seeds, each cell's seeds
  resampled independently with replacement and the statistic recomputed from the cells'
  means (:func:`bootstrap_over_seeds`); a cell of one seed contributes no spread, so the
  interval covers the seed-to-seed variation of the cells with two seeds or more only.
- **Paired differences** (PPO − CEM over cell × seed pairs): the paired Student-t
  interval (:func:`paired_difference`), with its two-sided p-value.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

__all__ = [
    "LEVEL",
    "Interval",
    "bootstrap_over_seeds",
    "clopper_pearson",
    "confusion_from_f1",
    "f1_interval",
    "mean_interval",
    "paired_difference",
]

LEVEL = 0.95
"""The confidence level of every interval."""
BOOTSTRAP_RESAMPLES = 10_000
BOOTSTRAP_SEED = 0


@dataclass(frozen=True)
class Interval:
    """An estimate and its 95 % interval [low, high]; ``how`` names the method and ``n``
    what it was computed over (seeds, cubes or pairs). low and high are None when the
    data give no interval (a single seed)."""

    estimate: float
    low: float | None
    high: float | None
    how: str
    n: int

    def excludes(self, value: float) -> bool | None:
        """Whether ``value`` lies outside the interval (None: no interval)."""
        if self.low is None or self.high is None:
            return None
        return not self.low <= value <= self.high

    def text(self, digits: int) -> str:
        """``[0.94, 1.00]``, or ``[—]`` without an interval."""
        if self.low is None or self.high is None:
            return "[—]"
        return f"[{self.low:.{digits}f}, {self.high:.{digits}f}]"


def clopper_pearson(successes: int, trials: int, level: float = LEVEL) -> tuple[float, float]:
    """The exact (Clopper-Pearson) interval of a binomial proportion.

    >>> low, high = clopper_pearson(60, 60)
    >>> round(low, 4), high
    (0.9404, 1.0)
    >>> [round(v, 4) for v in clopper_pearson(17, 20)]
    [0.6211, 0.9679]
    """
    from scipy.stats import beta

    if not (isinstance(trials, int | np.integer) and trials >= 1):
        raise ValueError(f"clopper_pearson: trials {trials!r} must be an integer >= 1")
    if not (isinstance(successes, int | np.integer) and 0 <= successes <= trials):
        raise ValueError(f"clopper_pearson: successes {successes!r} must be an integer in "
                         f"[0, {trials}]")
    alpha = 1.0 - level
    low = 0.0 if successes == 0 else float(beta.ppf(alpha / 2, successes,
                                                    trials - successes + 1))
    high = 1.0 if successes == trials else float(beta.ppf(1 - alpha / 2, successes + 1,
                                                          trials - successes))
    return low, high


def confusion_from_f1(f1: float, n0: int, n1: int) -> tuple[int, int]:
    """(true positives, false positives) of a binary assignment of ``n0`` cubes of group
    0 and ``n1`` of group 1 (group 1 positive) whose F1 is ``f1``; of several such pairs,
    the one with the most misassigned cubes. ValueError when no pair gives ``f1``.

    >>> confusion_from_f1(20 / 23, 10, 10)   # 10 right positives, 3 negatives misassigned
    (10, 3)
    >>> confusion_from_f1(1.0, 10, 10)
    (10, 0)
    """
    best = None
    for tp in range(n1 + 1):
        for fp in range(n0 + 1):
            denominator = tp + n1 + fp  # 2 TP + FP + FN with FN = n1 - TP
            value = 0.0 if tp == 0 else 2 * tp / denominator
            if abs(value - f1) <= 1e-9:
                wrong = (n1 - tp) + fp
                if best is None or wrong > best[0]:
                    best = (wrong, tp, fp)
    if best is None:
        raise ValueError(f"F1 {f1!r} is not the F1 of any assignment of {n0} + {n1} cubes")
    return best[1], best[2]


def f1_interval(f1_values: Sequence[float], n0: int, n1: int) -> Interval:
    """The mean F1 over seeds with the Clopper-Pearson interval of the share of test
    cubes assigned right, pooled over the seeds (the module doc).

    >>> interval = f1_interval([1.0, 1.0, 20 / 23], 10, 10)
    >>> round(interval.estimate, 4), [round(v, 4) for v in (interval.low, interval.high)]
    (0.9565, [0.8608, 0.9896])
    """
    values = [float(v) for v in f1_values]
    if not values:
        raise ValueError("f1_interval: no F1 value")
    right = 0
    for value in values:
        tp, fp = confusion_from_f1(value, n0, n1)
        right += tp + (n0 - fp)
    cubes = len(values) * (n0 + n1)
    low, high = clopper_pearson(right, cubes)
    return Interval(float(np.mean(values)), low, high,
                    "Clopper-Pearson, cubes assigned right, pooled over seeds", cubes)


def mean_interval(values: Sequence[float], *, bounds: tuple[float, float] = (-1.0, 1.0),
                  level: float = LEVEL) -> Interval:
    """The mean over seeds with its Student-t interval, clipped to ``bounds``; no
    interval for one value.

    >>> interval = mean_interval([0.853, 0.904, 0.476])
    >>> round(interval.estimate, 4), round(interval.low, 4), interval.high
    (0.7443, 0.1636, 1.0)
    """
    from scipy.stats import t

    array = np.asarray(values, dtype=float)
    if array.size == 0 or not np.all(np.isfinite(array)):
        raise ValueError(f"mean_interval: values {list(values)!r} must be finite and not empty")
    mean = float(array.mean())
    if array.size == 1:
        return Interval(mean, None, None, "one seed: no interval", 1)
    half = float(t.ppf(0.5 + level / 2, array.size - 1) * array.std(ddof=1)
                 / math.sqrt(array.size))
    return Interval(mean, max(bounds[0], mean - half), min(bounds[1], mean + half),
                    "Student-t over seeds", int(array.size))


def paired_difference(first: Sequence[float], second: Sequence[float],
                      level: float = LEVEL) -> tuple[Interval, float]:
    """Mean of ``second - first`` over pairs, its paired Student-t interval and the
    two-sided p-value of a zero mean (1.0 when every difference is 0).

    >>> interval, p = paired_difference([0.80, 0.90, 0.70], [0.85, 0.92, 0.78])
    >>> round(interval.estimate, 4), round(interval.low, 4), round(interval.high, 4)
    (0.05, -0.0245, 0.1245)
    >>> round(p, 3)   # df 2: p = 1 - t / sqrt(t**2 + 2), t = 2.887
    0.102
    """
    from scipy.stats import t

    a, b = np.asarray(first, dtype=float), np.asarray(second, dtype=float)
    if a.shape != b.shape or a.size < 2:
        raise ValueError(f"paired_difference: needs two equally long sequences of at least "
                         f"2 values, got {a.size} and {b.size}")
    difference = b - a
    mean, sd = float(difference.mean()), float(difference.std(ddof=1))
    if sd == 0.0:
        return Interval(mean, mean, mean, "paired Student-t", int(a.size)), (
            1.0 if mean == 0.0 else 0.0)
    error = sd / math.sqrt(a.size)
    half = float(t.ppf(0.5 + level / 2, a.size - 1) * error)
    p = float(2 * t.sf(abs(mean) / error, a.size - 1))
    return Interval(mean, mean - half, mean + half, "paired Student-t", int(a.size)), p


def bootstrap_over_seeds(cells: Mapping[str, Sequence[float]],
                         statistic: Callable[[Mapping[str, float]], float | None], *,
                         resamples: int = BOOTSTRAP_RESAMPLES, seed: int = BOOTSTRAP_SEED,
                         level: float = LEVEL) -> Interval:
    """``statistic`` of the cells' means over seeds, with its percentile bootstrap
    interval: each cell's seeds resampled with replacement, independently of the other
    cells, ``resamples`` times (seeded: the same input gives the same interval).

    cells: cell -> its per-seed values. statistic: cell -> mean -> a number (None: not
    defined for these means; such resamples are left out, and an estimate of None is a
    ValueError). No interval when every cell has one seed.

    >>> cells = {"F": [0.8, 0.9], "G": [0.6, 0.6]}
    >>> change = lambda means: 100 * (means["G"] - means["F"]) / means["F"]
    >>> interval = bootstrap_over_seeds(cells, change)
    >>> round(interval.estimate, 2), round(interval.low, 2), round(interval.high, 2)
    (-29.41, -33.33, -25.0)
    """
    if not cells:
        raise ValueError("bootstrap_over_seeds: no cell")
    arrays = {cell: np.asarray(values, dtype=float) for cell, values in cells.items()}
    for cell, array in arrays.items():
        if array.size == 0 or not np.all(np.isfinite(array)):
            raise ValueError(f"bootstrap_over_seeds: cell {cell!r} has no finite values")
    estimate = statistic({cell: float(a.mean()) for cell, a in arrays.items()})
    if estimate is None:
        raise ValueError("bootstrap_over_seeds: the statistic is not defined for these cells")
    seeds = sum(a.size for a in arrays.values())
    if all(a.size == 1 for a in arrays.values()):
        return Interval(float(estimate), None, None, "one seed per cell: no interval", seeds)
    rng = np.random.default_rng(seed)
    draws = {cell: a[rng.integers(0, a.size, size=(resamples, a.size))].mean(axis=1)
             for cell, a in arrays.items()}
    values = [statistic({cell: float(draws[cell][i]) for cell in arrays})
              for i in range(resamples)]
    values = np.asarray([v for v in values if v is not None], dtype=float)
    alpha = 1.0 - level
    low, high = np.quantile(values, [alpha / 2, 1 - alpha / 2])
    single = sum(1 for a in arrays.values() if a.size == 1)
    how = "bootstrap over seeds" + (f" ({single} of {len(arrays)} cells with one seed)"
                                    if single else "")
    return Interval(float(estimate), float(low), float(high), how, seeds)
