"""The 95 % intervals of the tables (cc_drake.experiment.intervals), against cases
computed by hand."""

import math

import numpy as np
import pytest

from cc_drake.experiment.intervals import (
    bootstrap_over_seeds,
    clopper_pearson,
    confusion_from_f1,
    f1_interval,
    mean_interval,
    paired_difference,
)


def test_clopper_pearson_at_the_edges_is_closed_form():
    # k = n: the lower end solves p^n = alpha / 2; k = 0: the upper end 1 - (alpha/2)^(1/n).
    low, high = clopper_pearson(60, 60)
    assert high == 1.0 and low == pytest.approx(0.025 ** (1 / 60), abs=1e-12)
    low, high = clopper_pearson(0, 20)
    assert low == 0.0 and high == pytest.approx(1 - 0.025 ** (1 / 20), abs=1e-12)
    with pytest.raises(ValueError, match="successes 21"):
        clopper_pearson(21, 20)


def test_clopper_pearson_inside_matches_the_binomial_tails():
    from scipy.stats import binom

    low, high = clopper_pearson(17, 20)
    # The ends are where the binomial tail probabilities equal 2.5 %.
    assert binom.sf(16, 20, low) == pytest.approx(0.025, abs=1e-9)
    assert binom.cdf(17, 20, high) == pytest.approx(0.025, abs=1e-9)


def test_the_misassigned_cubes_are_recovered_from_f1():
    # 10 + 10 cubes: 3 of group 0 put in group 1 -> TP 10, FP 3, F1 = 20 / 23.
    assert confusion_from_f1(20 / 23, 10, 10) == (10, 3)
    # 1 of group 1 put in group 0 -> TP 9, FN 1, F1 = 18 / 19.
    assert confusion_from_f1(18 / 19, 10, 10) == (9, 0)
    # F1 0 (a degenerate clustering, or every positive missed): counted all wrong.
    assert confusion_from_f1(0.0, 10, 10) == (0, 10)
    with pytest.raises(ValueError, match="not the F1 of any assignment of 2 \\+ 2"):
        confusion_from_f1(0.9, 2, 2)


def test_f1_interval_pools_the_cubes_of_every_seed():
    # Seeds F1 1, 1, 20/23: 20 + 20 + 17 = 57 of 60 cubes right.
    interval = f1_interval([1.0, 1.0, 20 / 23], 10, 10)
    assert interval.n == 60
    assert (interval.low, interval.high) == clopper_pearson(57, 60)
    assert interval.estimate == pytest.approx((2 + 20 / 23) / 3)
    perfect = f1_interval([1.0, 1.0, 1.0], 10, 10)
    assert perfect.excludes(0.9) and perfect.low == pytest.approx(0.025 ** (1 / 60))


def test_mean_interval_is_students_t_over_seeds():
    # 0.853, 0.904, 0.476: mean 0.744333, sd 0.233778, t(0.975, 2) = 4.302653.
    interval = mean_interval([0.853, 0.904, 0.476])
    half = 4.302653 * 0.233778 / math.sqrt(3)
    assert interval.estimate == pytest.approx(0.744333, abs=1e-6)
    assert interval.low == pytest.approx(0.744333 - half, abs=1e-5)
    assert interval.high == 1.0  # 0.744 + 0.581 clipped to the score's range
    single = mean_interval([0.8])
    assert (single.low, single.high, single.text(3)) == (None, None, "[—]")
    with pytest.raises(ValueError, match="finite"):
        mean_interval([0.8, math.nan])


def test_paired_difference_and_its_p_value():
    # differences 0.05, 0.02, 0.08: mean 0.05, sd 0.03, se 0.0173205; t = 2.88675 on 2
    # degrees of freedom, where the two-sided p is 1 - t / sqrt(t^2 + 2).
    interval, p = paired_difference([0.80, 0.90, 0.70], [0.85, 0.92, 0.78])
    assert interval.estimate == pytest.approx(0.05)
    assert interval.high - interval.estimate == pytest.approx(4.302653 * 0.0173205, abs=1e-6)
    t = 0.05 / 0.0173205
    assert p == pytest.approx(1 - t / math.sqrt(t * t + 2), abs=1e-6)
    with pytest.raises(ValueError, match="at least 2"):
        paired_difference([0.8], [0.9])


def test_bootstrap_over_seeds_matches_the_enumerated_distribution():
    # Cell A seeds (0, 1), cell B seeds (0, 2): a resampled mean is 0, 1/2, 1 (A) and
    # 0, 1, 2 (B) with probabilities 1/4, 1/2, 1/4. The statistic A + B then takes
    # 0 (1/16), 0.5 (2/16), 1 (3/16), 1.5 (4/16), 2 (3/16), 2.5 (2/16), 3 (1/16):
    # 2.5 % and 97.5 % quantiles 0 and 3, the 25 % quantile 1.
    cells = {"A": [0.0, 1.0], "B": [0.0, 2.0]}

    def total(means):
        return means["A"] + means["B"]

    interval = bootstrap_over_seeds(cells, total)
    assert (interval.estimate, interval.low, interval.high) == (1.5, 0.0, 3.0)
    half = bootstrap_over_seeds(cells, total, level=0.5)
    assert (half.low, half.high) == (1.0, 2.0)
    again = bootstrap_over_seeds(cells, total)
    assert (again.low, again.high) == (interval.low, interval.high)  # seeded


def test_bootstrap_with_one_seed_per_cell_gives_no_interval():
    interval = bootstrap_over_seeds({"A": [0.5], "B": [0.7]},
                                    lambda means: float(np.mean(list(means.values()))))
    assert interval.estimate == pytest.approx(0.6) and interval.low is None
    assert interval.excludes(0.0) is None
