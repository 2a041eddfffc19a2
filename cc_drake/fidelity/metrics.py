"""How closely one recording (ours) follows another (the original's): the fidelity figures.

All functions take the arrays of two :class:`~cc_drake.fidelity.recording.Recording`
objects with the same plans and factor sets, and no Drake. Per factor set, over plans:

- ``joint_rms``: per joint type (upper, middle, lower), the median over plans of the
  RMS difference of the joint angles over the episode and the three fingers, rad;
- ``max_joint_speed``: per joint type, the median over plans of the largest joint
  speed, rad/s, for both, and their ratio (ours / original's);
- ``moved_fraction``: the fraction of plans that move the cube more than 1 cm
  horizontally from where it stood, for both;
- ``median_max_displacement``: the median over plans of that largest horizontal
  displacement, m, for both;
- ``displacement_spearman``: the rank correlation of per-plan largest displacement;
- ``median_final_yaw``: the median over plans of the cube's |yaw| at the end, rad,
  for both (how much the cube turned: what spinning friction acts on);
- ``median_max_sink``: the median over plans of how far, at most, the cube's centre
  goes below half its edge from 200 ms on (after a small cube's drop), m, for both: how
  far a finger presses the cube into the table (the original's contact is soft).

Across factor sets, per factor that two sets differ in alone (e.g. light versus
heavy): the per-plan *separation* (the RMS distance between the two sets' cube paths)
and the rank correlation of that separation between ours and the original's.
"""

from __future__ import annotations

import numpy as np
from scipy.stats import spearmanr

from cc_drake.factors import FACTOR_NAMES

JOINT_TYPES = ("upper", "middle", "lower")
MOVED_THRESHOLD = 0.01
"""A plan moves the cube when it pushes it more than this far (m) horizontally."""

TARGETS = {
    "joint_rms": 0.05,
    "joint_speed_ratio": 1.25,
    "moved_fraction_gap": 0.15,
    "displacement_spearman": 0.5,
    "separation_spearman": 0.5,
    "displacement_ratio": 1.25,
    "yaw_ratio": 2.0,
    "yaw_gap": 0.02,
    "split_agreement": 0.8,
}
"""The fidelity benchmark's targets: joint RMS <= 0.05 rad per joint type, median max
joint speed within x1.25, moved fraction within +-0.15, Spearman >= 0.5, median max
displacement within x1.25 of the original's, median final |yaw| within x2 of the
original's or 0.02 rad of it; on a split recording, the per-plan reward rank agreement
across simulators at least 0.8 x the original's own split-half reliability."""


def joint_rms(q_ours: np.ndarray, q_original: np.ndarray) -> np.ndarray:
    """(P, 3) RMS joint-angle difference per plan and joint type, rad.

    Args:
        q_ours, q_original: (P, T, 9) joint angles, fingers x [upper, middle, lower].
    """
    difference = (q_ours - q_original).reshape(*q_ours.shape[:2], 3, 3)
    return np.sqrt(np.mean(difference**2, axis=(1, 2)))


def max_joint_speed(v: np.ndarray) -> np.ndarray:
    """(P, 3) largest joint speed per plan and joint type over fingers and frames, rad/s."""
    return np.max(np.abs(v.reshape(*v.shape[:2], 3, 3)), axis=(1, 2))


def max_displacement(cube_position: np.ndarray) -> np.ndarray:
    """(P,) largest horizontal distance (m) of the cube from the table centre.

    The cube starts at (0, 0): measured from there, not from the first frame, so
    that a push within the first step counts.
    """
    return np.max(np.hypot(cube_position[..., 0], cube_position[..., 1]), axis=-1)


def final_yaw(quaternion_xyzw: np.ndarray) -> np.ndarray:
    """(P,) |yaw| (rad) of the cube at the last frame, from (P, T, 4) quaternions (x, y, z, w)."""
    x, y, z, w = np.moveaxis(quaternion_xyzw[:, -1], -1, 0)
    return np.abs(np.arctan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z)))


SINK_FROM_FRAME = 50
"""Frames before the sink is measured (200 ms: a 0.05 m cube has dropped and settled)."""


def max_sink(cube_position: np.ndarray, size: float) -> np.ndarray:
    """(P,) the largest depth (m) of the cube's centre below ``size / 2``, from frame 50 on."""
    return np.maximum(size / 2.0 - cube_position[..., SINK_FROM_FRAME:, 2], 0.0).max(axis=-1)


def spearman(a: np.ndarray, b: np.ndarray) -> float:
    """Spearman's rank correlation, NaN when either side is constant."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if len(a) < 3 or np.ptp(a) == 0 or np.ptp(b) == 0:
        return float("nan")
    return float(spearmanr(a, b).statistic)


def factor_set_figures(ours, original, index: int) -> dict:
    """The figures of factor set ``index`` (see the module docstring).

    Args:
        ours, original: recordings with the same plans and factor sets; ``v`` may be
            ``None`` on either side (the speed figures are then left out).
    """
    figures = {"factors": original.factor_sets[index].as_dict()}
    rms = np.median(joint_rms(ours.q[index], original.q[index]), axis=0)
    figures["joint_rms"] = dict(zip(JOINT_TYPES, rms.tolist(), strict=True))
    if ours.v is not None and original.v is not None:
        speed_ours = np.median(max_joint_speed(ours.v[index]), axis=0)
        speed_original = np.median(max_joint_speed(original.v[index]), axis=0)
        figures["max_joint_speed"] = {
            "ours": dict(zip(JOINT_TYPES, speed_ours.tolist(), strict=True)),
            "original": dict(zip(JOINT_TYPES, speed_original.tolist(), strict=True)),
            "ratio": dict(zip(JOINT_TYPES, (speed_ours / speed_original).tolist(), strict=True)),
        }
    d_ours = max_displacement(ours.cube_position[index])
    d_original = max_displacement(original.cube_position[index])
    figures["moved_fraction"] = {"ours": float(np.mean(d_ours > MOVED_THRESHOLD)),
                                 "original": float(np.mean(d_original > MOVED_THRESHOLD))}
    figures["median_max_displacement"] = {"ours": float(np.median(d_ours)),
                                          "original": float(np.median(d_original))}
    figures["displacement_spearman"] = spearman(d_ours, d_original)
    size = original.factor_sets[index].size
    figures["median_max_sink"] = {
        "ours": float(np.median(max_sink(ours.cube_position[index], size))),
        "original": float(np.median(max_sink(original.cube_position[index], size)))}
    figures["median_final_yaw"] = {
        "ours": float(np.median(final_yaw(ours.cube_quaternion_xyzw[index]))),
        "original": float(np.median(final_yaw(original.cube_quaternion_xyzw[index])))}
    return figures


def separation_pairs(factor_sets) -> list[tuple[str, int, int]]:
    """``(factor, low set, high set)`` for each factor that some sets differ in alone.

    Among the sets that agree on every other factor with the set holding that
    factor's smallest value, the pair of the smallest and largest value is taken.
    """
    pairs = []
    values = np.array([[f.as_dict()[name] for name in FACTOR_NAMES] for f in factor_sets])
    for column, name in enumerate(FACTOR_NAMES):
        others = np.delete(values, column, axis=1)
        best = None
        for i in range(len(values)):
            same = np.flatnonzero(np.all(np.isclose(others, others[i]), axis=1))
            if len(same) < 2 or np.ptp(values[same, column]) == 0:
                continue
            low = int(same[np.argmin(values[same, column])])
            high = int(same[np.argmax(values[same, column])])
            spread = values[high, column] - values[low, column]
            if best is None or spread > best[0]:
                best = (spread, low, high)
        if best is not None:
            pairs.append((name, best[1], best[2]))
    return pairs


def separation(cube_position: np.ndarray, low: int, high: int) -> np.ndarray:
    """(P,) RMS distance (m) over the episode between the cube paths of two factor sets."""
    gap = cube_position[high] - cube_position[low]
    return np.sqrt(np.mean(np.sum(gap**2, axis=-1), axis=-1))


def fidelity_figures(ours, original, *, failed=None) -> dict:
    """Every figure of the fidelity benchmark, and which targets hold.

    Args:
        ours, original: recordings of the same plans and factor sets.
        failed: (F, P) bool, our failed episodes (counted; a failure fails the run).
    Returns:
        ``{"sets": [...], "separations": {factor: {...}}, "targets": {...},
        "failed_episodes": n, "passed": bool}``.
    """
    if ours.plans.shape != original.plans.shape or not np.allclose(ours.plans, original.plans):
        raise ValueError("fidelity: the two recordings do not hold the same plans")
    if ours.factor_sets != original.factor_sets:
        raise ValueError("fidelity: the two recordings do not hold the same factor sets")
    sets = [factor_set_figures(ours, original, i) for i in range(original.num_sets)]
    separations = {}
    for name, low, high in separation_pairs(original.factor_sets):
        s_ours = separation(ours.cube_position, low, high)
        s_original = separation(original.cube_position, low, high)
        separations[name] = {
            "sets": [low, high],
            "values": [getattr(original.factor_sets[i], name) for i in (low, high)],
            "median_ours": float(np.median(s_ours)),
            "median_original": float(np.median(s_original)),
            "spearman": spearman(s_ours, s_original),
        }
    failed_count = 0 if failed is None else int(np.sum(failed))
    targets = _Targets(sets, separations, failed_count)
    return {"sets": sets, "separations": separations, "targets": targets,
            "failed_episodes": failed_count,
            "passed": all(target["passed"] for target in targets.values())}


def _Targets(sets: list[dict], separations: dict, failed_count: int) -> dict:
    """Each target: its worst value over factor sets and whether it holds."""
    rms = max(max(s["joint_rms"].values()) for s in sets)
    targets = {"joint_rms": {"worst": rms, "limit": TARGETS["joint_rms"],
                             "passed": rms <= TARGETS["joint_rms"]}}
    ratios = [r for s in sets if "max_joint_speed" in s for r in s["max_joint_speed"]["ratio"].values()]
    if ratios:
        worst = max(max(ratios), 1.0 / min(ratios))
        targets["joint_speed_ratio"] = {"worst": worst, "limit": TARGETS["joint_speed_ratio"],
                                        "passed": worst <= TARGETS["joint_speed_ratio"]}
    gap = max(abs(s["moved_fraction"]["ours"] - s["moved_fraction"]["original"]) for s in sets)
    targets["moved_fraction_gap"] = {"worst": gap, "limit": TARGETS["moved_fraction_gap"],
                                     "passed": gap <= TARGETS["moved_fraction_gap"] + 1e-12}
    rho = [s["displacement_spearman"] for s in sets]
    worst_rho = float(np.nanmin(rho)) if np.any(np.isfinite(rho)) else float("nan")
    targets["displacement_spearman"] = {
        "worst": worst_rho, "limit": TARGETS["displacement_spearman"],
        "passed": bool(np.isfinite(worst_rho) and worst_rho >= TARGETS["displacement_spearman"])}
    if "mass" in separations:
        rho_mass = separations["mass"]["spearman"]
        targets["separation_spearman"] = {
            "worst": rho_mass, "limit": TARGETS["separation_spearman"], "factor": "mass",
            "passed": bool(np.isfinite(rho_mass) and rho_mass >= TARGETS["separation_spearman"])}
    ratios = [_Ratio(s["median_max_displacement"]) for s in sets]
    targets["displacement_ratio"] = {"worst": max(ratios), "limit": TARGETS["displacement_ratio"],
                                     "passed": max(ratios) <= TARGETS["displacement_ratio"]}
    yaw_ok = [_Ratio(s["median_final_yaw"]) <= TARGETS["yaw_ratio"]
              or abs(s["median_final_yaw"]["ours"] - s["median_final_yaw"]["original"])
              <= TARGETS["yaw_gap"] for s in sets]
    worst_yaw = max(_Ratio(s["median_final_yaw"]) for s in sets)
    targets["yaw_ratio"] = {"worst": worst_yaw, "limit": TARGETS["yaw_ratio"],
                            "sets_outside": int(len(sets) - sum(yaw_ok)), "passed": all(yaw_ok)}
    targets["no_failed_episodes"] = {"worst": failed_count, "limit": 0,
                                     "passed": failed_count == 0}
    return targets


def _Ratio(pair: dict) -> float:
    """max(ours / original, original / ours) of a ``{"ours", "original"}`` pair (inf at 0)."""
    a, b = pair["ours"], pair["original"]
    if a <= 0 or b <= 0:
        return 1.0 if a == b else float("inf")
    return max(a / b, b / a)


SPLIT_GROUP = 6
"""Cubes per group in a split recording (6 low + 6 high)."""


def split_layout(factor_sets, source: str = "recording") -> tuple[str, float]:
    """``(factor, threshold)`` of a split recording, or ValueError naming what is wrong.

    A split recording holds 12 factor sets that differ in one factor alone: 6 cubes
    below a threshold then 6 above it (``mass_split_runs.npz``'s layout); the threshold
    is the midpoint between the two groups.
    """
    if len(factor_sets) != 2 * SPLIT_GROUP:
        raise ValueError(f"{source}: a split recording holds {2 * SPLIT_GROUP} factor sets "
                         f"({SPLIT_GROUP} low + {SPLIT_GROUP} high), this one {len(factor_sets)}")
    values = np.array([[f.as_dict()[name] for name in FACTOR_NAMES] for f in factor_sets])
    varying = [name for column, name in enumerate(FACTOR_NAMES) if np.ptp(values[:, column]) > 0]
    if len(varying) != 1:
        raise ValueError(f"{source}: the factor sets of a split recording differ in one factor "
                         f"alone; these differ in {varying or 'none'}")
    (factor,) = varying
    column = values[:, FACTOR_NAMES.index(factor)]
    low, high = column[:SPLIT_GROUP], column[SPLIT_GROUP:]
    if not np.max(low) < np.min(high):
        raise ValueError(f"{source}: a split recording's first {SPLIT_GROUP} cubes must all "
                         f"have a lower {factor} than its last {SPLIT_GROUP}")
    return factor, float((np.max(low) + np.min(high)) / 2.0)


def split_rewards(recording, *, factor: str, threshold: float, scorer) -> np.ndarray:
    """(P,) the scorer's reward R of each plan on a recording of two groups of cubes.

    The cubes whose ``factor`` is below ``threshold`` are group 0, the others group 1;
    q_M is fitted on the even-numbered factor sets and the odd ones are evaluated (the
    split of ``mass_split_runs.npz``: 6 light and 6 heavy cubes).
    """
    values = np.array([getattr(f, factor) for f in recording.factor_sets])
    labels = (values >= threshold).astype(int)
    fit, evaluate = np.arange(0, len(values), 2), np.arange(1, len(values), 2)
    if len(set(labels[fit])) < 2 or len(set(labels[evaluate])) < 2:
        raise ValueError(f"{recording.source}: the fit and evaluation halves must both hold "
                         f"cubes below and above {factor} = {threshold}")
    positions = recording.cube_position
    return np.array([
        scorer.score(positions[fit, p], labels[fit], positions[evaluate, p], labels[evaluate]).reward
        for p in range(recording.num_plans)])


def split_agreement(ours, original, *, factor: str, threshold: float, scorer) -> dict:
    """Do plans rank alike under the method on both scenes? Spearman of per-plan reward,
    beside the original's agreement with itself (fit and evaluation halves swapped)."""
    r_ours = split_rewards(ours, factor=factor, threshold=threshold, scorer=scorer)
    r_original = split_rewards(original, factor=factor, threshold=threshold, scorer=scorer)
    order = np.r_[np.arange(1, original.num_sets, 2),
                  np.arange(0, original.num_sets, 2)].reshape(2, -1).T.ravel()
    swapped = original.select(sets=order)
    r_swapped = split_rewards(swapped, factor=factor, threshold=threshold, scorer=scorer)
    r_ours_swapped = split_rewards(ours.select(sets=order), factor=factor,
                                   threshold=threshold, scorer=scorer)
    agreement = spearman(r_ours, r_original)
    reliability = spearman(r_swapped, r_original)
    return {"factor": factor, "threshold": threshold,
            "spearman": agreement,
            "original_self_spearman": reliability,
            "ours_self_spearman": spearman(r_ours_swapped, r_ours),
            "ratio_to_original_self": agreement / reliability if reliability > 0 else float("nan"),
            "median_reward": {"ours": float(np.median(r_ours)),
                              "original": float(np.median(r_original))},
            "rewards": {"ours": r_ours.tolist(), "original": r_original.tolist()}}
