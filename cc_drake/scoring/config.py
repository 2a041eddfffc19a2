"""The scorer's settings, :class:`ScorerConfig`: plain data for Drake's typed YAML.

This module deliberately does not use ``from __future__ import annotations``: Drake's
``yaml_load_typed`` reads the field types from the class.
"""

import dataclasses

from cc_drake.checks import is_number
from cc_drake.scoring.divergence import DEFAULT_GAMMA, ORIGINAL_GAMMA, _check_gamma

__all__ = ["DEFAULT_GAMMA", "DEFAULT_RESOLUTION", "ORIGINAL_GAMMA", "ScorerConfig"]

DEFAULT_RESOLUTION = 1e-4
"""Positions are rounded to 0.1 mm before scoring (see :attr:`ScorerConfig.resolution`)."""


@dataclasses.dataclass
class ScorerConfig:
    """How plans are scored: the config of :class:`cc_drake.scoring.Scorer` (``Scorer(config)``).

    Attributes:
        gamma: soft-DTW smoothing γ, m² (positions are in metres).
        clustering: ``"kmedoids"`` (two medoids of the divergence matrix, the default)
            or ``"tslearn"`` (the original's soft-DTW k-means).
        silhouette: ``"divergence"`` (on the soft-DTW divergence) or ``"dtw"`` (the
            original's, on DTW distances).
        silhouette_weight: k in R = C + k·S.
        downsample: average every ``downsample`` frames before scoring (1: none).
        resolution: round positions to this grid (m) first, like a tracker's resolution
            (0: none). The default 0.1 mm matters: a simulated cube at rest sinks into its
            compliant contact by a few micrometres that depend on its weight, so without
            it a plan that never touches the cubes "separates" light from heavy by sinking
            depth alone (C = 1, S = 0.95 seen); rounded, such cubes are identical and
            score the worst result.
    """

    gamma: float = DEFAULT_GAMMA
    clustering: str = "kmedoids"
    silhouette: str = "divergence"
    silhouette_weight: float = 0.1
    downsample: int = 1
    resolution: float = DEFAULT_RESOLUTION

    def __post_init__(self) -> None:
        self.validate()

    def validate(self) -> None:
        """ValueError naming the first invalid setting (run again after a typed-YAML
        load, which sets the fields after construction)."""
        _check_gamma(self.gamma)
        if self.clustering not in ("kmedoids", "tslearn"):
            raise ValueError(f'clustering must be "kmedoids" or "tslearn", got {self.clustering!r}')
        if self.silhouette not in ("divergence", "dtw"):
            raise ValueError(f'silhouette must be "divergence" or "dtw", got {self.silhouette!r}')
        weight = self.silhouette_weight
        if not (is_number(weight) and weight >= 0.0):
            raise ValueError(f"silhouette_weight must be finite and ≥ 0, got {weight!r}")
        if not (is_number(self.downsample) and int(self.downsample) == self.downsample
                and self.downsample >= 1):
            raise ValueError(f"downsample must be an integer ≥ 1, got {self.downsample!r}")
        resolution = self.resolution
        if not (is_number(resolution) and resolution >= 0.0):
            raise ValueError(f"resolution must be finite and ≥ 0 (m), got {resolution!r}")

    @classmethod
    def original(cls, *, silhouette_weight: float = 0.1) -> "ScorerConfig":
        """The original system's recipe (the paper's scorer as far as it is known,
        docs/scoring.md): tslearn soft-DTW k-means, γ 0.5, DTW silhouette. The 0.1 mm
        rounding stays: it removes an artefact of our compliant contact (a resting cube
        sinks by weight-dependent micrometres), not a choice of the paper's scorer."""
        return cls(gamma=ORIGINAL_GAMMA, clustering="tslearn", silhouette="dtw",
                   silhouette_weight=silhouette_weight)
