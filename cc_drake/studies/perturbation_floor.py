"""How far a simulator departs from itself when the cube changes by a hair: the floor
under the fidelity targets.

The fidelity figures (:mod:`cc_drake.fidelity.metrics`) compare our episodes with the
original's frame by frame. Pushing a cube with three fingers is a contact-rich, partly
chaotic motion: two runs of the *same* simulator whose cubes differ by 1 % in mass
already part after the first contacts. What the original gets against itself under such
a perturbation is the most any other simulator can be asked for on a figure that
compares single trajectories (joint-angle RMS, per-plan displacement rank): a target
tighter than the original's own floor is out of reach by construction.

:func:`floor_figures` takes two recordings of the same plans, under factor sets that
differ by a perturbation (e.g. every mass × 1.01), of one simulator, and returns the
fidelity figures of one against the other (:func:`~cc_drake.fidelity.metrics
.fidelity_figures`, the perturbed run in the place of "ours"). :func:`floor_study` does it
for the original (two recordings) and for our scene (both replayed), and sets beside them
our scene against the original at the unperturbed factors, the figure the target is
checked on.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from cc_drake.fidelity.metrics import JOINT_TYPES, fidelity_figures

__all__ = ["floor_figures", "floor_study", "format_floor"]


def floor_figures(base, perturbed) -> dict:
    """The fidelity figures of ``perturbed`` against ``base`` (same plans, factor sets in
    the same order; ValueError otherwise)."""
    if base.plans.shape != perturbed.plans.shape or not np.allclose(base.plans,
                                                                     perturbed.plans):
        raise ValueError("the two recordings hold different plans: a floor compares one "
                         "plan set under two close factor sets")
    if len(base.factor_sets) != len(perturbed.factor_sets):
        raise ValueError(f"{len(base.factor_sets)} factor sets against "
                         f"{len(perturbed.factor_sets)}: the sets must pair up in order")
    return fidelity_figures(_As(perturbed, base), base)


def _As(perturbed, base):
    """``perturbed`` with ``base``'s factor sets (the figures compare set i with set i;
    the perturbation itself is reported apart)."""
    return dataclasses.replace(perturbed, factor_sets=base.factor_sets)


def floor_study(original, original_perturbed, *, config=None, backend: str = "serial",
                workers: int | None = None) -> dict:
    """The floor of both simulators and our scene against the original.

    Args:
        original, original_perturbed: recordings of the original, same plans, factor sets
            paired in order (the second perturbed).
        config: our scene config (default: the default scene).
    Returns:
        ``{"original_floor", "ours_floor", "ours_vs_original", "perturbation",
        "lower_joint_timeline"}``: three :func:`~cc_drake.fidelity.metrics
        .fidelity_figures` dicts; per factor set, the factors that differ between the
        pair (name -> (base, perturbed)); and :func:`lower_joint_timeline` of each of
        the three comparisons.
    """
    from cc_drake.fidelity.run import replay_recording

    ours, failed = replay_recording(original, config=config, backend=backend, workers=workers)
    ours_perturbed, failed_perturbed = replay_recording(original_perturbed, config=config,
                                                        backend=backend, workers=workers)
    perturbation = []
    for a, b in zip(original.factor_sets, original_perturbed.factor_sets, strict=True):
        a, b = a.as_dict(), b.as_dict()
        perturbation.append({k: (a[k], b[k]) for k in a if a[k] != b[k]})
    return {
        "perturbation": perturbation,
        "original_floor": floor_figures(original, original_perturbed),
        "ours_floor": fidelity_figures(_As(ours_perturbed, ours), ours,
                                       failed=np.logical_or(failed, failed_perturbed)),
        "ours_vs_original": fidelity_figures(ours, original, failed=failed),
        "lower_joint_timeline": {
            "original_floor": lower_joint_timeline(original_perturbed, original),
            "ours_floor": lower_joint_timeline(ours_perturbed, ours),
            "ours_vs_original": lower_joint_timeline(ours, original)},
    }


TIMELINE_FRAMES = (10, 25, 50, 100, 150, 197)
"""The frames (4 ms each) at which :func:`lower_joint_timeline` reads the error."""
STILL_THRESHOLD = 0.001
"""A plan leaves the cube still when the reference run never moves it this far (m)."""


def lower_joint_timeline(ours, reference) -> dict:
    """When the lower joints part: per frame of :data:`TIMELINE_FRAMES`, the median and
    90th percentile over plans and factor sets of the RMS over the three fingers of the
    lower-joint angle difference (rad); and the same RMS over the whole episode for the
    plans that never move the cube ``STILL_THRESHOLD`` in ``reference`` (the fingers
    then meet only the table, or nothing)."""
    difference = (ours.q - reference.q).reshape(*ours.q.shape[:3], 3, 3)[..., 2]
    per_frame = np.sqrt(np.mean(difference**2, axis=-1))  # (F, P, T)
    cube = reference.cube_position
    still = np.max(np.linalg.norm(cube[..., :2] - cube[..., :1, :2], axis=-1),
                   axis=-1) < STILL_THRESHOLD  # (F, P)
    episode = np.sqrt(np.mean(per_frame**2, axis=-1))  # (F, P)
    return {
        "frames": {str(frame): {"median": float(np.median(per_frame[..., frame])),
                                "p90": float(np.percentile(per_frame[..., frame], 90))}
                   for frame in TIMELINE_FRAMES},
        "still_plans": int(still.sum()),
        "still_plans_median_rms": float(np.median(episode[still])) if still.any() else None,
        "moved_plans_median_rms": float(np.median(episode[~still])) if (~still).any() else None,
    }


def _worst_rms(figures: dict) -> dict:
    return {joint: max(s["joint_rms"][joint] for s in figures["sets"]) for joint in JOINT_TYPES}


def format_floor(study: dict) -> str:
    """The study's headline figures as a markdown table (worst set per figure)."""
    rows = [("the original against itself, perturbed", study["original_floor"]),
            ("our scene against itself, perturbed", study["ours_floor"]),
            ("our scene against the original", study["ours_vs_original"])]
    lines = ["| comparison | joint RMS up / mid / low, worst set (rad) | median joint RMS low, "
             "over sets (rad) | displacement Spearman, worst set | median | moved-fraction "
             "gap, worst |",
             "|---|---|---|---|---|---|"]
    for name, figures in rows:
        worst = _worst_rms(figures)
        low = float(np.median([s["joint_rms"]["lower"] for s in figures["sets"]]))
        spearman = [s["displacement_spearman"] for s in figures["sets"]]
        gap = max(abs(s["moved_fraction"]["ours"] - s["moved_fraction"]["original"])
                  for s in figures["sets"])
        lines.append(f"| {name} | {worst['upper']:.3f} / {worst['middle']:.3f} / "
                     f"{worst['lower']:.3f} | {low:.3f} | {np.nanmin(spearman):.2f} | "
                     f"{np.nanmedian(spearman):.2f} | {gap:.2f} |")
    timeline = study.get("lower_joint_timeline")
    if timeline:
        frames = list(next(iter(timeline.values()))["frames"])
        lines += ["", "Lower joints, median [90th percentile] over plans and sets of the RMS "
                  "over fingers, at frame (4 ms each):", "",
                  "| comparison | " + " | ".join(frames) + " | plans the cube stays still "
                  "(median episode RMS) | the others |",
                  "|---|" + "---|" * (len(frames) + 2)]
        for (name, _), key in zip(rows, ("original_floor", "ours_floor", "ours_vs_original"),
                                  strict=True):
            t = timeline[key]
            cells = " | ".join(f"{t['frames'][f]['median']:.3f} [{t['frames'][f]['p90']:.3f}]"
                               for f in frames)
            still = ("—" if t["still_plans_median_rms"] is None
                     else f"{t['still_plans']}: {t['still_plans_median_rms']:.3f}")
            moved = ("—" if t["moved_plans_median_rms"] is None
                     else f"{t['moved_plans_median_rms']:.3f}")
            lines.append(f"| {name} | {cells} | {still} | {moved} |")
    return "\n".join(lines) + "\n"
