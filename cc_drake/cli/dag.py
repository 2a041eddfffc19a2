"""``cc-drake dag``: write the causal DAG of a scenario or of the system.

Examples::

    cc-drake dag --scenario rq5/C3 --out dags/rq5_C3.svg
    cc-drake dag --scenario my_experiment.yaml --out my_experiment.dot
    cc-drake dag --system --out system.png
    cc-drake dag --list
"""

from __future__ import annotations

import argparse
from pathlib import Path


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register the ``dag`` subcommand; its ``func`` is :func:`run`."""
    parser = subparsers.add_parser(
        "dag",
        help="write the causal DAG of a scenario (.dot; .svg/.png/.pdf with Graphviz)",
        description=(
            "Write the causal DAG of a scenario: the factors it varies, the arrows of its "
            "causal model and every factor -> the observation (the cube trajectory). "
            "The .dot source is always written; .svg, .png or .pdf are rendered when "
            "Graphviz's 'dot' is installed."
        ),
    )
    source = parser.add_mutually_exclusive_group(required=True)
    source.add_argument(
        "--scenario",
        metavar="NAME|FILE",
        help="a built-in scenario name (rq1/mass, rq2/mass/L/6, rq3/mass/4, rq4/mass/size, "
        "rq5/C1) or a scenario YAML file",
    )
    source.add_argument(
        "--system",
        action="store_true",
        help="the system DAG (the paper's Figure 2): the five factors -> observation",
    )
    source.add_argument("--list", action="store_true", help="list the built-in scenario names")
    parser.add_argument(
        "--out",
        metavar="PATH",
        type=Path,
        help="output file: .dot, .svg, .png or .pdf (default: <scenario name>.dot)",
    )
    parser.set_defaults(func=run)
    return parser


def run(args: argparse.Namespace) -> int:
    """Write the DAG; print the paths written. Returns the exit code."""
    from cc_drake.scenarios import load_scenario, scenario_names
    from cc_drake.scenarios.dag import scenario_dag, system_dag, write_dag

    if args.list:
        print("\n".join(scenario_names()))
        return 0
    if args.system:
        graph, name = system_dag(), "system"
    else:
        scenario = load_scenario(args.scenario)
        graph, name = scenario_dag(scenario), scenario.name
    out = args.out if args.out is not None else Path(name.replace("/", "_") + ".dot")
    for path in write_dag(graph, out):
        print(path)
    return 0
