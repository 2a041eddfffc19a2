"""``cc-drake replay``: an HTML replay of a result's best plan, viewable offline.

Examples::

    cc-drake replay results/rq1_mass --out replay.html
    cc-drake replay results/rq2 --cell rq2_mass_L_6 --seed 2 --objects 2 --out mass_L6.html
"""

from __future__ import annotations

import argparse
from pathlib import Path


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register the ``replay`` subcommand; its ``func`` is :func:`run`."""
    parser = subparsers.add_parser(
        "replay",
        help="write a self-contained HTML replay (Meshcat) of a result's best plan",
        description=(
            "Run the best plan of one seed of one cell of a results folder again on K test "
            "objects of each group and write a Meshcat recording of it as one HTML file "
            "that opens offline in a browser: group 0 (blue cubes) in the back row, group 1 "
            "(orange cubes) in the front row, a legend naming the objects' factors."
        ),
    )
    parser.add_argument(
        "result_dir",
        metavar="RESULT_DIR",
        type=Path,
        help="a results folder written by 'cc-drake experiment --out DIR'",
    )
    parser.add_argument(
        "--cell",
        metavar="C",
        help="the cell to replay, a folder name under RESULT_DIR/cells (default: the first)",
    )
    parser.add_argument(
        "--seed", metavar="K", type=int, help="the seed to replay (default: the cell's lowest)"
    )
    parser.add_argument(
        "--objects",
        metavar="K",
        type=int,
        default=3,
        help="test objects shown per group (default: 3)",
    )
    parser.add_argument(
        "--slow-motion",
        metavar="X",
        type=float,
        default=None,
        help="replay seconds per simulated second (default: 5)",
    )
    parser.add_argument(
        "--out",
        metavar="FILE.html",
        type=Path,
        help="output file (default: RESULT_DIR/replay.html)",
    )
    parser.set_defaults(func=run)
    return parser


def run(args: argparse.Namespace) -> int:
    """Write the replay; print its path. Returns the exit code."""
    from cc_drake.viz.replay import DEFAULT_SLOW_MOTION, write_replay

    out = args.out if args.out is not None else args.result_dir / "replay.html"
    if out.suffix.lower() not in (".html", ".htm"):
        raise ValueError(f"--out {str(out)!r} is invalid: the replay is an .html file")
    slow_motion = DEFAULT_SLOW_MOTION if args.slow_motion is None else args.slow_motion
    path = write_replay(
        args.result_dir,
        scene_config=_scene_of(args.result_dir),
        out=out,
        cell=args.cell,
        seed=args.seed,
        objects_per_group=args.objects,
        slow_motion=slow_motion,
    )
    print(path)
    return 0


def _scene_of(result_dir: Path):
    """The scene config the run used (its config.yaml), so that the replay simulates the
    same scene; the default scene, with a note, for a folder of an older version."""
    import sys

    from cc_drake.experiment.config import load_config
    from cc_drake.experiment.layout import ResultsPaths

    saved = ResultsPaths(result_dir).config
    if not saved.is_file():
        raise ValueError(f"{result_dir} is not a results folder: it has no config.yaml")
    try:
        return load_config(saved).scene
    except ValueError as error:
        print(f"note: {error}; replaying with the default scene", file=sys.stderr)
        return None
