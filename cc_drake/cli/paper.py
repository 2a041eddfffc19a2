"""``cc-drake paper``: every cell of the paper's Tables 2-9 into one folder, resumable.

Examples::

    cc-drake paper --out results/paper --dry-run           # price the whole programme
    cc-drake paper --out results/paper                     # run it (rerun to resume)
    cc-drake paper --out results/paper --rq rq1,rq3 --planners cem,ppo,random --seeds 3

The programme (:mod:`cc_drake.experiment.programme`): the paper's rows with ``--seeds``
seeds (RQ1; RQ2's F and level 6; RQ3's F and level 4; all of RQ4 and RQ5), the other
levels of RQ2 and RQ3 with one seed, the controls (random, ppo-frozen) on RQ1 and the
paper's rows of RQ2 and RQ3. It is priced before anything runs (cells x seeds, episodes,
hours at the per-episode cost measured on what the folder holds), shows its progress
with an ETA while it runs, and ends with ``DIR/report.md``: the tables with 95 %
intervals and the conclusions table (``cc-drake report`` of the joined folders).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

DESCRIPTION = (
    "Run every cell of the paper's Tables 2-9 (both planners, or the ones given, and the "
    "controls random and ppo-frozen when asked) into one folder: one results folder per "
    "research question, planner and part, joined per research question and planner, and "
    "DIR/report.md with the tables, their 95 % intervals and the paper's conclusions "
    "tested. Prices the programme first; --dry-run prints the price and simulates "
    "nothing. Rerun the same command to resume: what DIR holds is reused."
)


def _names(text: str) -> list[str]:
    return [name.strip() for name in text.split(",") if name.strip()]


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register the ``paper`` subcommand; its ``func`` is :func:`run`."""
    from cc_drake.cli.experiment import add_execution_options

    parser = subparsers.add_parser(
        "paper", help="every cell of the paper's tables, priced, resumable, with a report",
        description=DESCRIPTION)
    parser.add_argument("--out", type=Path, required=True, metavar="DIR",
                        help="the programme's folder (created; rerun with it to resume)")
    parser.add_argument("--rq", type=_names, default="rq1,rq2,rq3,rq4,rq5",
                        help="research questions, comma-separated (default all)")
    parser.add_argument("--planners", type=_names, default="cem,ppo",
                        help="planners, comma-separated: cem, ppo, random, ppo-frozen "
                        "(default cem,ppo; the controls run RQ1-RQ3 only)")
    parser.add_argument("--seeds", type=int, default=3,
                        help="seeds of the paper's rows (default 3; other levels: 1)")
    parser.add_argument("--profile", default="default",
                        help="quick, default (the default) or paper (docs/experiments.md)")
    parser.add_argument("--config", type=Path, default=None, dest="config_file",
                        metavar="FILE.yaml", help="an experiment config laid over the profile")
    parser.add_argument("--factor", default=None,
                        help="only this factor's cells of RQ1-RQ4 (RQ5 runs whole)")
    parser.add_argument("--iterations", type=int, default=None,
                        help="override the profile's CEM iterations (PPO follows)")
    parser.add_argument("--plans", type=int, default=None,
                        help="override the profile's CEM plans per iteration")
    parser.add_argument("--objects", type=int, default=None,
                        help="override the profile's objects per group in every set")
    parser.add_argument("--dry-run", action="store_true",
                        help="print the programme's price and exit; simulate nothing")
    add_execution_options(parser, quiet_help="no progress bars (the programme's progress "
                          "lines still print)")
    parser.add_argument("--executor", default="local", choices=("local", "ray"),
                        help="local (default) or ray: cells x seeds as Ray tasks")
    parser.add_argument("--address", default=None, help="with --executor ray: auto or HOST:PORT")
    parser.add_argument("--cpus-per-cell", type=int, default=None,
                        help="with --executor ray: CPUs per cell (default 1)")
    parser.set_defaults(func=run)
    return parser


def run(args: argparse.Namespace) -> int:
    """Plan, price, run (unless --dry-run), write the report. Returns the exit code."""
    from cc_drake.experiment.config import resolve_config
    from cc_drake.experiment.programme import plan_programme, price, run_programme

    rqs = _names(args.rq) if isinstance(args.rq, str) else args.rq
    planners = _names(args.planners) if isinstance(args.planners, str) else args.planners
    base = resolve_config(rq="rq1", planner="cem", profile=args.profile,
                          config_file=args.config_file, factor=args.factor,
                          n_iterations=args.iterations, n_plans=args.plans,
                          objects=args.objects)
    parts = plan_programme(out=args.out, base=base, rqs=rqs, planners=planners,
                           seeds=args.seeds)
    cost = price(parts)
    print(cost.text(), file=sys.stderr if not args.dry_run else sys.stdout)
    if args.dry_run:
        return 0
    try:
        folders = run_programme(parts, quiet=args.quiet, backend=args.backend,
                                workers=args.workers, executor=args.executor,
                                address=args.address, cpus_per_cell=args.cpus_per_cell)
    except KeyboardInterrupt:
        print(f"\ninterrupted: every finished iteration is saved in {args.out}; rerun the "
              "same command to resume", file=sys.stderr)
        return 130
    if not folders:
        raise ValueError(f"{args.out}: no finished cell x seed to report")
    _write_report(Path(args.out), folders)
    return 0


def _write_report(out: Path, folders: list[Path]) -> None:
    from cc_drake.cli.report import report_markdown
    from cc_drake.files import write_text_atomic

    page = report_markdown(folders, out_dir=out, curves_dir=out / "report_curves")
    write_text_atomic(out / "report.md", page)
    print(f"report: {out / 'report.md'}", file=sys.stderr)
