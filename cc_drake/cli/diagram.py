"""``cc-drake diagram``: draw the Drake diagram of one variation of the scene.

Examples::

    cc-drake diagram --out diagram.svg
    cc-drake diagram --mass 0.05 --gravity -4 --out light_cube.png
    cc-drake diagram --split-plant --out diagram_split.svg
"""

from __future__ import annotations

import argparse
from pathlib import Path


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register the ``diagram`` subcommand; its ``func`` is :func:`run`."""
    from cc_drake.factors import FACTOR_NAMES, FACTOR_UNITS, Factors

    parser = subparsers.add_parser(
        "diagram",
        help="draw one variation's Drake diagram (.dot; .svg/.png/.pdf with Graphviz)",
        description=(
            "Build the Drake diagram of one variation of the scene (plan source, plant, "
            "scene graph, torque law, spinning friction, loggers) and write Drake's Graphviz "
            "picture of it, captioned with the factors. The .dot source is always written; .svg, .png "
            "or .pdf are rendered when Graphviz's 'dot' is installed."
        ),
    )
    defaults = Factors()
    for name in FACTOR_NAMES:
        unit = FACTOR_UNITS[name]
        parser.add_argument(
            "--" + name.replace("_", "-"),
            dest=name,
            type=float,
            default=getattr(defaults, name),
            metavar="VALUE",
            help=f"the {name.replace('_', ' ')} factor{f' ({unit})' if unit else ''} "
            f"(default: {getattr(defaults, name):g})",
        )
    parser.add_argument(
        "--out",
        metavar="PATH",
        type=Path,
        default=Path("diagram.dot"),
        help="output file: .dot, .svg, .png or .pdf (default: diagram.dot)",
    )
    parser.add_argument(
        "--max-depth", type=int, default=1,
        help="depth of nested diagrams drawn (default: 1, the variation's systems; 2 also "
        "draws the gains inside the torque law and the spinning friction)"
    )
    parser.add_argument(
        "--split-plant",
        action="store_true",
        help="draw the plant's inputs and outputs as two nodes (untangles feedback loops)",
    )
    parser.set_defaults(func=run)
    return parser


def run(args: argparse.Namespace) -> int:
    """Write the diagram; print the paths written. Returns the exit code."""
    from cc_drake.factors import FACTOR_NAMES, Factors
    from cc_drake.viz.diagram import write_variation_diagram

    if args.max_depth < 0:
        raise ValueError(f"--max-depth {args.max_depth} is invalid: must be >= 0")
    factors = Factors(**{name: getattr(args, name) for name in FACTOR_NAMES})
    paths = write_variation_diagram(
        args.out, factors, max_depth=args.max_depth, split_plant=args.split_plant
    )
    for path in paths:
        print(path)
    return 0
