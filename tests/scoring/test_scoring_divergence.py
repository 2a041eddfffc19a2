"""The soft-DTW divergence against tslearn, and its input checks."""

import numpy as np
import pytest
from numba import njit
from tslearn.metrics import cdist_soft_dtw_normalized
from tslearn.metrics import soft_dtw as tslearn_soft_dtw

from cc_drake.scoring import (
    self_soft_dtw,
    soft_dtw,
    soft_dtw_divergence_matrix,
    soft_dtw_matrix,
    soft_dtw_matrix_and_cross,
)
from cc_drake.scoring.divergence import _exp_nonpositive, _soft_dtw_log_domain
from cc_drake.scoring.synthetic import synthetic_trajectories


@pytest.mark.parametrize("length", [1, 2, 17, 60])
@pytest.mark.parametrize("gamma", [0.01, 0.1, 1.0])
def test_matrix_equals_tslearn_on_random_data(length, gamma):
    X = np.random.default_rng(length).normal(size=(9, length, 3))
    expected = cdist_soft_dtw_normalized(X, gamma=gamma)
    np.testing.assert_allclose(soft_dtw_divergence_matrix(X, gamma=gamma), expected, rtol=1e-8)


@pytest.mark.parametrize("length", [5, 50, 198])
@pytest.mark.parametrize("gamma", [1e-5, 1e-3, 0.5])
def test_matrices_equal_tslearn_on_trajectory_like_data(length, gamma):
    rng = np.random.default_rng(1)
    X, _ = synthetic_trajectories(3, rng=rng, n_frames=length)
    Y, _ = synthetic_trajectories(2, rng=rng, n_frames=length + 7)
    np.testing.assert_allclose(
        soft_dtw_divergence_matrix(X, gamma=gamma),
        cdist_soft_dtw_normalized(X, gamma=gamma),
        rtol=1e-8,
    )
    cross = soft_dtw_divergence_matrix(X, Y, gamma=gamma)
    assert cross.shape == (6, 4)
    np.testing.assert_allclose(cross, cdist_soft_dtw_normalized(X, Y, gamma=gamma), rtol=1e-8)


def test_raw_soft_dtw_equals_tslearn_and_is_symmetric():
    rng = np.random.default_rng(2)
    X = rng.normal(size=(40, 12, 2))  # 820 pairs: many batches, a short last one
    sdtw = soft_dtw_matrix(X, gamma=0.3)
    np.testing.assert_array_equal(sdtw, sdtw.T)
    for i, j in [(0, 0), (3, 17), (39, 38)]:
        assert sdtw[i, j] == pytest.approx(tslearn_soft_dtw(X[i], X[j], gamma=0.3), rel=1e-12)
    assert soft_dtw(X[3], X[17], gamma=0.3) == pytest.approx(sdtw[3, 17], rel=1e-14)
    np.testing.assert_array_equal(self_soft_dtw(X, gamma=0.3), np.diag(sdtw))


def test_cross_matrix_of_a_set_with_itself_is_the_square_matrix():
    X = np.random.default_rng(3).normal(size=(5, 20, 3))
    square = soft_dtw_divergence_matrix(X, gamma=0.2)
    np.testing.assert_allclose(soft_dtw_divergence_matrix(X, X, gamma=0.2), square,
                               rtol=1e-12, atol=1e-12)
    assert np.all(np.diag(square) == 0.0)
    assert np.all(square[~np.eye(5, dtype=bool)] > 0.0)


def test_matrix_and_cross_in_one_call_equal_the_two_separate_calls():
    rng = np.random.default_rng(6)
    X, Y = rng.normal(size=(7, 15, 3)), rng.normal(size=(2, 15, 3))
    square, cross = soft_dtw_matrix_and_cross(X, Y, gamma=0.2)
    np.testing.assert_array_equal(square, soft_dtw_matrix(X, gamma=0.2))
    np.testing.assert_array_equal(cross, soft_dtw_matrix(X, Y, gamma=0.2))
    with pytest.raises(ValueError, match="equal lengths"):
        soft_dtw_matrix_and_cross(X, Y[:, :-1], gamma=0.2)


def test_one_coordinate_series_match_tslearn():
    X = np.random.default_rng(7).normal(size=(5, 30, 1))
    np.testing.assert_allclose(soft_dtw_divergence_matrix(X, gamma=0.1),
                               cdist_soft_dtw_normalized(X, gamma=0.1), rtol=1e-8)


def test_long_series_use_the_log_domain_kernel_and_still_match_tslearn():
    X = np.cumsum(np.random.default_rng(4).normal(0.0, 1e-3, size=(2, 400, 3)), axis=1)
    np.testing.assert_allclose(
        soft_dtw_divergence_matrix(X, gamma=0.5),
        cdist_soft_dtw_normalized(X, gamma=0.5),
        rtol=1e-8,
    )


def test_fast_kernel_equals_the_log_domain_recursion():
    rng = np.random.default_rng(5)
    x, y = rng.normal(size=(30, 3)), rng.normal(size=(25, 3))
    for gamma in (1e-4, 0.1, 10.0):
        assert soft_dtw(x, y, gamma=gamma) == pytest.approx(
            _soft_dtw_log_domain(x, y, gamma), rel=1e-12)


def test_small_gamma_tends_to_the_hard_dtw_cost():
    x = np.array([[0.0], [1.0], [2.0], [3.0]])
    y = np.array([[0.0], [0.0], [2.0], [3.0]])  # best alignment cost: 1 (frame 1 vs 0 or 2)
    assert soft_dtw(x, y, gamma=1e-6) == pytest.approx(1.0, abs=1e-5)
    assert soft_dtw_divergence_matrix(np.stack([x, y]), gamma=1e-6)[0, 1] == pytest.approx(
        1.0, abs=1e-5)


@njit
def _exp_all(values):
    out = np.empty_like(values)
    for i in range(values.size):
        out[i] = _exp_nonpositive(values[i])
    return out


def test_vectorised_exponential_is_accurate_to_two_ulp():
    x = -np.concatenate([np.linspace(0.0, 700.0, 200_001), np.geomspace(1e-300, 1.0, 1000)])
    got, expected = _exp_all(x), np.exp(x)
    assert np.max(np.abs(got - expected) / np.spacing(expected)) <= 2.0
    assert _exp_all(np.array([-np.inf, -710.0, 0.0])).tolist() == [0.0, 0.0, 1.0]


@pytest.mark.parametrize("gamma", [0.0, -1.0, np.inf, np.nan, 1e-320])
def test_bad_gamma_raises(gamma):
    with pytest.raises(ValueError, match="gamma"):
        soft_dtw_divergence_matrix(np.zeros((2, 3, 3)), gamma=gamma)


@pytest.mark.parametrize(
    "X, message",
    [
        (np.zeros((3, 3)), "shape"),
        (np.zeros((0, 3, 3)), "shape"),
        (np.zeros((2, 0, 3)), "shape"),
        (np.full((2, 3, 3), np.nan), "NaN or inf"),
    ],
)
def test_bad_sets_raise(X, message):
    with pytest.raises(ValueError, match=message):
        soft_dtw_divergence_matrix(X, gamma=0.1)


def test_mismatched_coordinates_raise():
    with pytest.raises(ValueError, match="coordinates"):
        soft_dtw_divergence_matrix(np.zeros((2, 3, 3)), np.zeros((2, 3, 2)), gamma=0.1)
    with pytest.raises(ValueError, match="coordinates"):
        soft_dtw(np.zeros((3, 3)), np.zeros((3, 2)), gamma=0.1)
