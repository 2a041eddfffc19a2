"""Scoring trajectories: soft-DTW divergence, the clustering function q_M, the reward.

Free of Drake: trajectories (N, T, d) from any simulator, positions in metres.

- :func:`soft_dtw_divergence_matrix`: D(x, y) = sdtw(x, y) - ½(sdtw(x, x) + sdtw(y, y)).
- :class:`KMedoidsClustering` (fast default) and :class:`TimeSeriesKMeansClustering`
  (the original's tslearn soft-DTW k-means): q_M with two clusters.
- :class:`ScorerConfig` (plain data, typed YAML) → :class:`Scorer` → :class:`ScoreResult`: C (F1), S (silhouette), R = C + k·S.
- ``DEFAULT_GAMMA``: γ in m², chosen by the study in docs/scoring.md.
"""

from cc_drake.scoring.clustering import (
    ClusteringFailed,
    KMedoidsClustering,
    TimeSeriesKMeansClustering,
    best_medoid_pair,
    map_clusters_to_groups,
)
from cc_drake.scoring.config import DEFAULT_RESOLUTION, ScorerConfig
from cc_drake.scoring.divergence import (
    DEFAULT_GAMMA,
    ORIGINAL_GAMMA,
    divergence_from_soft_dtw,
    self_soft_dtw,
    soft_dtw,
    soft_dtw_divergence_matrix,
    soft_dtw_matrix,
    soft_dtw_matrix_and_cross,
)
from cc_drake.scoring.scorer import DEGENERATE_REASONS, Scorer, ScoreResult

__all__ = [
    "DEFAULT_RESOLUTION",
    "DEFAULT_GAMMA",
    "DEGENERATE_REASONS",
    "ORIGINAL_GAMMA",
    "ClusteringFailed",
    "KMedoidsClustering",
    "ScoreResult",
    "Scorer",
    "ScorerConfig",
    "TimeSeriesKMeansClustering",
    "best_medoid_pair",
    "divergence_from_soft_dtw",
    "map_clusters_to_groups",
    "self_soft_dtw",
    "soft_dtw",
    "soft_dtw_divergence_matrix",
    "soft_dtw_matrix",
    "soft_dtw_matrix_and_cross",
]
