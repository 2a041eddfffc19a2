"""Fault injection on an RQ1 cell: killed with SIGKILL at random moments, its workers
killed, a full disk, then resumed; the results must equal an uninterrupted run's.

    python experiments/fault_injection.py --out results/fault_injection \\
        --json docs/fault_injection.json

The faults, the comparison and the summary are in
:mod:`cc_drake.experiment.fault_injection`; docs/experiments.md reports the figures.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from cc_drake.experiment.fault_injection import run_fault_injection


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="fault_injection.py", description=__doc__.split(
        "\n\n")[0])
    parser.add_argument("--out", type=Path, required=True,
                        help="a fresh folder for the reference/ and faulted/ runs")
    parser.add_argument("--json", type=Path, default=None, help="write the summary here")
    parser.add_argument("--factor", default="mass", help="the RQ1 cell (default mass)")
    parser.add_argument("--profile", default="quick", help="the experiment profile (quick)")
    parser.add_argument("--kills", type=int, default=20,
                        help="attempts killed with SIGKILL (default 20)")
    parser.add_argument("--worker-kills", type=int, default=3,
                        help="rollout workers killed with SIGKILL (default 3)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the fault moments")
    parser.add_argument("--longest", type=float, default=None,
                        help="longest kill delay (s); given, the reference runs beside the "
                        "faulted run (default: measured on the reference, run first)")
    parser.add_argument("--extra", nargs=argparse.REMAINDER, default=[],
                        help="more options for cc-drake experiment (e.g. --iterations 2)")
    args = parser.parse_args(argv)
    command = ["rq1", "--factor", args.factor, "--profile", args.profile,
               "--backend", "processes", "--workers", "2", *args.extra]
    try:
        summary = run_fault_injection(out=args.out, args=command, kills=args.kills,
                                      worker_kills=args.worker_kills, seed=args.seed,
                                      longest=args.longest)
    except (ValueError, RuntimeError) as error:
        print(f"fault_injection.py: error: {error}", file=sys.stderr)
        return 2
    text = json.dumps(summary, indent=1) + "\n"
    if args.json is not None:
        args.json.write_text(text)
    print(json.dumps({k: summary[k] for k in ("faults_injected", "faults_survived",
                                               "results_equal", "manifests_intact",
                                               "seconds")}))
    return 0 if summary["results_equal"] and summary["manifests_intact"] else 1


if __name__ == "__main__":
    sys.exit(main())
