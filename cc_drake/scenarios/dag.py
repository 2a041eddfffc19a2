"""Causal DAGs of scenarios and of the system, with pydot (docs/design.md#dags).

A scenario's DAG has one node per factor the scenario varies, the arrows of
its causal model between factors (RQ5: G -> L, G -> S), and an arrow from every
factor to the observation node (the cube trajectory, a (198, 3) array of
positions in metres). The system DAG (the paper's Figure 2) has all five
factors pointing at the observation.

:func:`write_dag` always writes the Graphviz source (``.dot``) and renders
``.svg``/``.png``/``.pdf`` when Graphviz's ``dot`` program is on the PATH. It
also takes DOT source text, e.g. a Drake diagram's ``GetGraphvizString()``.
"""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import pydot

from cc_drake.factors import FACTOR_NAMES
from cc_drake.scenarios.cells import varying_factors
from cc_drake.scenarios.model import Scenario

OBSERVATION = "observation"
"""The name of the observation node: the cube trajectory."""

FACTOR_LABELS: dict[str, str] = {
    "mass": "Mass\n(kg)",
    "size": "Size\n(m)",
    "lateral_friction": "Lateral friction\nL",
    "spinning_friction": "Spinning friction\nS",
    "gravity": "Gravity\nG (m/s²)",
}
"""Node labels; the letters are the paper's symbols in RQ5."""

RENDER_FORMATS: tuple[str, ...] = ("svg", "png", "pdf")


class GraphvizNotFoundError(FileNotFoundError):
    """Rendering was asked for but Graphviz's ``dot`` is not on the PATH."""


def dag_edges(scenario: Scenario) -> list[tuple[str, str]]:
    """The edges of a scenario's causal DAG, causal arrows first.

    Returns:
        ``[(source, destination), ...]``: the causal model's parent -> child
        arrows (between varying factors), then every varying factor ->
        :data:`OBSERVATION`, in ``FACTOR_NAMES`` order.

    >>> from cc_drake.scenarios import get_scenario
    >>> dag_edges(get_scenario("rq1/size"))
    [('size', 'observation')]
    >>> dag_edges(get_scenario("rq5/C1"))[0]
    ('gravity', 'lateral_friction')
    """
    factors = varying_factors(scenario)
    causal = []
    if scenario.causal_model is not None:
        causal = [
            (variable.parent, variable.factor)
            for variable in scenario.causal_model.variables
            if variable.parent and {variable.parent, variable.factor} <= set(factors)
        ]
    return causal + [(factor, OBSERVATION) for factor in factors]


def causal_dag(*, name: str, factors: list[str], edges: list[tuple[str, str]]) -> pydot.Dot:
    """A pydot digraph of factor nodes, the observation node and ``edges``.

    Args:
        name: the graph's title (shown as its label).
        factors: the factor nodes, in order.
        edges: ``(source, destination)`` pairs among ``factors`` and
            :data:`OBSERVATION`; factor -> factor arrows are drawn bold.
    """
    graph = pydot.Dot(_graph_id(name), graph_type="digraph", rankdir="LR", label=name, labelloc="t")
    for factor in factors:
        graph.add_node(pydot.Node(factor, label=FACTOR_LABELS[factor], shape="ellipse"))
    graph.add_node(pydot.Node(OBSERVATION, label="Observation\n(cube trajectory)", shape="box"))
    for source, destination in edges:
        style = "solid" if destination == OBSERVATION else "bold"
        graph.add_edge(pydot.Edge(source, destination, style=style))
    return graph


def _graph_id(name: str) -> str:
    return "".join(character if character.isalnum() else "_" for character in name)


def scenario_dag(scenario: Scenario) -> pydot.Dot:
    """The causal DAG of a scenario (see :func:`dag_edges`)."""
    return causal_dag(
        name=scenario.name, factors=varying_factors(scenario), edges=dag_edges(scenario)
    )


def system_dag() -> pydot.Dot:
    """The system's causal DAG (the paper's Figure 2): five factors -> observation."""
    return causal_dag(
        name="system",
        factors=list(FACTOR_NAMES),
        edges=[(factor, OBSERVATION) for factor in FACTOR_NAMES],
    )


def write_dag(graph: pydot.Dot | str, out: str | os.PathLike) -> list[Path]:
    """Write a graph as ``.dot``, and render it when ``out`` asks for it.

    Args:
        graph: a pydot graph, or DOT source text.
        out: ``X.dot`` writes the source only; ``X.svg``, ``X.png`` or
            ``X.pdf`` writes ``X.dot`` and renders ``out`` with Graphviz.
            Parent folders are created.

    Returns:
        The paths written, the ``.dot`` first.

    Raises:
        ValueError: an unknown file extension.
        GraphvizNotFoundError: rendering asked for, ``dot`` not installed
            (the ``.dot`` has been written).
        RuntimeError: ``dot`` failed.
    """
    out = Path(out)
    format_name = out.suffix.lower().lstrip(".")
    if format_name != "dot" and format_name not in RENDER_FORMATS:
        raise ValueError(
            f"write_dag: out = {str(out)!r} is invalid: the extension must be .dot or one of "
            f"{['.' + name for name in RENDER_FORMATS]}"
        )
    source = graph if isinstance(graph, str) else graph.to_string()
    dot_path = out.with_suffix(".dot")
    dot_path.parent.mkdir(parents=True, exist_ok=True)
    dot_path.write_text(source, encoding="utf-8")
    if format_name == "dot":
        return [dot_path]
    program = shutil.which("dot")
    if program is None:
        raise GraphvizNotFoundError(
            f"wrote {dot_path}, but cannot render {out}: Graphviz's 'dot' is not on the PATH "
            "(install Graphviz, e.g. apt-get install graphviz)"
        )
    result = subprocess.run(
        [program, f"-T{format_name}", str(dot_path), "-o", str(out)],
        capture_output=True,
        text=True,
        check=False,
    )
    if result.returncode != 0:
        raise RuntimeError(f"dot failed to render {out}: {result.stderr.strip()}")
    return [dot_path, out]
