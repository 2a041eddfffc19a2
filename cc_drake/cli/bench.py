"""``cc-drake bench``: the speed of the rollout engine and of the scoring system."""

from __future__ import annotations

import argparse
import json
from pathlib import Path


def add_parser(subparsers) -> None:
    parser = subparsers.add_parser(
        "bench",
        help="measure the rollout engine and the scorer on this machine",
        description="Measures episodes per second (1 and 2 workers), time per physics step, "
        "where an episode's time goes, memory per variation, and the scoring system against "
        "the original's recipe. Figures are medians of one run.",
    )
    parser.add_argument("--part", choices=("all", "rollout", "scoring", "original"),
                        default="all", help="'original': one episode, ours against the "
                        "original's, measured in one run (needs --original-python)")
    parser.add_argument("--original-python", default=None, metavar="PYTHON",
                        help="the original system's Python (e.g. DIR/venv/bin/python of "
                        "setup_original.sh DIR); adds the comparison to --part all")
    parser.add_argument("--original-tools", type=Path, default=None, metavar="DIR",
                        help="the folder holding the original's bench_original.py")
    parser.add_argument("--rounds", type=int, default=3,
                        help="alternating rounds of the comparison with the original")
    parser.add_argument("--plans", type=int, default=6, help="random plans per rollout figure")
    parser.add_argument("--variations", type=int, default=8,
                        help="factor variations in the throughput runs")
    parser.add_argument("--repeats", type=int, default=5, help="repeats of each scoring timing")
    parser.add_argument("--json", type=Path, default=None, help="also write the figures here")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    for name in ("plans", "variations", "repeats", "rounds"):
        if getattr(args, name) < 1:
            raise ValueError(f"--{name} must be >= 1, got {getattr(args, name)}")
    compare = args.part == "original" or (args.part == "all" and args.original_python)
    if compare and (args.original_python is None or args.original_tools is None):
        raise ValueError("--part original needs --original-python PYTHON and "
                         "--original-tools DIR (the folder holding bench_original.py)")
    if compare and not (args.original_tools / "bench_original.py").is_file():
        raise FileNotFoundError(f"{args.original_tools / 'bench_original.py'}: no such file")
    figures = {}
    if args.part in ("all", "rollout"):
        from cc_drake.bench import format_rollout_bench, run_rollout_bench

        figures["rollout"] = run_rollout_bench(plans=args.plans, variations=args.variations)
        print(format_rollout_bench(figures["rollout"]), flush=True)
    if args.part in ("all", "scoring"):
        from cc_drake.bench import format_scoring_bench, run_scoring_bench

        figures["scoring"] = run_scoring_bench(repeats=args.repeats)
        print(format_scoring_bench(figures["scoring"]), flush=True)
    if compare:
        from cc_drake.bench import format_original_comparison, run_original_comparison

        figures["original"] = run_original_comparison(
            original_python=args.original_python, original_tools=args.original_tools,
            rounds=args.rounds, episodes=args.plans * 2)
        print(format_original_comparison(figures["original"]), flush=True)
    if args.json is not None:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(figures, indent=2, default=float))
    return 0
