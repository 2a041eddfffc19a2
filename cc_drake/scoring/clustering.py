"""The clustering function q_M: two clusters fitted on trajectories, then new ones assigned.

Both classes take trajectories (N, T, d) (cube positions in metres) and give cluster
indices 0/1; mapping clusters to the causal groups is the scorer's job
(:func:`map_clusters_to_groups`).

- :class:`KMedoidsClustering` (default, fast): the two medoids minimising the total
  soft-DTW divergence of every trajectory to its nearer medoid, found exhaustively over
  all N (N - 1) / 2 pairs (190 for 20 trajectories: exact, deterministic, no iterations).
  New trajectories go to the medoid with the smaller divergence.
- :class:`TimeSeriesKMeansClustering` (fidelity): the original system's tslearn
  ``TimeSeriesKMeans(n_clusters=2, metric="softdtw", gamma=0.5, max_iter=100,
  max_iter_barycenter=5, random_state=0)``: soft-DTW barycentres. tslearn runs the
  algorithm (initialisation, iterations, empty-cluster retries, scipy's L-BFGS-B); its two
  soft-DTW kernels are ours (:mod:`cc_drake.scoring.divergence`,
  :mod:`cc_drake.scoring.barycenter`), which give the same values to ~1e-12 and make a
  fit ≈ 2× faster (``kernels="tslearn"`` keeps tslearn's own).
"""

from __future__ import annotations

import functools

import numpy as np

from cc_drake.scoring.divergence import (
    DEFAULT_GAMMA,
    ORIGINAL_GAMMA,
    divergence_from_soft_dtw,
    self_soft_dtw,
    soft_dtw_matrix,
)

__all__ = [
    "ClusteringFailed",
    "KMedoidsClustering",
    "TimeSeriesKMeansClustering",
    "best_medoid_pair",
    "map_clusters_to_groups",
]


def check_kernels(kernels: str) -> str:
    """``kernels`` if it is "cc_drake" or "tslearn", else ValueError naming it."""
    if kernels not in ("cc_drake", "tslearn"):
        raise ValueError(f'kernels must be "cc_drake" or "tslearn", got {kernels!r}')
    return kernels


class ClusteringFailed(RuntimeError):
    """The clustering found fewer than two non-empty clusters."""


def best_medoid_pair(divergence) -> tuple[int, int]:
    """The pair (a, b), a < b, minimising Σ_i min(D[i, a], D[i, b]); D (N, N), N ≥ 2.

    Exhaustive: O(N³) operations, 8,000 for N = 20. Ties go to the first pair in
    row-major order, so the result does not depend on floating-point noise in sorting.

    >>> D = np.array([[0, 1, 9, 9], [1, 0, 9, 9], [9, 9, 0, 1], [9, 9, 1, 0]], float)
    >>> best_medoid_pair(D)
    (0, 2)
    """
    divergence = np.asarray(divergence, dtype=np.float64)
    n = divergence.shape[0]
    if divergence.shape != (n, n) or n < 2:
        raise ValueError(f"divergence must be a square (N, N) matrix with N ≥ 2, got {divergence.shape}")
    total = np.empty((n, n))
    for a in range(n):
        total[a] = np.minimum(divergence[:, a : a + 1], divergence).sum(axis=0)
    total[np.tril_indices(n)] = np.inf  # only a < b
    a, b = np.unravel_index(int(np.argmin(total)), total.shape)
    return int(a), int(b)


def map_clusters_to_groups(clusters, labels) -> np.ndarray:
    """The map m (2,) from cluster index to group that agrees best with ``labels``.

    ``m[clusters]`` are the assigned groups. Identity unless swapping agrees with
    strictly more of the labels.

    >>> map_clusters_to_groups(np.array([1, 1, 0]), np.array([0, 0, 1]))
    array([1, 0])
    """
    clusters, labels = np.asarray(clusters), np.asarray(labels)
    agree = int(np.count_nonzero(clusters == labels))
    return np.array([1, 0]) if 2 * agree < clusters.size else np.array([0, 1])


class KMedoidsClustering:
    """Two-medoid clustering on the soft-DTW divergence (γ in m² for metre data).

    After :meth:`fit`: ``medoid_indices_`` (2,), ``medoids_`` (2, T, d),
    ``labels_`` (N,) cluster of each fit trajectory, ``divergence_`` (N, N).

    >>> t = np.linspace(0.0, 1.0, 20)[:, None]
    >>> slow, fast = t * [0.01, 0.0, 0.0], t * [0.1, 0.0, 0.0]
    >>> X = np.stack([slow, fast, slow + 1e-4, fast + 1e-4])
    >>> q = KMedoidsClustering(gamma=1e-4).fit(X)
    >>> q.labels_.tolist(), q.predict(X[:2] - 1e-4).tolist()
    ([0, 1, 0, 1], [0, 1])
    """

    def __init__(self, *, gamma: float = DEFAULT_GAMMA):
        self.gamma = gamma

    def fit(self, trajectories) -> KMedoidsClustering:
        """Fit on trajectories (N, T, d), N ≥ 2, finite."""
        sdtw = soft_dtw_matrix(trajectories, gamma=self.gamma)
        self_sdtw = np.diag(sdtw).copy()
        divergence = np.maximum(divergence_from_soft_dtw(sdtw, self_sdtw, self_sdtw), 0.0)
        np.fill_diagonal(divergence, 0.0)
        return self.fit_precomputed(trajectories, divergence, self_sdtw)

    def fit_precomputed(self, trajectories, divergence, self_sdtw) -> KMedoidsClustering:
        """Fit with the divergence (N, N) (≥ 0, zero diagonal) and sdtw(x, x) (N,) known."""
        trajectories = np.asarray(trajectories, dtype=np.float64)
        a, b = best_medoid_pair(divergence)
        labels = (divergence[:, b] < divergence[:, a]).astype(np.int64)
        labels[[a, b]] = [0, 1]  # a medoid belongs to its own cluster, even on a tie
        self.medoid_indices_ = np.array([a, b])
        self.medoids_ = trajectories[[a, b]].copy()
        self.medoid_self_sdtw_ = self_sdtw[[a, b]].copy()
        self.labels_ = labels
        self.divergence_ = divergence
        return self

    def predict(self, trajectories, *, self_sdtw=None) -> np.ndarray:
        """Cluster (M,) of each trajectory (M, T, d): the medoid at smaller divergence.

        ``self_sdtw`` (M,): the trajectories' sdtw(x, x), if already computed.
        """
        if self_sdtw is None:
            self_sdtw = self_soft_dtw(trajectories, gamma=self.gamma)
        return self.assign(divergence_from_soft_dtw(
            soft_dtw_matrix(trajectories, self.medoids_, gamma=self.gamma),
            self_sdtw,
            self.medoid_self_sdtw_,
        ))

    @staticmethod
    def assign(to_medoids) -> np.ndarray:
        """Cluster (M,) from the divergences (M, 2) to the two medoids; ties go to 0."""
        to_medoids = np.asarray(to_medoids)
        return (to_medoids[:, 1] < to_medoids[:, 0]).astype(np.int64)


class TimeSeriesKMeansClustering:
    """The original's q_M: tslearn soft-DTW k-means with 2 clusters (slow; for fidelity).

    After :meth:`fit`: ``labels_`` (N,) and ``model_`` (the fitted tslearn estimator).
    tslearn assigns by the raw sdtw to the barycentres, as the original did.
    kernels: ``"cc_drake"`` (default) computes the sdtw matrices and the barycentre
    objective with this package's kernels, ``"tslearn"`` with tslearn's; the partitions
    are the same (tests/scoring/test_scoring_barycenter.py).
    """

    def __init__(
        self,
        *,
        gamma: float = ORIGINAL_GAMMA,
        max_iter: int = 100,
        max_iter_barycenter: int = 5,
        random_state: int = 0,
        kernels: str = "cc_drake",
    ):
        check_kernels(kernels)
        self.gamma = gamma
        self.max_iter = max_iter
        self.max_iter_barycenter = max_iter_barycenter
        self.random_state = random_state
        self.kernels = kernels

    def fit(self, trajectories) -> TimeSeriesKMeansClustering:
        """Fit on trajectories (N, T, d), N ≥ 2, finite; ClusteringFailed if one cluster."""
        from tslearn.clustering.utils import EmptyClusterError  # imported here: costs ~1 s

        self.model_ = _kmeans_class(self.kernels)(
            n_clusters=2,
            metric="softdtw",
            metric_params={"gamma": float(self.gamma)},
            max_iter=self.max_iter,
            max_iter_barycenter=self.max_iter_barycenter,
            random_state=self.random_state,
        )
        try:
            self.model_.fit(np.asarray(trajectories, dtype=np.float64))
        except EmptyClusterError as error:
            raise ClusteringFailed(str(error)) from error
        labels = getattr(self.model_, "labels_", None)
        if self.model_.cluster_centers_ is None or labels is None or np.unique(labels).size < 2:
            raise ClusteringFailed("tslearn found fewer than two non-empty clusters")
        self.labels_ = np.asarray(labels, dtype=np.int64)
        return self

    def predict(self, trajectories) -> np.ndarray:
        """Cluster (M,) of each trajectory (M, T, d)."""
        return np.asarray(self.model_.predict(np.asarray(trajectories, np.float64)), np.int64)


@functools.cache
def _kmeans_class(kernels: str):
    """tslearn's ``TimeSeriesKMeans`` or, for ``"cc_drake"``, the same class with its two
    soft-DTW steps (distances to the centres; each centre's barycentre) on our kernels.
    Only the soft-DTW metric is used here; both overrides keep tslearn's arguments."""
    from tslearn.clustering import TimeSeriesKMeans

    if kernels == "tslearn":
        return TimeSeriesKMeans

    from cc_drake.scoring.barycenter import soft_dtw_barycenter

    class SoftDTWKMeans(TimeSeriesKMeans):
        def _transform(self, X):
            return soft_dtw_matrix(X, self.cluster_centers_, gamma=self.metric_params["gamma"])

        def _update_centroids(self, X):
            for k in range(self.n_clusters):
                self.cluster_centers_[k] = soft_dtw_barycenter(
                    X[self.labels_ == k], gamma=self.metric_params["gamma"],
                    init=self.cluster_centers_[k], max_iter=self.max_iter_barycenter)

    return SoftDTWKMeans
