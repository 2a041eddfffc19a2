"""The soft-DTW barycentre objective and the k-means on our kernels, against tslearn."""

import numpy as np
import pytest
from tslearn.barycenters import softdtw_barycenter as tslearn_barycenter
from tslearn.barycenters.softdtw import _acc_softdtw_func as tslearn_objective

from cc_drake.scoring import TimeSeriesKMeansClustering
from cc_drake.scoring.barycenter import barycenter_objective, soft_dtw_barycenter
from cc_drake.scoring.synthetic import synthetic_trajectories


def _trajectory_sets(seed, n_per_group=5):
    fit, _ = synthetic_trajectories(n_per_group, rng=np.random.default_rng(seed), n_frames=60)
    return fit


@pytest.mark.slow  # the first one compiles tslearn's soft-DTW kernels (~20-60 s)
@pytest.mark.parametrize("gamma", [0.5, 1e-2, 1e-4])
@pytest.mark.parametrize(("length", "other", "dim"), [(1, 1, 1), (7, 11, 1), (30, 20, 3)])
def test_objective_equals_tslearn_on_random_data(gamma, length, other, dim):
    rng = np.random.default_rng(length + other)
    Z = rng.standard_normal((length, dim))
    X = rng.standard_normal((4, other, dim))
    weights = rng.uniform(0.5, 2.0, size=4)
    value, gradient = barycenter_objective(Z, X, gamma=gamma, weights=weights)
    expected_value, expected_gradient = tslearn_objective(Z.ravel(), list(X), weights, gamma)
    assert value == pytest.approx(expected_value, rel=1e-12, abs=1e-12)
    assert gradient.shape == Z.shape
    scale = np.max(np.abs(expected_gradient))
    assert np.max(np.abs(gradient.ravel() - expected_gradient)) <= 1e-10 * scale


@pytest.mark.slow  # tslearn's compilation, as above
@pytest.mark.parametrize("gamma", [0.5, 1e-3])
def test_objective_equals_tslearn_on_trajectories(gamma):
    X = _trajectory_sets(0)
    Z = X[:5].mean(axis=0)
    value, gradient = barycenter_objective(Z, X[:5], gamma=gamma)
    expected_value, expected_gradient = tslearn_objective(Z.ravel(), list(X[:5]), np.ones(5), gamma)
    assert value == pytest.approx(expected_value, rel=1e-12)
    assert np.max(np.abs(gradient.ravel() - expected_gradient)) <= 1e-10 * np.max(np.abs(expected_gradient))


def test_gradient_matches_finite_differences():
    rng = np.random.default_rng(3)
    Z, X = rng.standard_normal((6, 2)), rng.standard_normal((3, 8, 2))
    _, gradient = barycenter_objective(Z, X, gamma=0.3)
    step = 1e-6
    for index in [(0, 0), (2, 1), (5, 0)]:
        plus, minus = Z.copy(), Z.copy()
        plus[index] += step
        minus[index] -= step
        numeric = (barycenter_objective(plus, X, gamma=0.3)[0]
                   - barycenter_objective(minus, X, gamma=0.3)[0]) / (2 * step)
        assert gradient[index] == pytest.approx(numeric, rel=1e-6)


@pytest.mark.slow  # tslearn's compilation, as above
def test_barycenter_equals_tslearn():
    X = _trajectory_sets(1)
    init = X[0].copy()
    ours = soft_dtw_barycenter(X[:5], gamma=0.5, init=init, max_iter=5)
    theirs = tslearn_barycenter(X[:5], gamma=0.5, init=init.copy(), max_iter=5)
    assert np.max(np.abs(ours - theirs)) <= 1e-10
    assert not np.allclose(ours, init)  # it moved
    assert np.array_equal(soft_dtw_barycenter(X[:5], gamma=0.5, init=init, max_iter=0), init)


def test_objective_refuses_bad_input():
    X = np.zeros((2, 4, 3))
    with pytest.raises(ValueError, match="gamma must be a finite number > 0"):
        barycenter_objective(X[0], X, gamma=0.0)
    with pytest.raises(ValueError, match="coordinates per frame"):
        barycenter_objective(np.zeros((4, 2)), X, gamma=0.5)
    with pytest.raises(ValueError, match="weights must be 2 finite numbers"):
        barycenter_objective(X[0], X, gamma=0.5, weights=[1.0])
    with pytest.raises(ValueError, match="X contains NaN"):
        barycenter_objective(X[0], np.full((2, 4, 3), np.nan), gamma=0.5)


@pytest.mark.slow  # tslearn compiles its own kernels on first use (~12 s)
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_kmeans_on_our_kernels_equals_tslearn(seed):
    fit, _ = synthetic_trajectories(5, rng=np.random.default_rng(seed))
    new, _ = synthetic_trajectories(5, rng=np.random.default_rng(seed + 100))
    ours = TimeSeriesKMeansClustering().fit(fit)
    theirs = TimeSeriesKMeansClustering(kernels="tslearn").fit(fit)
    assert ours.labels_.tolist() == theirs.labels_.tolist()
    assert ours.model_.n_iter_ == theirs.model_.n_iter_
    assert np.max(np.abs(ours.model_.cluster_centers_ - theirs.model_.cluster_centers_)) <= 1e-9
    assert ours.predict(new).tolist() == theirs.predict(new).tolist()


def test_kmeans_refuses_unknown_kernels():
    with pytest.raises(ValueError, match='kernels must be "cc_drake" or "tslearn"'):
        TimeSeriesKMeansClustering(kernels="fast")
