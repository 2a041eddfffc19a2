"""Calibration of posterior draws against true values: coverage, SBC ranks, error.

All functions take the true values ``truth`` (M, D) and posterior draws ``draws``
(M, S, D) in the same units (rows of ``draws`` with NaN, failed identifications, are
left out by the caller) and are pure numpy (scipy for the binomial and chi-square
tails).

- Coverage of the central interval of level p: the fraction of cubes whose true value
  lies between the (1 - p)/2 and (1 + p)/2 quantiles of its draws, with the
  Clopper-Pearson 95 % interval of that binomial fraction.
- Simulation-based calibration (SBC): the rank of the true value among a cube's draws
  (the number of draws below it). For a calibrated posterior and cubes drawn from the
  prior the ranks are uniform on 0..S; reported as a histogram of ``bins`` bins and the
  chi-square test's p-value of uniformity.
- Error: |posterior mean - true| as a fraction of the factor's range.

>>> truth = np.zeros((4, 1)); draws = np.linspace(-1, 1, 101)[None, :, None].repeat(4, 0)
>>> coverage(truth, draws, 0.9).tolist()
[1.0]
>>> [round(v, 3) for v in binomial_interval(9, 10)]
[0.555, 0.997]
"""

from __future__ import annotations

import numpy as np

__all__ = ["binomial_interval", "coverage", "factor_table", "sbc_ranks", "sbc_uniformity"]


def coverage(truth, draws, level: float) -> np.ndarray:
    """(D,) the fraction of cubes inside their central ``level`` interval."""
    truth, draws = np.asarray(truth, float), np.asarray(draws, float)
    low, high = np.quantile(draws, [(1 - level) / 2, (1 + level) / 2], axis=1)
    return np.mean((low <= truth) & (truth <= high), axis=0)


def binomial_interval(hits: int, count: int, confidence: float = 0.95) -> tuple[float, float]:
    """The Clopper-Pearson interval of a binomial fraction hits / count."""
    from scipy.stats import beta

    alpha = 1.0 - confidence
    low = 0.0 if hits == 0 else float(beta.ppf(alpha / 2, hits, count - hits + 1))
    high = 1.0 if hits == count else float(beta.ppf(1 - alpha / 2, hits + 1, count - hits))
    return low, high


def sbc_ranks(truth, draws) -> np.ndarray:
    """(M, D) ranks of the true values among the draws, in 0..S."""
    truth, draws = np.asarray(truth, float), np.asarray(draws, float)
    return np.sum(draws < truth[:, None, :], axis=1)


def sbc_uniformity(ranks, samples: int, bins: int = 10) -> tuple[np.ndarray, np.ndarray]:
    """Histograms (D, bins) of the ranks (M, D) in 0..samples, and the chi-square
    p-value (D,) of their uniformity."""
    from scipy.stats import chisquare

    ranks = np.asarray(ranks)
    edges = np.linspace(0, samples + 1, bins + 1)
    counts = np.stack([np.histogram(ranks[:, d], bins=edges)[0] for d in range(ranks.shape[1])])
    p_values = np.array([chisquare(c).pvalue for c in counts])
    return counts, p_values


def factor_table(truth, draws, widths, names, *, bins: int = 10) -> list[dict]:
    """Per factor: coverage of the 50 % and 90 % intervals with their binomial 95 %
    intervals, the posterior mean's absolute error as a fraction of ``widths`` (mean,
    its standard error, median), the 90 % interval's mean width (fraction), and SBC."""
    truth, draws = np.asarray(truth, float), np.asarray(draws, float)
    count = len(truth)
    error = np.abs(draws.mean(axis=1) - truth) / widths
    width90 = np.diff(np.quantile(draws, [0.05, 0.95], axis=1), axis=0)[0] / widths
    ranks = sbc_ranks(truth, draws)
    histograms, p_values = sbc_uniformity(ranks, draws.shape[1], bins)
    rows = []
    for d, name in enumerate(names):
        row = {"factor": name, "cubes": count}
        for level in (0.5, 0.9):
            fraction = float(coverage(truth[:, d:d + 1], draws[:, :, d:d + 1], level)[0])
            hits = int(round(fraction * count))
            key = f"coverage{int(level * 100)}"
            row[key] = fraction
            row[f"{key}_ci"] = list(binomial_interval(hits, count))
        row.update({"error_fraction": float(error[:, d].mean()),
                    "error_fraction_se": float(error[:, d].std(ddof=1) / np.sqrt(count))
                    if count > 1 else float("nan"),
                    "error_fraction_median": float(np.median(error[:, d])),
                    "width90_fraction": float(width90[:, d].mean()),
                    "sbc_histogram": histograms[d].tolist(), "sbc_p_value": float(p_values[d])})
        rows.append(row)
    return rows
