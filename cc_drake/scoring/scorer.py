"""The reward of one plan: R = C + k·S from fit and evaluation trajectories (docs/design.md#scoring).

1. Fit q_M (two clusters, no labels) on the fit trajectories (N, T, d); map clusters
   to groups by the assignment that agrees best with the fit labels.
2. Assign the evaluation trajectories (M, T, d) with q_M.
3. C = binary F1 of that assignment, group 1 positive (``sklearn.metrics.f1_score``);
   S = silhouette of the evaluation trajectories under the assignment, with the soft-DTW
   divergence (clipped at 0, zero diagonal) as precomputed distance, or the original's
   hard DTW; R = C + k·S.

Degenerate input is not an error: it gets the worst result C = 0, S = -1, R = -k (below
any real result, as C ≥ 0 and S ≥ -1), a short reason in ``ScoreResult.degenerate`` and
a count in ``Scorer.degenerate_counts``. Wrong shapes or labels raise ValueError.
"""

from __future__ import annotations

import dataclasses
import threading
from dataclasses import dataclass

import numpy as np
from sklearn.metrics import f1_score, silhouette_score

from cc_drake.scoring.clustering import (
    ClusteringFailed,
    KMedoidsClustering,
    TimeSeriesKMeansClustering,
    check_kernels,
    map_clusters_to_groups,
)
from cc_drake.scoring.config import ScorerConfig
from cc_drake.scoring.divergence import (
    divergence_from_soft_dtw,
    soft_dtw_matrix,
    soft_dtw_matrix_and_cross,
)

__all__ = ["DEGENERATE_REASONS", "ScoreResult", "Scorer"]

FAILED_EPISODE = "failed episode"
NON_FINITE = "non-finite trajectory"
IDENTICAL = "identical trajectories"
ONE_CLUSTER = "one cluster"
NON_FINITE_DIVERGENCE = "non-finite divergence"
DEGENERATE_REASONS = (FAILED_EPISODE, NON_FINITE, IDENTICAL, ONE_CLUSTER, NON_FINITE_DIVERGENCE)
"""Why a result is degenerate: an all-NaN trajectory (how the rollout engine marks a
failed episode), NaN or inf elsewhere, all fit (or all evaluation) trajectories equal,
every trajectory assigned to one group, a NaN/inf divergence."""


@dataclass(frozen=True, eq=False)
class ScoreResult:
    """The reward of one plan on one scenario.

    f1: F1 in [0, 1]; silhouette: in [-1, 1]; reward = f1 + k·silhouette (the paper's
    C, S and R = C + k·S). fit_assignment (N,) and
    eval_assignment (M,): assigned groups 0/1, -1 where not computed (degenerate input).
    degenerate: None, or one of ``DEGENERATE_REASONS``.
    """

    f1: float
    silhouette: float
    reward: float
    fit_assignment: np.ndarray
    eval_assignment: np.ndarray
    degenerate: str | None = None


class _Degenerate(Exception):
    def __init__(self, reason: str, fit_assignment=None, eval_assignment=None):
        super().__init__(reason)
        self.reason = reason
        self.fit_assignment = fit_assignment
        self.eval_assignment = eval_assignment




class Scorer:
    """Scores plans: ``score(fit_trajectories, fit_labels, eval_trajectories, eval_labels)``.

    config: the :class:`~cc_drake.scoring.config.ScorerConfig` (default ``ScorerConfig()``:
    k-medoids, γ 1e-2 m², the divergence silhouette, k 0.1, 0.1 mm rounding;
    ``ScorerConfig.original()`` is the original's recipe); the scorer keeps a validated
    copy as ``config``. kernels: the soft-DTW kernels of the "tslearn" clustering,
    ``"cc_drake"`` (default, ≈ 2× faster) or ``"tslearn"``; the scores are the same, so it
    is not part of the config. ``degenerate_counts`` counts the degenerate results by
    reason; ``n_scored`` counts all results. ``score`` may be called from several
    threads at once (the counters are locked).

    >>> t = np.linspace(0.0, 1.0, 30)[None, :, None]
    >>> rng = np.random.default_rng(0)
    >>> def draw(n):  # group 0 moves 100 mm along x, group 1 moves 10 mm
    ...     X = t * np.array([0.1] * n + [0.01] * n)[:, None, None] * [1.0, 0.0, 0.0]
    ...     return X + rng.normal(0.0, 1e-4, X.shape), np.repeat([0, 1], n)
    >>> result = Scorer().score(*draw(5), *draw(5))
    >>> result.f1, result.eval_assignment.tolist(), bool(result.silhouette > 0.9), result.degenerate
    (1.0, [0, 0, 0, 0, 0, 1, 1, 1, 1, 1], True, None)
    """

    def __init__(self, config: ScorerConfig | None = None, *, kernels: str = "cc_drake"):
        check_kernels(kernels)
        config = ScorerConfig() if config is None else config
        if not isinstance(config, ScorerConfig):
            raise ValueError(f"config must be a ScorerConfig, got {type(config).__name__}")
        config.validate()
        # A copy (a caller's later change to its config does not reach the scorer), with
        # the numbers as the kernels take them.
        self.config = dataclasses.replace(
            config, gamma=float(config.gamma), silhouette_weight=float(config.silhouette_weight),
            downsample=int(config.downsample), resolution=float(config.resolution))
        self.kernels = kernels
        self._count_lock = threading.Lock()
        self.degenerate_counts: dict[str, int] = dict.fromkeys(DEGENERATE_REASONS, 0)
        self.n_scored = 0

    def __getstate__(self) -> dict:
        state = self.__dict__.copy()
        del state["_count_lock"]  # a lock does not pickle; a copy gets its own
        return state

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)
        self._count_lock = threading.Lock()

    def score(self, fit_trajectories, fit_labels, eval_trajectories, eval_labels) -> ScoreResult:
        """R for fit (N, T, d) + labels (N,) and evaluation (M, T, d) + labels (M,).

        Labels are the true groups, exactly {0, 1} with both present; N ≥ 2, M ≥ 3.
        """
        fit_x, fit_z = _check_inputs(fit_trajectories, fit_labels, "fit", 2)
        eval_x, eval_z = _check_inputs(eval_trajectories, eval_labels, "eval", 3)
        if fit_x.shape[1:] != eval_x.shape[1:]:
            raise ValueError(
                f"fit and eval trajectories differ in shape (T, d): "
                f"{fit_x.shape[1:]} vs {eval_x.shape[1:]}"
            )
        with self._count_lock:
            self.n_scored += 1
        try:
            return self._score(fit_x, fit_z, eval_x, eval_z)
        except _Degenerate as worst:
            with self._count_lock:
                self.degenerate_counts[worst.reason] += 1
            return ScoreResult(
                f1=0.0,
                silhouette=-1.0,
                reward=-self.config.silhouette_weight,
                fit_assignment=_frozen(worst.fit_assignment, fit_z.size),
                eval_assignment=_frozen(worst.eval_assignment, eval_z.size),
                degenerate=worst.reason,
            )

    def _score(self, fit_x, fit_z, eval_x, eval_z) -> ScoreResult:
        for x in (fit_x, eval_x):
            _check_trajectories_usable(x)
        fit_x, eval_x = self._prepared(fit_x), self._prepared(eval_x)
        fit_clusters, eval_clusters, eval_sdtw = self._cluster(fit_x, eval_x)
        to_group = map_clusters_to_groups(fit_clusters, fit_z)
        fit_groups, eval_groups = to_group[fit_clusters], to_group[eval_clusters]
        if np.unique(fit_groups).size < 2 or np.unique(eval_groups).size < 2:
            raise _Degenerate(ONE_CLUSTER, fit_groups, eval_groups)
        distance = self._silhouette_distance(eval_x, eval_sdtw)
        if not np.all(np.isfinite(distance)):
            raise _Degenerate(NON_FINITE_DIVERGENCE, fit_groups, eval_groups)
        if not np.any(distance > 0.0):
            raise _Degenerate(IDENTICAL, fit_groups, eval_groups)
        c = float(f1_score(eval_z, eval_groups, pos_label=1, average="binary", zero_division=0.0))
        s = float(silhouette_score(distance, eval_groups, metric="precomputed"))
        return ScoreResult(
            f1=c,
            silhouette=s,
            reward=c + self.config.silhouette_weight * s,
            fit_assignment=_frozen(fit_groups, fit_z.size),
            eval_assignment=_frozen(eval_groups, eval_z.size),
        )

    def _cluster(self, fit_x, eval_x):
        """Clusters (N,) of the fit set, (M,) of the evaluation set, and the evaluation
        set's sdtw matrix (M, M) when the silhouette needs it (else None)."""
        gamma = self.config.gamma
        if self.config.clustering == "tslearn":
            try:
                q = TimeSeriesKMeansClustering(gamma=gamma, kernels=self.kernels).fit(fit_x)
            except ClusteringFailed as error:
                raise _Degenerate(ONE_CLUSTER) from error
            eval_sdtw = None
            if self.config.silhouette == "divergence":
                eval_sdtw = soft_dtw_matrix(eval_x, gamma=gamma)
            return q.labels_, q.predict(eval_x), eval_sdtw
        fit_sdtw = soft_dtw_matrix(fit_x, gamma=gamma)
        self_sdtw = np.diag(fit_sdtw).copy()
        divergence = divergence_from_soft_dtw(fit_sdtw, self_sdtw, self_sdtw)
        if not np.all(np.isfinite(divergence)):
            raise _Degenerate(NON_FINITE_DIVERGENCE)
        divergence = np.maximum(divergence, 0.0)
        np.fill_diagonal(divergence, 0.0)
        if not np.any(divergence > 0.0):
            raise _Degenerate(IDENTICAL)
        q = KMedoidsClustering(gamma=gamma).fit_precomputed(fit_x, divergence, self_sdtw)
        eval_sdtw, to_medoids = soft_dtw_matrix_and_cross(eval_x, q.medoids_, gamma=gamma)
        eval_self = np.diag(eval_sdtw).copy()
        eval_clusters = q.assign(
            divergence_from_soft_dtw(to_medoids, eval_self, q.medoid_self_sdtw_))
        return q.labels_, eval_clusters, eval_sdtw

    def _silhouette_distance(self, eval_x, eval_sdtw) -> np.ndarray:
        """(M, M) distances between evaluation trajectories: ≥ 0, zero diagonal."""
        if self.config.silhouette == "dtw":
            from tslearn.metrics import cdist_dtw

            distance = cdist_dtw(eval_x)
        else:
            self_sdtw = np.diag(eval_sdtw).copy()
            distance = np.maximum(divergence_from_soft_dtw(eval_sdtw, self_sdtw, self_sdtw), 0.0)
        np.fill_diagonal(distance, 0.0)
        return distance

    def prepare(self, trajectories) -> np.ndarray:
        """Trajectories (N, T, d) as this scorer compares them (rounded, downsampled):
        for a q_M kept to assign new trajectories later (cc_drake.estimation)."""
        return self._prepared(np.asarray(trajectories, dtype=np.float64))

    def _prepared(self, x: np.ndarray) -> np.ndarray:
        """Rounded to the resolution grid, then downsampled."""
        resolution = self.config.resolution
        if resolution > 0.0:
            x = np.round(x / resolution) * resolution
        return self._downsampled(x)

    def _downsampled(self, x: np.ndarray) -> np.ndarray:
        """Means of `downsample` consecutive frames (a short last block is dropped)."""
        k = int(self.config.downsample)
        if k == 1:
            return x
        blocks = max(1, x.shape[1] // k)
        return x[:, : blocks * k].reshape(x.shape[0], blocks, -1, x.shape[2]).mean(axis=2)


def _check_inputs(trajectories, labels, name: str, min_count: int):
    """Validated float64 trajectories (N, T, d) and int64 labels (N,); ValueError otherwise."""
    try:
        x = np.ascontiguousarray(trajectories, dtype=np.float64)
    except (TypeError, ValueError) as error:
        raise ValueError(f"{name}_trajectories must be a numeric array (N, T, d): {error}") from None
    if x.ndim != 3 or x.shape[1] < 1 or x.shape[2] < 1:
        raise ValueError(f"{name}_trajectories must have shape (N, T, d), got {x.shape}")
    if x.shape[0] < min_count:
        raise ValueError(f"{name}_trajectories needs at least {min_count} trajectories, got {x.shape[0]}")
    z = np.asarray(labels)
    if z.ndim != 1 or z.shape[0] != x.shape[0]:
        raise ValueError(
            f"{name}_labels must have shape ({x.shape[0]},) to match {name}_trajectories, "
            f"got {z.shape}"
        )
    if z.dtype.kind not in "biuf" or set(np.unique(z).tolist()) != {0, 1}:
        raise ValueError(
            f"{name}_labels must be exactly 0/1 with both groups present, "
            f"got values {np.unique(z).tolist()[:10]}"
        )
    return x, z.astype(np.int64)


def _check_trajectories_usable(x: np.ndarray) -> None:
    """Raise _Degenerate for failed episodes, NaN/inf, or a set of equal trajectories."""
    finite = np.isfinite(x)
    if np.any(np.all(np.isnan(x), axis=(1, 2))):
        raise _Degenerate(FAILED_EPISODE)
    if not np.all(finite):
        raise _Degenerate(NON_FINITE)
    if np.all(x == x[0]):
        raise _Degenerate(IDENTICAL)


def _frozen(assignment, size: int) -> np.ndarray:
    """A read-only int64 copy of ``assignment``, or (size,) of -1 when it is None."""
    out = np.full(size, -1, dtype=np.int64) if assignment is None else np.array(assignment, np.int64)
    out.setflags(write=False)
    return out
