"""``cc-drake identify``: build an identifier, identify a cube or a recording, evaluate.

Examples::

    cc-drake identify build --out results/identify_cem --pushes 3 --design cem
    cc-drake identify cube results/identify_cem --mass 0.2 --size 0.07 \\
        --lateral-friction 0.5 --spinning-friction 0.3 --gravity -6 --json
    cc-drake identify recording results/identify_cem RECORDING.npz --json
    cc-drake identify evaluate results/identify_cem --cubes 200 [--recording FILE]

Rerunning the same ``build`` command resumes an interrupted build (finished searches,
simulated chunks and a trained posterior are kept).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from cc_drake.factors import FACTOR_NAMES, FACTOR_UNITS

DESCRIPTION = (
    "Identify every causal factor of a cube from K pushes: a joint posterior over the "
    "five factors (sbi's NPE trained on simulated cubes), the pushes designed at random, "
    "by causal curiosity (one CEM search per factor) or for the information they add. "
    "See docs/identify.md."
)


def _execution_options(parser: argparse.ArgumentParser) -> None:
    from cc_drake.cli.experiment import add_execution_options

    add_execution_options(parser, quiet_help="no progress bars")


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register ``identify`` with its subcommands build, cube, recording and evaluate."""
    parser = subparsers.add_parser("identify", help="identify all five factors of a cube",
                                   description=DESCRIPTION)
    commands = parser.add_subparsers(dest="identify_command", metavar="SUBCOMMAND")
    commands.required = True

    build = commands.add_parser("build", help="build (or resume) an identifier into a folder")
    build.add_argument("--out", type=Path, required=True, help="the identifier folder")
    build.add_argument("--pushes", type=int, default=3, help="K plans per cube, 1-5 (default 3)")
    build.add_argument("--design", default="random",
                       help="random (K random plans, default), cem (one CEM search on "
                       "rq1/<factor> per push, factors in the paper's order) or info (K of "
                       "the profile's candidate plans, each adding the most information)")
    build.add_argument("--profile", default="default",
                       help="default (900 episodes) or quick (240 episodes: a smoke build)")
    build.add_argument("--budget", type=int, default=None,
                       help="override the profile's simulation episodes (design + training)")
    build.add_argument("--seed", type=int, default=0)
    _execution_options(build)
    build.set_defaults(func=run_build)

    cube = commands.add_parser("cube", help="simulate the pushes on one cube and identify it")
    cube.add_argument("directory", type=Path, help="the identifier folder")
    for name in FACTOR_NAMES:
        unit = FACTOR_UNITS[name]
        cube.add_argument(f"--{name.replace('_', '-')}", dest=name, type=float, required=True,
                          help=f"the cube's {name}" + (f" ({unit})" if unit else ""))
    cube.add_argument("--json", action="store_true", help="print one JSON object")
    _execution_options(cube)
    cube.set_defaults(func=run_cube)

    recording = commands.add_parser("recording", help="identify every cube of a recording")
    recording.add_argument("directory", type=Path, help="the identifier folder")
    recording.add_argument("recording", type=Path,
                           help="an .npz in the fidelity recording format, its plans the "
                           "folder's plans.npy")
    recording.add_argument("--json", action="store_true", help="print one JSON object")
    recording.set_defaults(func=run_recording)

    evaluate = commands.add_parser("evaluate", help="calibration tables and plots on "
                                   "held-out cubes (and a recording's)")
    evaluate.add_argument("directory", type=Path, help="the identifier folder")
    evaluate.add_argument("--cubes", type=int, default=200, help="held-out cubes (default 200)")
    evaluate.add_argument("--recording", type=Path, default=None,
                          help="also identify this recording's cubes, beside Drake's")
    evaluate.add_argument("--drake-twin", action="store_true",
                          help="also simulate the recording's cubes in Drake (paired rows)")
    evaluate.add_argument("--seed", type=int, default=0)
    _execution_options(evaluate)
    evaluate.set_defaults(func=run_evaluate)

    compare = commands.add_parser("compare", help="evaluated identifiers compared on the "
                                  "same cubes: errors and paired differences")
    compare.add_argument("directories", type=Path, nargs="+",
                         help="evaluated identifier folders (the first is the baseline)")
    compare.add_argument("--json", type=Path, default=None,
                         help="also write the comparison as JSON here")
    compare.set_defaults(func=run_compare)
    return parser


def _engines(args):
    from cc_drake.identify import default_engines
    from cc_drake.rollout import check_backend

    return default_engines(backend=args.backend,
                           workers=check_backend(args.backend, args.workers))


def run_build(args: argparse.Namespace) -> int:
    from cc_drake.identify import build_identifier, resolve_identify_config

    config = resolve_identify_config(pushes=args.pushes, design=args.design,
                                     profile=args.profile, seed=args.seed, budget=args.budget)
    try:
        with _engines(args) as engines:
            identifier = build_identifier(config=config, out=args.out, engines=engines,
                                          quiet=args.quiet)
    except KeyboardInterrupt:
        print(f"\ninterrupted: finished searches and simulated chunks are saved in "
              f"{args.out}; rerun the same command to resume", file=sys.stderr)
        return 130
    if not args.quiet:
        print(f"identifier: {config.design} design, {config.pushes} pushes, "
              f"{config.train_cubes} training cubes in {identifier.folder}", file=sys.stderr)
    return 0


def _print_identification(identification, truth: dict | None = None) -> None:
    if identification.failure is not None:
        print(f"a push failed: {identification.failure}")
        return
    for index, name in enumerate(FACTOR_NAMES):
        low, high = identification.interval90[index]
        true = f" (true {truth[name]:.4g})" if truth is not None else ""
        print(f"{name:18s} {identification.mean[index]:9.4g}  90 % [{low:.4g}, {high:.4g}]{true}")


def run_cube(args: argparse.Namespace) -> int:
    from cc_drake.identify import Identifier, check_factor_values

    given = {name: getattr(args, name) for name in FACTOR_NAMES}
    cube = check_factor_values(given)
    identifier = Identifier.load(args.directory)
    start = time.perf_counter()
    with _engines(args) as engines:
        (identification,) = identifier.identify_cubes([cube], engines)
    seconds = time.perf_counter() - start
    if args.json:
        print(json.dumps({**identification.to_dict(), "true": given, "seconds": seconds}))
        return 0
    _print_identification(identification, given)
    print(f"({identifier.config.pushes} pushes simulated and identified in {seconds:.2f} s)")
    return 0


def run_recording(args: argparse.Namespace) -> int:
    from cc_drake.identify import Identifier
    from cc_drake.identify.evaluate import check_recording, recording_summaries

    identifier = Identifier.load(args.directory)
    recording = check_recording(identifier, args.recording)
    summaries, values = recording_summaries(recording)
    identifications = identifier.identify_summaries(summaries)
    if args.json:
        print(json.dumps({"cubes": [i.to_dict() for i in identifications]}))
        return 0
    for index, identification in enumerate(identifications):
        print(f"cube {index}:")
        _print_identification(identification, dict(zip(FACTOR_NAMES, values[index],
                                                        strict=True)))
    return 0


def run_evaluate(args: argparse.Namespace) -> int:
    from cc_drake.identify.evaluate import evaluate_identifier

    with _engines(args) as engines:
        report = evaluate_identifier(directory=args.directory, cubes=args.cubes,
                                     recording=args.recording, drake_twin=args.drake_twin,
                                     seed=args.seed, engines=engines, quiet=args.quiet)
    print(report.table)
    if not args.quiet:
        print(f"results: {report.out}", file=sys.stderr)
    return 0


def run_compare(args: argparse.Namespace) -> int:
    from cc_drake.files import write_json_atomic
    from cc_drake.identify.compare import compare_designs, format_comparison

    labels = [folder.name or str(folder) for folder in args.directories]
    if len(set(labels)) != len(labels):
        raise ValueError(f"the folders' names {labels} repeat: give folders of different names")
    result = compare_designs(dict(zip(labels, args.directories, strict=True)),
                             baseline=labels[0])
    print(format_comparison(result))
    if args.json is not None:
        write_json_atomic(args.json, result)
    return 0
