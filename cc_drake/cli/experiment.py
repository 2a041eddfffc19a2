"""``cc-drake experiment``: run one of the paper's research questions end to end.

Examples::

    cc-drake experiment rq1 --factor mass --profile quick --out results/demo
    cc-drake experiment rq1 --planner cem --profile default --seeds 3
    cc-drake experiment rq4 --factor size --profile paper --backend processes
    cc-drake experiment rq2 --profile paper --executor ray --address auto

Rerunning the same command with the same ``--out`` resumes an interrupted run; finished
cells and seeds are skipped. ``experiments/rq1.py`` ... ``rq5.py`` are the same command
with the research question fixed.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

DESCRIPTION = (
    "For each cell (scenario) of a research question and each seed: draw the fit, eval "
    "and test objects, search a plan with the planner (reward R = C + 0.1 S on the eval "
    "set), then score the best plan on the test set. Writes the results folder: "
    "config.yaml (the whole config, Drake's typed YAML: --config reads the same format), "
    "versions.json, cells/<cell>/seed_<k>/..., results.json/.csv, "
    "summary.csv and table.md (the paper's table layout with its values beside ours). "
    "Rerun the same command to resume."
)


def add_options(parser: argparse.ArgumentParser) -> None:
    """The options shared by the subcommand and the experiments/rqN.py scripts."""
    parser.add_argument("--planner", default="cem",
                        help="cem (default) or ppo; or a control: random (as many uniform "
                        "random plans as CEM's budget, the best reported and tested as "
                        "CEM's) or ppo-frozen (PPO's episodes without any gradient step)")
    parser.add_argument("--factor", default=None,
                        help="run only this factor's cells (rq1-rq4; the main factor for rq4): "
                        "mass, size, lateral_friction, spinning_friction, gravity")
    parser.add_argument("--level", type=int, action="append", default=None, dest="levels",
                        help="rq2/rq3: run only this level (repeat for several; 0 is the "
                        "full-range F cell; default: all the paper ran, rq2 0-6, rq3 0-4)")
    parser.add_argument("--chain", action="append", default=None, dest="chains",
                        choices=("L", "R"),
                        help="rq2: run only this granularity chain (repeat for both; default both)")
    parser.add_argument("--cell", action="append", default=None, dest="cells", metavar="NAME",
                        help="run only this cell of the selection (repeat for several; the "
                        "scenario's name, e.g. rq5/C6 or rq3/mass/4; paper order kept)")
    parser.add_argument("--profile", default="default",
                        help="quick (CEM 4 plans x 4 iterations, 5+5 objects, 1 seed), default "
                        "(5 x 10, 10+10, 3 seeds) or paper (the paper's CEM: 5 x 100 with "
                        "uniform bounds refit, 5+5 fit and 5+5 eval objects, its scorer, 5 "
                        "seeds); docs/experiments.md")
    parser.add_argument("--config", type=Path, default=None, dest="config_file",
                        metavar="FILE.yaml",
                        help="an experiment config (any subset of config.yaml's keys: scene, "
                        "cem, ppo, objects, scorer, ...) laid over the profile; the options "
                        "below win over it")
    parser.add_argument("--seed", type=int, default=None, help="first seed (default 0)")
    parser.add_argument("--seeds", type=int, default=None,
                        help="number of seeds: seed, seed+1, ... (default: the profile's)")
    parser.add_argument("--iterations", type=int, default=None,
                        help="override the profile's CEM iterations")
    parser.add_argument("--plans", type=int, default=None,
                        help="override the profile's CEM plans per iteration")
    parser.add_argument("--objects", type=int, default=None,
                        help="override the profile's objects per group in every set")
    parser.add_argument("--out", type=Path, default=None,
                        help="results folder (default: results/<rq>_<planner>_<profile>"
                        "[_<factor>])")
    parser.add_argument("--reuse", action="append", type=Path, default=None,
                        metavar="FOLDER",
                        help="copy the finished cells x seeds this run needs from another "
                        "results folder instead of running them (same config apart from rq, "
                        "factor, levels, chains, seed, seeds: e.g. RQ2's F rows from an RQ1 "
                        "folder, or seeds run elsewhere); repeat for several")
    parser.add_argument("--reuse-only", action="store_true",
                        help="copy what the --reuse folders have finished and write the "
                        "results and table of the finished cells x seeds; simulate nothing "
                        "(the other cells stay missing until a run without it)")
    add_execution_options(parser, quiet_help="no progress bar, no table")
    parser.add_argument("--executor", default="local", choices=("local", "ray"),
                        help="local (default): cells one after another here; ray: cells x "
                        "seeds as Ray tasks, on this machine or a cluster (docs/scale.md)")
    parser.add_argument("--address", default=None,
                        help="with --executor ray: auto or HOST:PORT of a running Ray cluster "
                        "(default: start Ray on this machine)")
    parser.add_argument("--cpus-per-cell", type=int, default=None,
                        help="with --executor ray: CPUs (rollout workers) per cell (default 1)")


def add_execution_options(parser: argparse.ArgumentParser, *, quiet_help: str) -> None:
    """--backend, --workers, --quiet: how the rollout engine runs (also for estimate,
    identify and paper; checked by :func:`cc_drake.rollout.check_backend`)."""
    from cc_drake.rollout import DEFAULT_WORKERS

    parser.add_argument("--backend", default="threads",
                        help="rollout backend: threads (default), processes, serial or ray "
                        "(Ray actors, one CPU each, on a local Ray started for the run)")
    parser.add_argument("--workers", type=int, default=None,
                        help=f"rollout workers (default {DEFAULT_WORKERS}; 1 for serial)")
    parser.add_argument("--quiet", action="store_true", help=quiet_help)


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register the ``experiment`` subcommand; its ``func`` is :func:`run`."""
    parser = subparsers.add_parser(
        "experiment", help="run a research question (rq1-rq5) and write a results folder",
        description=DESCRIPTION,
    )
    parser.add_argument("rq", help="research question: rq1, rq2, rq3, rq4 or rq5")
    add_options(parser)
    parser.set_defaults(func=run)
    return parser


def run(args: argparse.Namespace) -> int:
    """Resolve the config, run the experiment, print table.md. Returns the exit code."""
    from cc_drake.experiment import resolve_config, run_experiment

    config = resolve_config(
        rq=args.rq, planner=args.planner, profile=args.profile, config_file=args.config_file,
        factor=args.factor, levels=args.levels, chains=args.chains, cells=args.cells,
        seed=args.seed, seeds=args.seeds, n_iterations=args.iterations, n_plans=args.plans,
        objects=args.objects,
    )
    out = args.out
    if out is None:
        suffix = f"_{config.factor}" if config.factor else ""
        out = Path("results") / f"{config.rq}_{config.planner}_{config.profile}{suffix}"
    try:
        report = run_experiment(config=config, out=out, backend=args.backend,
                                workers=args.workers, quiet=args.quiet,
                                executor=args.executor, address=args.address,
                                cpus_per_cell=args.cpus_per_cell, reuse=args.reuse or (),
                                reuse_only=args.reuse_only)
    except KeyboardInterrupt:
        print(f"\ninterrupted: every finished iteration is saved in {out}; rerun the same "
              "command to resume", file=sys.stderr)
        return 130
    _write_plots(report.out, quiet=args.quiet)
    if not args.quiet:
        print(report.table)
        print(f"results: {report.out}", file=sys.stderr)
    return 0


def _write_plots(out: Path, *, quiet: bool) -> None:
    """The result plots of every cell into ``out/plots/<cell>/`` (matplotlib, Graphviz)."""
    import warnings

    from cc_drake.viz.plots import write_result_plots

    with warnings.catch_warnings():
        warnings.simplefilter("ignore" if quiet else "default")
        try:
            paths = write_result_plots(out)
        except OSError as error:  # matplotlib and Graphviz do not always name the file
            from cc_drake.files import WriteError

            raise WriteError(error.errno or 0, error.strerror or str(error),
                             error.filename or str(out / "plots")) from None
    if not quiet:
        print(f"plots: {len(paths)} files in {out / 'plots'}", file=sys.stderr)


def script_main(rq: str, argv: list[str] | None = None) -> int:
    """``experiments/<rq>.py``: the subcommand with the research question fixed."""
    parser = argparse.ArgumentParser(
        prog=f"{rq}.py", description=f"{rq.upper()}: " + DESCRIPTION
    )
    add_options(parser)
    args = parser.parse_args(argv)
    args.rq, args.command = rq, "experiment"
    from cc_drake.cli import run_command

    return run_command(f"{rq}.py", lambda: run(args))
