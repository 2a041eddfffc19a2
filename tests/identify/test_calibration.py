"""Coverage, binomial intervals and SBC ranks on draws whose calibration is known."""

import numpy as np

from cc_drake.identify.calibration import binomial_interval, coverage, factor_table, sbc_ranks


def _calibrated(count=400, samples=400, scale=1.0, seed=0):
    """Cubes with Gaussian posteriors; truth drawn from the posterior (calibrated) and
    draws of ``scale`` times the right spread (over- or under-confident)."""
    rng = np.random.default_rng(seed)
    centre = rng.uniform(0, 1, (count, 2))
    truth = centre + 0.1 * rng.standard_normal((count, 2))
    draws = centre[:, None, :] + scale * 0.1 * rng.standard_normal((count, samples, 2))
    return truth, draws


def test_calibrated_draws_cover_at_their_level():
    truth, draws = _calibrated()
    for level in (0.5, 0.9):
        hits = coverage(truth, draws, level) * len(truth)
        for h in hits:
            low, high = binomial_interval(int(round(h)), len(truth), 0.999)
            assert low <= level <= high


def test_overconfident_draws_are_caught_by_coverage_and_sbc():
    truth, draws = _calibrated(scale=0.5)
    assert np.all(coverage(truth, draws, 0.9) < 0.75)
    rows = factor_table(truth, draws, np.ones(2), ["a", "b"])
    assert all(row["sbc_p_value"] < 1e-6 for row in rows)
    assert all(row["coverage90_ci"][1] < 0.85 for row in rows)
    calibrated = factor_table(*_calibrated(), np.ones(2), ["a", "b"])
    assert all(row["sbc_p_value"] > 1e-3 for row in calibrated)


def test_ranks_count_draws_below_the_truth():
    draws = np.arange(10.0)[None, :, None]
    np.testing.assert_array_equal(sbc_ranks(np.array([[4.5]]), draws), [[5]])
    assert binomial_interval(0, 10)[0] == 0.0 and binomial_interval(10, 10)[1] == 1.0
