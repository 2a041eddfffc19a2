"""The contact study of docs/fidelity.md: scene variants against a recording of the original.

    python experiments/contact_study.py [--recording FILE.npz] [--plans 24] \\
        [--out docs/fidelity/contact_study.json]

Each variant is a :class:`cc_drake.scene.SceneConfig` (step, how the cube touches the
stage, its stiffness, the finger copies that touch the stage, the torque hold); each runs
the recording's first ``--plans`` plans under all its factor sets, and the figures of
``cc-drake fidelity`` (:func:`cc_drake.fidelity.fidelity_figures`) are kept per factor
set, with the wall time of the run (2 threads).
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

VARIANTS = {
    "before: 2 ms, hydroelastic cube, law every step": dict(
        step=0.002, cube_contact="hydroelastic", hold_torque=False),
    "4 ms, hydroelastic cube": dict(step=0.004, cube_contact="hydroelastic"),
    "4 ms, point-contact box": dict(step=0.004, cube_contact="point"),
    "4 ms, spheres 100000 N/m": dict(step=0.004, cube_stiffness=1e5),
    "4 ms, spheres 3000 N/m": dict(step=0.004, cube_stiffness=3e3),
    "4 ms, spheres 1500 N/m (default)": dict(step=0.004),
    "4 ms, spheres 1500 N/m, lower-link stage copies only": dict(step=0.004,
                                                                 finger_stage="lower"),
    "4 ms, spheres 1500 N/m, no finger-stage copies (cost only: fingers pass the table)": dict(
        step=0.004, finger_stage="none"),
}


def _config(step: float, **fields):
    from cc_drake.scene import SceneConfig

    config = SceneConfig(**fields)
    config.plant.time_step = step
    config.validate()
    return config


def _summary(figures: dict) -> dict:
    sets = figures["sets"]
    ratios = [s["median_max_displacement"]["ours"] / s["median_max_displacement"]["original"]
              for s in sets]
    return {
        "joint_rms_worst": {t: max(s["joint_rms"][t] for s in sets)
                            for t in ("upper", "middle", "lower")},
        "moved_fraction_gap_worst": figures["targets"]["moved_fraction_gap"]["worst"],
        "displacement_spearman_worst": figures["targets"]["displacement_spearman"]["worst"],
        "displacement_ratio_range": [min(ratios), max(ratios)],
        "yaw_sets_outside": figures["targets"]["yaw_ratio"]["sets_outside"],
        "failed_episodes": figures["failed_episodes"],
    }


def main(argv: list[str] | None = None) -> int:
    from cc_drake.fidelity import fidelity_figures, load_recording, replay_recording

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--recording", default=None, help="default: the shared recording")
    parser.add_argument("--plans", type=int, default=24)
    parser.add_argument("--only", default=None, help="run only the variants containing this")
    parser.add_argument("--out", type=Path, default=None)
    args = parser.parse_args(argv)
    recording = load_recording(args.recording)
    recording = recording.select(plans=range(min(args.plans, recording.num_plans)))
    variants = {name: fields for name, fields in VARIANTS.items()
                if args.only is None or args.only in name}
    configs = {name: _config(**fields) for name, fields in variants.items()}  # checked first
    done = json.loads(args.out.read_text()) if args.out and args.out.exists() else {}
    for name, config in configs.items():
        if name in done:
            continue
        start = time.perf_counter()
        ours, failed = replay_recording(recording, config=config, backend="threads", workers=2)
        figures = fidelity_figures(ours, recording, failed=failed)
        done[name] = {"fields": variants[name], "seconds": time.perf_counter() - start,
                      "summary": _summary(figures), "sets": figures["sets"]}
        print(f"{name}: {json.dumps(done[name]['summary'])}", flush=True)
        if args.out is not None:  # after each variant: an interrupted study resumes
            args.out.parent.mkdir(parents=True, exist_ok=True)
            args.out.write_text(json.dumps(done, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
