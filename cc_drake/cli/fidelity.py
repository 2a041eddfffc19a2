"""``cc-drake fidelity``: does our scene push the cube the way the original's does?"""

from __future__ import annotations

import argparse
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
    parser = subparsers.add_parser(
        "fidelity",
        help="compare our scene with a recording of the original, frame by frame",
        description="Runs a recording's plans under its factor sets on our Drake scene and "
        "reports, per factor set: the joint-angle RMS difference per joint type, the joint "
        "speed ratio, the fraction of plans moving the cube > 1 cm (both), the median max "
        "displacement (both), the rank correlation of per-plan max displacement, and, across "
        "sets, the rank correlation of the per-plan separation (e.g. light versus heavy). "
        "Writes fidelity.json, fidelity.md, ours.npz and plots/ into --out.",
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
    parser.add_argument("--workers", type=int, default=2)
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
    from cc_drake.fidelity import format_fidelity, load_recording, run_fidelity

    if args.workers < 1:
        raise ValueError(f"--workers must be >= 1, got {args.workers}")
    recording = load_recording(args.recording)  # every problem named before any simulation
    sets, plans = _Indices(args.sets, "sets"), _Indices(args.plans, "plans")
    if sets is not None or plans is not None:
        recording = recording.select(sets=sets, plans=plans)
    config = None
    if args.config_file is not None:
        from cc_drake.experiment.config import load_config

        config = load_config(args.config_file).scene
    if args.link_drag is not None:
        from cc_drake.scene import SceneConfig

        config = config if config is not None else SceneConfig()
        config.link_drag = args.link_drag
    workers = 1 if args.backend == "serial" else args.workers
    report = run_fidelity(recording=recording, out=args.out, config=config,
                          backend=args.backend, workers=workers, plot_plans=args.plot_plans,
                          split=args.split)
    print(format_fidelity(report.figures), end="")
    print(f"Written to {args.out}/ (fidelity.json, fidelity.md, ours.npz, plots/)")
    return 0
