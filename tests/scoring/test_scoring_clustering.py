"""The clustering function q_M: k-medoids, the tslearn option, the cluster-to-group map."""

import itertools

import numpy as np
import pytest

from cc_drake.scoring import (
    ClusteringFailed,
    KMedoidsClustering,
    TimeSeriesKMeansClustering,
    best_medoid_pair,
    map_clusters_to_groups,
    soft_dtw_divergence_matrix,
)
from cc_drake.scoring.synthetic import synthetic_trajectories


def _brute_force_pair(D):
    pairs = list(itertools.combinations(range(D.shape[0]), 2))
    costs = [np.minimum(D[:, a], D[:, b]).sum() for a, b in pairs]
    return pairs[int(np.argmin(costs))]


@pytest.mark.parametrize("seed", range(5))
def test_best_medoid_pair_is_the_exhaustive_optimum(seed):
    points = np.random.default_rng(seed).normal(size=(15, 2))
    D = ((points[:, None] - points[None]) ** 2).sum(-1)
    assert best_medoid_pair(D) == _brute_force_pair(D)


def test_best_medoid_pair_rejects_bad_matrices():
    with pytest.raises(ValueError, match="square"):
        best_medoid_pair(np.zeros((3, 2)))
    with pytest.raises(ValueError, match="N ≥ 2"):
        best_medoid_pair(np.zeros((1, 1)))


def test_map_clusters_to_groups_picks_the_better_agreement():
    labels = np.array([0, 0, 0, 1, 1, 1])
    assert map_clusters_to_groups(np.array([0, 0, 1, 1, 1, 1]), labels).tolist() == [0, 1]
    assert map_clusters_to_groups(np.array([1, 1, 1, 0, 0, 1]), labels).tolist() == [1, 0]
    assert map_clusters_to_groups(np.array([0, 1, 0, 1, 0, 1]), labels).tolist() == [0, 1]


def _separable(seed, n_per_group=6, every=4):
    """Light cubes move 90-150 mm, heavy 5-15 mm; every `every`-th of 198 frames."""
    rng = np.random.default_rng(seed)
    amplitudes = ((90.0, 150.0), (5.0, 15.0))
    fit_x, fit_z = synthetic_trajectories(n_per_group, rng=rng, amplitudes_mm=amplitudes)
    eval_x, eval_z = synthetic_trajectories(n_per_group, rng=rng, amplitudes_mm=amplitudes)
    return fit_x[:, ::every], fit_z, eval_x[:, ::every], eval_z


def _same_partition(a, b):
    return np.array_equal(a, b) or np.array_equal(a, 1 - b)


def test_kmedoids_recovers_separable_groups_and_assigns_new_trajectories():
    fit_x, fit_z, eval_x, eval_z = _separable(0)
    q = KMedoidsClustering(gamma=1e-3).fit(fit_x)
    assert _same_partition(q.labels_, fit_z)
    assert _same_partition(q.predict(eval_x), eval_z)
    assert q.labels_[q.medoid_indices_].tolist() == [0, 1]
    np.testing.assert_array_equal(q.medoids_, fit_x[q.medoid_indices_])
    np.testing.assert_allclose(
        q.divergence_, np.maximum(soft_dtw_divergence_matrix(fit_x, gamma=1e-3), 0.0))


def test_kmedoids_assignment_is_the_nearer_medoid_by_divergence():
    fit_x, _, eval_x, _ = _separable(1)
    q = KMedoidsClustering(gamma=1e-3).fit(fit_x)
    to_medoids = soft_dtw_divergence_matrix(eval_x, q.medoids_, gamma=1e-3)
    np.testing.assert_array_equal(q.predict(eval_x), np.argmin(to_medoids, axis=1))


def test_kmedoids_does_not_depend_on_the_order_of_trajectories():
    fit_x, _, eval_x, _ = _separable(2)
    order = np.random.default_rng(0).permutation(fit_x.shape[0])
    q, q_permuted = KMedoidsClustering().fit(fit_x), KMedoidsClustering().fit(fit_x[order])
    assert _same_partition(q.labels_[order], q_permuted.labels_)
    assert _same_partition(q.predict(eval_x), q_permuted.predict(eval_x))


@pytest.mark.slow  # ~12 s: tslearn compiles its soft-DTW barycentre on first use
@pytest.mark.parametrize("seed", range(3))
def test_kmedoids_agrees_with_the_tslearn_option_on_separable_data(seed):
    fit_x, fit_z, eval_x, eval_z = _separable(seed, n_per_group=5, every=5)
    medoids = KMedoidsClustering().fit(fit_x)
    kmeans = TimeSeriesKMeansClustering().fit(fit_x)  # the original's γ = 0.5
    assert _same_partition(medoids.labels_, kmeans.labels_)
    assert _same_partition(medoids.predict(eval_x), kmeans.predict(eval_x))
    assert _same_partition(kmeans.predict(eval_x), eval_z)


@pytest.mark.slow  # tslearn's first-use compilation, as above
def test_tslearn_option_reports_a_single_cluster():
    X = np.zeros((4, 10, 3))  # identical: soft-DTW k-means cannot form two clusters
    with pytest.raises(ClusteringFailed):
        TimeSeriesKMeansClustering().fit(X)
