"""``cc-drake estimate``: build a plan tree, evaluate it, estimate one cube.

Examples::

    cc-drake estimate build --factor mass --depth 3 --profile quick --out results/tree_mass
    cc-drake estimate evaluate results/tree_mass --cubes 50 --baseline sbi
    cc-drake estimate cube results/tree_mass --mass 0.23 --json

Rerunning the same ``build`` command resumes an interrupted build (finished nodes are
kept, the unfinished node's CEM resumes from its last iteration).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from cc_drake.factors import FACTOR_NAMES

DESCRIPTION = (
    "A tree of experiments that estimates one causal factor of a cube: every node's plan "
    "is searched (CEM) to tell the two halves of the node's interval apart; estimating a "
    "cube runs the plans from the root down and returns the leaf interval. See "
    "docs/estimation.md."
)


def _execution_options(parser: argparse.ArgumentParser) -> None:
    from cc_drake.cli.experiment import add_execution_options

    add_execution_options(parser, quiet_help="no progress bars")


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register ``estimate`` with its subcommands build, evaluate and cube."""
    parser = subparsers.add_parser("estimate", help="estimate a factor with a plan tree",
                                   description=DESCRIPTION)
    commands = parser.add_subparsers(dest="estimate_command", metavar="SUBCOMMAND")
    commands.required = True

    build = commands.add_parser("build", help="build (or resume) a plan tree into a folder")
    build.add_argument("--factor", required=True, help=", ".join(FACTOR_NAMES))
    build.add_argument("--depth", type=int, required=True,
                       help="decisions from root to leaf: 2**depth leaf intervals")
    build.add_argument("--profile", default="quick",
                       help="CEM budget per node: quick (4 plans x 4 iterations, 5 objects "
                       "per half), default (5 x 10, 10) or paper (5 x 100, 5)")
    build.add_argument("--iterations", type=int, default=None, help="override CEM iterations")
    build.add_argument("--plans", type=int, default=None, help="override CEM plans/iteration")
    build.add_argument("--objects", type=int, default=None,
                       help="override objects per half in the fit and in the eval set")
    build.add_argument("--references", type=int, default=10,
                       help="new objects per half each node's plan is run on after its "
                       "search, to fit q_M with (default 10)")
    build.add_argument("--nuisance", action="store_true",
                       help="draw the other factors from their full ranges (RQ4's pairs: "
                       "not gravity for mass, not mass for gravity)")
    build.add_argument("--assignment", default="auto",
                       help="node rule: auto (default: per node the rule with the best "
                       "leave-one-out accuracy on its references), nearest, threshold or "
                       "medoids")
    build.add_argument("--seed", type=int, default=0)
    build.add_argument("--out", type=Path, required=True, help="the tree folder")
    _execution_options(build)
    build.set_defaults(func=run_build)

    evaluate = commands.add_parser("evaluate", help="coverage and error on held-out cubes, "
                                   "beside sbi's NPE at equal budget")
    evaluate.add_argument("tree", type=Path, help="the tree folder")
    evaluate.add_argument("--cubes", type=int, default=50, help="held-out cubes (default 50)")
    evaluate.add_argument("--nuisance", action="store_true",
                          help="held-out (and sbi training) cubes with the other factors drawn "
                          "from their ranges")
    evaluate.add_argument("--baseline", default="sbi", help="sbi (default) or none")
    evaluate.add_argument("--seed", type=int, default=0)
    _execution_options(evaluate)
    evaluate.set_defaults(func=run_evaluate)

    cube = commands.add_parser("cube", help="simulate one cube and print its estimate")
    cube.add_argument("tree", type=Path, help="the tree folder")
    for name in FACTOR_NAMES:
        cube.add_argument(f"--{name}", type=float, default=None,
                          help=f"the cube's {name} (default: the scene default)")
    cube.add_argument("--json", action="store_true", help="print one JSON object")
    _execution_options(cube)
    cube.set_defaults(func=run_cube)
    return parser


def _engines(args, scene):
    """The rollout engine of the options, in ``scene`` (the tree's), reused for every
    call (an ``EnginePool``: its diagrams are given each later set of cubes in place)."""
    from cc_drake.rollout import EnginePool, check_backend

    return EnginePool(backend=args.backend, workers=check_backend(args.backend, args.workers),
                      config=scene)


def run_build(args: argparse.Namespace) -> int:
    from cc_drake.estimation import build_tree, resolve_tree_config

    config = resolve_tree_config(
        factor=args.factor, depth=args.depth, profile=args.profile, nuisance=args.nuisance,
        seed=args.seed, assignment=args.assignment, n_iterations=args.iterations,
        n_plans=args.plans, objects=args.objects, references=args.references)
    try:
        with _engines(args, config.scene) as engines:
            tree = build_tree(config=config, out=args.out, engines=engines, quiet=args.quiet)
    except KeyboardInterrupt:
        print(f"\ninterrupted: finished nodes and CEM iterations are saved in {args.out}; "
              "rerun the same command to resume", file=sys.stderr)
        return 130
    if not args.quiet:
        print(f"tree: {tree.depth} levels, {len(tree.nodes)} nodes in {args.out}",
              file=sys.stderr)
    return 0


def run_evaluate(args: argparse.Namespace) -> int:
    from cc_drake.estimation import read_tree_config
    from cc_drake.estimation.evaluate import evaluate_tree

    with _engines(args, read_tree_config(args.tree).scene) as engines:
        report = evaluate_tree(directory=args.tree, cubes=args.cubes, nuisance=args.nuisance,
                               baseline=args.baseline, seed=args.seed, engines=engines,
                               quiet=args.quiet)
    print(report.table)
    if not args.quiet:
        print(f"results: {report.out}", file=sys.stderr)
    return 0


def run_cube(args: argparse.Namespace) -> int:
    from cc_drake.estimation import PlanTree, check_value
    from cc_drake.factors import Factors

    tree = PlanTree.load(args.tree)
    given = {n: getattr(args, n) for n in FACTOR_NAMES if getattr(args, n) is not None}
    if tree.factor not in given:
        raise ValueError(f"--{tree.factor} is required: the tree estimates {tree.factor}, "
                         "and the cube is simulated with the value you give")
    check_value(tree.factor, given[tree.factor], tree.config.interval)
    factors = Factors(**given)
    with _engines(args, tree.config.scene) as engines:
        estimate = tree.estimate(factors, engines=engines)
    if args.json:
        print(json.dumps({**estimate.to_dict(), "true_value": given[tree.factor],
                          "covered": estimate.interval[0] <= given[tree.factor]
                          <= estimate.interval[1]}))
        return 0
    low, high = estimate.interval
    print(f"{tree.factor} in [{low:.6g}, {high:.6g}] (midpoint {estimate.midpoint:.6g}; "
          f"true {given[tree.factor]:.6g})")
    for decision in estimate.decisions:
        half = {0: "low half", 1: "high half", -1: f"failed: {decision.failure}"}[decision.half]
        print(f"  node {decision.node}: {half}, margin {decision.margin:.3f}")
    return 0
