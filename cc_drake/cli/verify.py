"""``cc-drake verify DIR``: check every manifest below a results folder.

Examples::

    cc-drake verify results/rq1_cem_default
    cc-drake verify results/tree_mass/nodes/r0

Exit 0 if every finished seed, tree node and fidelity run below DIR is intact; 1 if one
is damaged (each damaged file listed with what is wrong) or finished without a manifest
(it cannot be checked: rerunning its command checks and adopts it); 2 for a folder that
does not exist or holds no results.
"""

from __future__ import annotations

import argparse
from pathlib import Path

DESCRIPTION = (
    "Check a results folder (cc-drake experiment), a plan-tree folder (cc-drake estimate "
    "build), a fidelity folder (cc-drake fidelity) or one seed or node of them: every "
    "file listed in each manifest.json (written last when a seed, node or fidelity run "
    "finishes) must exist with the listed size and SHA-256. Lists what is damaged."
)


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register the ``verify`` subcommand; its ``func`` is :func:`run`."""
    parser = subparsers.add_parser("verify", help="check a results folder against its "
                                   "manifests and list what is damaged",
                                   description=DESCRIPTION)
    parser.add_argument("folder", type=Path, metavar="DIR", help="the folder to check")
    parser.set_defaults(func=run)
    return parser


def run(args: argparse.Namespace) -> int:
    from cc_drake.experiment.manifest import verify_folder

    report = verify_folder(args.folder)
    for line in report.lines():
        print(line)
    return 0 if report.ok else 1
