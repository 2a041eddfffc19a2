"""One node of a plan tree: an interval, its plan, and q_M to assign a new trajectory.

A node splits its interval ``[low, high]`` at the midpoint into half 0 ``[low, mid]``
and half 1 ``(mid, high]``. Its plan was searched (CEM) to separate objects drawn in the
two halves. Its *references* are that plan re-run on every fit and eval object of the
search and on new reference objects, with their halves as labels. A new trajectory
goes to the half at the smaller soft-DTW divergence D, by one of three rules
(:data:`ASSIGNMENTS`):

- ``"medoids"``: q_M as the scorer fits it, the two-medoid clustering
  (:class:`KMedoidsClustering`) of the references without labels, clusters named after
  the halves by the labels (:func:`map_clusters_to_groups`); D to a half = D to its
  medoid. The paper's q_M; its boundary falls where the two medoids are equidistant,
  which need not be the node's midpoint.
- ``"nearest"``: D to a half = D to the nearest reference of that half (1-nearest
  neighbour on the labelled references): the boundary follows the references, so it
  sits at the midpoint up to the gap between the references nearest to it (random
  draws leave gaps of a few % of the width).
- ``"threshold"``: q_M's medoids, with the boundary calibrated on the
  references' known values: the contrast s = D(x, medoid 0) - D(x, medoid 1) of the
  references is fitted by a line in the value, using the three references nearest the
  midpoint on each side, and the threshold is the line at the midpoint; s above it
  (on half 1's side) means half 1. Exact where the contrast is locally linear in the
  value (the synthetic simulator); on the real scene, where a push moves light cubes
  by 100+ mm, it need not be (docs/estimation.md).
- ``"auto"`` (the default): per node, the one of the three with the highest leave-one-out accuracy
  on the node's own references (ties: threshold, nearest, medoids; the calibrated
  boundary is placed at the midpoint, nearest's only between the references nearest
  it, and with ~20 references a half both are often perfect): each reference in turn is
  left out, the rule is refitted on the others (the medoids re-searched, the threshold
  re-calibrated, from the references' divergence matrix, so no episode is added) and
  assigns it. Only the build's data choose the rule, never a cube being estimated.

The decision's confidence is the divergence margin

    margin = |D_0 - D_1 - threshold| / (D_0 + D_1)  in [0, 1]

(the threshold is 0 except for "threshold"; a margin of 0 is on the boundary; capped
at 1). Trajectories are prepared as the scorer prepares them (rounded to its
resolution, downsampled), so q_M sees what the search saw.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cc_drake.scoring import (
    KMedoidsClustering,
    best_medoid_pair,
    divergence_from_soft_dtw,
    map_clusters_to_groups,
    self_soft_dtw,
    soft_dtw_matrix,
)

ASSIGNMENTS = ("nearest", "threshold", "medoids", "auto")
RULES = ("threshold", "nearest", "medoids")
"""The rules "auto" chooses from, in its tie order."""

__all__ = ["ASSIGNMENTS", "Decision", "NodeClassifier", "child_id", "node_ids", "split"]

ROOT = "r"


def node_ids(depth: int) -> list[str]:
    """The ids of a depth-``depth`` tree, breadth first: "r", "r0", "r1", "r00", ...

    >>> node_ids(2)
    ['r', 'r0', 'r1']
    """
    ids, level = [], [ROOT]
    for _ in range(depth):
        ids += level
        level = [child_id(node, half) for node in level for half in (0, 1)]
    return ids


def child_id(node: str, half: int) -> str:
    return f"{node}{int(half)}"


def split(interval: tuple[float, float], half: int | None = None):
    """The midpoint of ``interval``, or with ``half`` the half's interval.

    >>> split((0.0, 1.0)), split((0.0, 1.0), 1)
    (0.5, (0.5, 1.0))
    """
    low, high = interval
    mid = 0.5 * (low + high)
    if half is None:
        return mid
    return (low, mid) if half == 0 else (mid, high)


@dataclass(frozen=True)
class Decision:
    """One node's decision on one trajectory.

    node: the node's id. half: 0 or 1 (-1: not decided, the episode failed).
    margin: the divergence margin in [0, 1]. divergence: (2,) soft-DTW divergence (m²)
    to the medoids of half 0 and half 1. failure: the episode's failure reason or None.
    """

    node: str
    half: int
    margin: float
    divergence: tuple[float, float]
    failure: str | None = None

    def to_dict(self) -> dict:
        return {"node": self.node, "half": self.half, "margin": self.margin,
                "divergence": list(self.divergence), "failure": self.failure}


class NodeClassifier:
    """q_M of one node, refitted deterministically from its references.

    references: (N, T, 3) trajectories (m) of the node's plan on its reference objects;
    labels: (N,) their halves 0/1; values: (N,) their factor values and split_value the
    node's midpoint (for the "threshold" rule; without them its threshold is 0, the
    medoids' own); scorer: the :class:`cc_drake.scoring.Scorer` of the
    search (its γ, resolution and downsampling). Failed (NaN) references are left out;
    with fewer than two left, or all alike, the node is ``degenerate`` (every decision a
    tie, margin 0) and says why. ``rule_accuracy``: the leave-one-out accuracy of each
    rule on the references; ``auto_rule``: the rule "auto" applies.
    """

    def __init__(self, references, labels, *, scorer, values=None, split_value=None):
        references = np.asarray(references, dtype=np.float64)
        labels = np.asarray(labels, dtype=np.int64)
        if references.ndim != 3 or labels.shape != references.shape[:1]:
            raise ValueError(f"NodeClassifier: references {references.shape} and labels "
                             f"{labels.shape} do not match (N, T, 3) and (N,)")
        self.scorer = scorer
        self.labels = labels
        usable = ~np.any(np.isnan(references), axis=(1, 2))
        self.n_failed = int(np.count_nonzero(~usable))
        self.degenerate: str | None = None
        self._reference_self = None
        prepared = scorer.prepare(references[usable])
        if prepared.shape[0] < 2:
            self.degenerate = "fewer than two usable references"
        elif np.all(prepared == prepared[0]):
            self.degenerate = "identical references"
        self.references, self.usable = prepared, usable
        if self.degenerate is not None:
            self.medoid_indices = np.array([-1, -1])
            self.cluster_to_group = np.array([0, 1])
            self.reference_accuracy = float("nan")
            self.threshold = 0.0
            self.rule_accuracy = {rule: float("nan") for rule in RULES}
            self.auto_rule = RULES[0]
            return
        q = KMedoidsClustering(gamma=scorer.config.gamma).fit(prepared)
        self.cluster_to_group = map_clusters_to_groups(q.labels_, labels[usable])
        self.medoid_indices = np.flatnonzero(usable)[q.medoid_indices_]
        order = np.argsort(self.cluster_to_group)  # row g: the medoid of half g
        self.medoids = q.medoids_[order]
        self._medoid_self = q.medoid_self_sdtw_[order]
        self.reference_accuracy = float(np.mean(self.cluster_to_group[q.labels_]
                                                == labels[usable]))
        self.threshold = 0.0
        calibration = None
        if values is not None and split_value is not None:
            calibration = (np.asarray(values, float)[usable], float(split_value))
            # The references' divergence to the two medoids: columns of q's matrix.
            medoid_0, medoid_1 = q.medoid_indices_[order]
            contrast = q.divergence_[:, medoid_0] - q.divergence_[:, medoid_1]
            self.threshold = _line_threshold(*calibration, labels[usable], contrast)
        self.rule_accuracy = _leave_one_out(q.divergence_, labels[usable], calibration)
        self.auto_rule = max(RULES, key=lambda rule: (self.rule_accuracy[rule],
                                                      -RULES.index(rule)))

    def divergences(self, trajectories, assignment: str = "nearest", *,
                    prepared: bool = False) -> np.ndarray:
        """(M, 2) divergence (m²) of each trajectory (M, T, 3) to half 0 and half 1: to
        the medoids ("threshold", "medoids") or to the nearest reference ("nearest")."""
        assignment = self.rule(assignment)
        x = trajectories if prepared else self.scorer.prepare(trajectories)
        if self.degenerate is not None:
            return np.zeros((x.shape[0], 2))
        gamma = self.scorer.config.gamma
        self_x = self_soft_dtw(x, gamma=gamma)
        if assignment != "nearest":
            to_medoids = soft_dtw_matrix(x, self.medoids, gamma=gamma)
            return np.maximum(divergence_from_soft_dtw(to_medoids, self_x, self._medoid_self),
                              0.0)
        if self._reference_self is None:
            self._reference_self = self_soft_dtw(self.references, gamma=gamma)
        to_references = np.maximum(divergence_from_soft_dtw(
            soft_dtw_matrix(x, self.references, gamma=gamma), self_x, self._reference_self), 0.0)
        labels = self.labels[self.usable]
        return np.stack([to_references[:, labels == half].min(axis=1, initial=np.inf)
                         for half in (0, 1)], axis=1)

    def rule(self, assignment: str) -> str:
        """The rule ``assignment`` applies here: itself, or for "auto" ``auto_rule``."""
        if assignment not in ASSIGNMENTS:
            raise ValueError(f"assignment {assignment!r} is unknown; choose one of "
                             f"{', '.join(ASSIGNMENTS)}")
        return self.auto_rule if assignment == "auto" else assignment

    def decide(self, node: str, trajectories, failures=None, *,
               assignment: str = "nearest") -> list[Decision]:
        """One :class:`Decision` per trajectory (M, T, 3); ties go to half 0.

        failures: (M,) failure reasons (None for a good episode); a failed episode or a
        NaN trajectory gets half -1 and no margin.
        """
        trajectories = np.asarray(trajectories, dtype=np.float64)
        failures = [None] * len(trajectories) if failures is None else list(failures)
        good = [f is None and not np.any(np.isnan(x)) for f, x in zip(failures, trajectories,
                                                                      strict=True)]
        divergence = np.full((len(trajectories), 2), np.nan)
        if any(good):
            divergence[good] = self.divergences(trajectories[good], assignment)
        threshold = self.threshold if self.rule(assignment) == "threshold" else 0.0
        decisions = []
        for row, ok, failure in zip(divergence, good, failures, strict=True):
            if not ok:
                decisions.append(Decision(node, -1, float("nan"), (float("nan"),) * 2,
                                          failure or "non-finite trajectory"))
                continue
            contrast = float(row[0] - row[1]) - threshold
            half = int(contrast > 0.0)
            total = float(row[0] + row[1])
            margin = min(1.0, abs(contrast) / total) if 0.0 < total < np.inf else 0.0
            decisions.append(Decision(node, half, margin, (float(row[0]), float(row[1]))))
        return decisions


def _line_threshold(values, mid: float, labels, contrast) -> float:
    """The contrast D0 - D1 at the midpoint ``mid``, from a line through the references
    nearest it (3 per side; values, labels, contrast (N,)); 0 if a side has none."""
    if not np.any(labels == 0) or not np.any(labels == 1):
        return 0.0
    chosen = np.concatenate([np.flatnonzero(labels == half)[np.argsort(
        np.abs(values[labels == half] - mid))[:3]] for half in (0, 1)])
    if np.unique(values[chosen]).size < 2:
        return 0.0
    slope, intercept = np.polyfit(values[chosen], contrast[chosen], 1)
    return float(slope * mid + intercept)


def _leave_one_out(divergence, labels, calibration) -> dict[str, float]:
    """Leave-one-out accuracy of each rule of :data:`RULES` on the references.

    divergence: (N, N) soft-DTW divergence between the references (zero diagonal);
    labels: (N,) their halves; calibration: (values (N,), midpoint) for "threshold", or
    None (its threshold is then 0: the medoids' rule). Per left-out reference: nearest
    = its nearest other reference's half; medoids = the two medoids re-searched on the
    others, named by their labels; threshold = those medoids with the line re-fitted.
    """
    n = labels.size
    hits = dict.fromkeys(RULES, 0)
    for i in range(n):
        keep = np.arange(n) != i
        rest, to_rest = labels[keep], divergence[i, keep]
        if rest.min() == rest.max():
            continue  # one half left: no rule can be refitted; every rule misses
        nearest = [to_rest[rest == half].min() for half in (0, 1)]
        hits["nearest"] += int(nearest[0] > nearest[1]) == labels[i]
        among = divergence[np.ix_(keep, keep)]
        a, b = best_medoid_pair(among)
        clusters = (among[:, b] < among[:, a]).astype(np.int64)
        clusters[[a, b]] = [0, 1]
        medoids = np.array([a, b])[np.argsort(map_clusters_to_groups(clusters, rest))]
        contrast = float(to_rest[medoids[0]] - to_rest[medoids[1]])
        hits["medoids"] += int(contrast > 0.0) == labels[i]
        threshold = 0.0
        if calibration is not None:
            values, mid = calibration
            threshold = _line_threshold(values[keep], mid, rest,
                                        among[:, medoids[0]] - among[:, medoids[1]])
        hits["threshold"] += int(contrast - threshold > 0.0) == labels[i]
    return {rule: hits[rule] / n for rule in RULES}
