"""The fidelity benchmark: a recording's plans and factor sets run on our scene, compared.

:func:`replay_recording` runs every plan of a recording under every factor set on our
Drake scene and returns our episodes as a recording of the same format;
:func:`run_fidelity` compares them (:mod:`cc_drake.fidelity.metrics`) and writes a
results folder: ``fidelity.json`` (every figure and target), ``fidelity.md`` (a
table per factor set), ``ours.npz`` (our episodes, in the recording's format) and
``plots/`` (joint traces and cube paths, original beside ours, for a few plans), then
``manifest.json`` (every file's size and SHA-256; :mod:`cc_drake.experiment.manifest`).
"""

from __future__ import annotations

import dataclasses
import time
from pathlib import Path

import numpy as np

from cc_drake.episode import CUBE_POSITION, CUBE_QUATERNION
from cc_drake.fidelity.metrics import (
    JOINT_TYPES,
    TARGETS,
    fidelity_figures,
    split_agreement,
    split_layout,
)
from cc_drake.fidelity.recording import Recording, load_recording


@dataclasses.dataclass(frozen=True)
class FidelityReport:
    """A finished fidelity run: our episodes, the figures and where they were written."""

    ours: Recording
    figures: dict
    out: Path | None


def replay_recording(recording: Recording, *, config=None, backend: str = "serial",
                     workers: int | None = None) -> tuple[Recording, np.ndarray]:
    """Our episodes of ``recording``'s plans under its factor sets.

    Returns:
        ``(ours, failed)``: a :class:`Recording` (no ``tips``), and (F, P) bool.
    """
    from cc_drake.rollout import RolloutEngine

    with RolloutEngine(recording.factor_sets, backend=backend, workers=workers,
                       config=config) as engine:
        results = engine.run(recording.plans)
    cube = np.stack([r.cube_states for r in results], axis=1)  # (F, P, T, 13)
    robot = np.stack([r.robot_states for r in results], axis=1)  # (F, P, T, 18)
    failed = np.stack([r.failed for r in results], axis=1)
    quaternion_wxyz = cube[..., CUBE_QUATERNION]
    ours = Recording(
        plans=recording.plans, factor_sets=recording.factor_sets,
        cube_position=cube[..., CUBE_POSITION],
        cube_quaternion_xyzw=np.concatenate([quaternion_wxyz[..., 1:], quaternion_wxyz[..., :1]],
                                            axis=-1),
        q=robot[..., :9], v=robot[..., 9:], source="cc-drake",
    )
    return ours, failed


def run_fidelity(*, recording: str | Path | Recording | None = None, out: str | Path | None = None,
                 config=None, sets=None, plans=None, backend: str = "serial",
                 workers: int | None = None, plot_plans: int = 3,
                 split: bool = False) -> FidelityReport:
    """Runs the fidelity benchmark and (with ``out``) writes its folder.

    Args:
        recording: a :class:`Recording` or a path (``None``: the shared recording).
        out: the results folder, created if needed; ``None`` writes nothing.
        config: the :class:`cc_drake.scene.SceneConfig` to run (``None``: defaults).
        sets, plans: indices of the factor sets and plans to run (``None``: all).
        backend, workers: as for :class:`cc_drake.rollout.RolloutEngine`.
        plot_plans: how many plans get joint-trace and path plots per factor set.
        split: require a split recording (6 low + 6 high cubes of one factor; ValueError
            otherwise, before any simulation). A split recording gets the method-level
            figures either way: each plan's reward by our scorer (fit on the even cubes,
            evaluated on the odd ones) on both simulators' trajectories, their rank
            agreement, and each simulator's own split-half reliability (halves swapped).
    """
    if not isinstance(recording, Recording):
        recording = load_recording(recording)
    if sets is not None or plans is not None:
        recording = recording.select(sets=sets, plans=plans)
    layout = _SplitLayout(recording, required=split)  # refused before any simulation
    out = None if out is None else Path(out)
    if out is not None:
        from cc_drake.experiment.manifest import remove_manifest

        out.mkdir(parents=True, exist_ok=True)
        remove_manifest(out)  # the folder is unfinished until the new manifest is written
    start = time.perf_counter()
    ours, failed = replay_recording(recording, config=config, backend=backend, workers=workers)
    seconds = time.perf_counter() - start
    figures = fidelity_figures(ours, recording, failed=failed)
    if layout is not None:
        from cc_drake.scoring import Scorer

        factor, threshold = layout
        figures["split"] = split_agreement(ours, recording, factor=factor, threshold=threshold,
                                           scorer=Scorer())
        figures["targets"]["split_agreement"] = _SplitTarget(figures["split"])
        figures["passed"] = all(target["passed"] for target in figures["targets"].values())
    figures["recording"] = recording.source
    figures["episodes"] = int(failed.size)
    figures["seconds"] = seconds
    figures["failures"] = [
        {"set": int(i), "plan": int(j)} for i, j in np.argwhere(failed)
    ]
    if out is not None:
        from cc_drake.fidelity.plots import write_fidelity_plots
        from cc_drake.files import write_json_atomic, write_text_atomic

        write_json_atomic(out / "fidelity.json", figures)
        write_text_atomic(out / "fidelity.md", format_fidelity(figures))
        ours.save(out / "ours.npz")
        write_fidelity_plots(ours, recording, out / "plots", plans_per_set=plot_plans)
        from cc_drake.experiment.manifest import write_manifest

        write_manifest(out)  # last: every file with its size and SHA-256
    return FidelityReport(ours=ours, figures=figures, out=out)


def _SplitLayout(recording: Recording, *, required: bool):
    """The recording's ``(factor, threshold)`` if it is a split recording (6 low + 6 high
    cubes of one factor); ``None`` if not, or ValueError when ``required``."""
    try:
        return split_layout(recording.factor_sets, recording.source)
    except ValueError:
        if required:
            raise
        return None


def _SplitTarget(split: dict) -> dict:
    limit = TARGETS["split_agreement"]
    worst = split["ratio_to_original_self"]
    return {"worst": worst, "limit": limit, "factor": split["factor"],
            "passed": bool(np.isfinite(worst) and worst >= limit)}


def _SetName(factors: dict) -> str:
    from cc_drake.fidelity.recording import ORIGINAL_DEFAULTS

    changed = [f"{k} {v:g}" for k, v in factors.items() if not np.isclose(v, ORIGINAL_DEFAULTS[k])]
    return ", ".join(changed) or "defaults"


def _Met(target: dict) -> str:
    if target["passed"]:
        return "yes"
    return "undefined (NaN)" if not np.isfinite(target["worst"]) else "**no**"


def format_fidelity(figures: dict) -> str:
    """The figures as Markdown: one row per factor set, then the separations and targets."""
    lines = [f"# Fidelity against `{figures.get('recording', '?')}`", "",
             "| factor set | joint RMS up/mid/low (rad) | speed ratio up/mid/low | "
             "moved > 1 cm ours / orig | median max disp. ours / orig (mm) | Spearman disp. | "
             "median final yaw ours / orig (rad) | median max sink ours / orig (mm) |",
             "|---|---|---|---|---|---|---|---|"]
    for s in figures["sets"]:
        rms = "/".join(f"{s['joint_rms'][t]:.3f}" for t in JOINT_TYPES)
        ratio = ("/".join(f"{s['max_joint_speed']['ratio'][t]:.2f}" for t in JOINT_TYPES)
                 if "max_joint_speed" in s else "-")
        moved, disp = s["moved_fraction"], s["median_max_displacement"]
        lines.append(
            f"| {_SetName(s['factors'])} | {rms} | {ratio} | {moved['ours']:.2f} / "
            f"{moved['original']:.2f} | {1e3 * disp['ours']:.1f} / {1e3 * disp['original']:.1f} "
            f"| {s['displacement_spearman']:.2f} | {s['median_final_yaw']['ours']:.3f} / "
            f"{s['median_final_yaw']['original']:.3f} | {1e3 * s['median_max_sink']['ours']:.2f} / "
            f"{1e3 * s['median_max_sink']['original']:.2f} |")
    if figures["separations"]:
        lines += ["", "| separation by | sets | median ours / orig (mm) | Spearman |",
                  "|---|---|---|---|"]
        for name, sep in figures["separations"].items():
            lines.append(f"| {name} {sep['values'][0]:g} vs {sep['values'][1]:g} | "
                         f"{sep['sets'][0]}, {sep['sets'][1]} | {1e3 * sep['median_ours']:.1f} / "
                         f"{1e3 * sep['median_original']:.1f} | {sep['spearman']:.2f} |")
    if "split" in figures:
        split = figures["split"]
        lines += ["", f"Method level ({split['factor']} split at {split['threshold']:g}, our "
                  "scorer, fit on the even cubes, evaluated on the odd ones): per-plan reward "
                  f"rank agreement across simulators {split['spearman']:.2f}; split-half "
                  f"reliability, original {split['original_self_spearman']:.2f}, ours "
                  f"{split['ours_self_spearman']:.2f}; agreement / original reliability "
                  f"{split['ratio_to_original_self']:.2f}."]
    lines += ["", "| target | worst | limit | met |", "|---|---|---|---|"]
    for name, target in figures["targets"].items():
        lines.append(f"| {name} | {target['worst']:.3g} | {target['limit']} | "
                     f"{_Met(target)} |")
    lines += ["", f"{figures.get('episodes', '?')} episodes, {figures['failed_episodes']} failed, "
              f"{figures.get('seconds', float('nan')):.1f} s."]
    return "\n".join(lines) + "\n"
