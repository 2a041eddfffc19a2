"""``cc-drake fidelity``: does our scene push the cube the way the original's does?

Everything is checked before any simulation (the recording, the indices, the config's
every value, Drake's enums included); one run at a time writes into ``--out``
(:class:`~cc_drake.experiment.lock.FolderLock`), and its ``manifest.json`` is written
last (``cc-drake verify`` checks it). A target that could not be computed (a NaN, e.g.
a rank correlation over fewer than two plans or constant displacements) is named on
stderr and the exit code is 1.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path


def _Indices(text: str | None, name: str):
    if text is None:
        return None
    try:
        values = [int(part) for part in text.split(",") if part.strip()]
    except ValueError:
        raise ValueError(f"--{name} {text!r}: must be comma-separated integers, e.g. 0,2,5") from None
    if not values:
        raise ValueError(f"--{name} {text!r}: give at least one index")
    return values


def add_parser(subparsers) -> None:
    from cc_drake.rollout import DEFAULT_WORKERS

    parser = subparsers.add_parser(
        "fidelity",
        help="compare our scene with a recording of the original, frame by frame",
        description="Runs a recording's plans under its factor sets on our Drake scene and "
        "reports, per factor set: the joint-angle RMS difference per joint type, the joint "
        "speed ratio, the fraction of plans moving the cube > 1 cm (both), the median max "
        "displacement (both), the rank correlation of per-plan max displacement, and, across "
        "sets, the rank correlation of the per-plan separation (e.g. light versus heavy). "
        "Writes fidelity.json, fidelity.md, ours.npz, plots/ (unless --plot-plans 0) and "
        "manifest.json into --out. Exit 1 if a target is undefined (NaN).",
    )
    parser.add_argument("--recording", type=Path, default=None,
                        help="an .npz recording (default: the shipped recording of the "
                        "original CausalWorld scene, 48 plans x 8 factor sets)")
    parser.add_argument("--out", type=Path, default=Path("results/fidelity"),
                        help="results folder (default: results/fidelity)")
    parser.add_argument("--sets", default=None, help="factor-set indices to run, e.g. 0,2")
    parser.add_argument("--plans", default=None, help="plan indices to run, e.g. 0,1,2")
    parser.add_argument("--backend", choices=("serial", "threads", "processes"),
                        default="processes")
    parser.add_argument("--workers", type=int, default=None,
                        help=f"rollout workers (default {DEFAULT_WORKERS}; 1 for serial)")
    parser.add_argument("--plot-plans", type=int, default=3,
                        help="plans per factor set in the plots (0: no plots)")
    parser.add_argument("--config", type=Path, default=None, dest="config_file",
                        metavar="FILE.yaml",
                        help="run the scene of this experiment config (its scene: section, "
                        "e.g. a results folder's config.yaml; default: the default scene)")
    parser.add_argument("--link-drag", choices=("exact", "joint", "none"), default=None,
                        help="Bullet's link damping model (default: the scene's)")
    parser.add_argument("--split", action="store_true",
                        help="require a split recording (6 low + 6 high cubes of one factor, "
                        "e.g. mass_split_runs.npz) and report the method-level figures: the "
                        "per-plan reward rank agreement across simulators and each one's "
                        "split-half reliability (given for any split recording)")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from cc_drake.experiment.lock import FolderLock
    from cc_drake.fidelity import format_fidelity, run_fidelity
    from cc_drake.rollout import check_backend

    workers = check_backend(args.backend, args.workers)
    if args.plot_plans < 0:
        raise ValueError(f"--plot-plans must be >= 0, got {args.plot_plans}")
    recording = _Recording(args)  # every problem named before any simulation
    config = None
    if args.config_file is not None:
        from cc_drake.experiment.config import load_config

        config = load_config(args.config_file).scene
    if args.link_drag is not None:
        from cc_drake.scene import SceneConfig

        config = config if config is not None else SceneConfig()
        config.link_drag = args.link_drag
    try:
        args.out.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise PermissionError(f"output folder {args.out} is not writable: {error}") from None
    with FolderLock(args.out):
        report = run_fidelity(recording=recording, out=args.out, config=config,
                              backend=args.backend, workers=workers,
                              plot_plans=args.plot_plans, split=args.split)
    print(format_fidelity(report.figures), end="")
    written = ["fidelity.json", "fidelity.md", "ours.npz"]
    if any((args.out / "plots").glob("*")) and args.plot_plans > 0:
        written.append("plots/")
    print(f"Written to {args.out}/ ({', '.join(written + ['manifest.json'])})")
    undefined = [name for name, target in report.figures["targets"].items()
                 if not math.isfinite(target["worst"])]
    if undefined:
        print(f"cc-drake fidelity: target(s) {', '.join(undefined)} undefined (NaN): a rank "
              "correlation needs at least two plans whose displacements differ; run more "
              "plans (--plans)", file=sys.stderr)
        return 1
    return 0


def _Recording(args: argparse.Namespace):
    """The recording to run (with --sets / --plans applied); ValueError naming the file
    for one that is not a recording (:func:`cc_drake.fidelity.load_recording`)."""
    from cc_drake.fidelity import load_recording

    recording = load_recording(args.recording)
    sets, plans = _Indices(args.sets, "sets"), _Indices(args.plans, "plans")
    if sets is not None or plans is not None:
        recording = recording.select(sets=sets, plans=plans)
    return recording
