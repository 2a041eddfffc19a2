"""The Graphviz picture of one variation's Drake diagram (docs/design.md#dags, ``cc-drake diagram``).

Drake draws a diagram itself (``System.GetGraphvizString``): one node per
system, headed by its class and its name (``plan_source``, ``plant``,
``scene_graph``, ``torque_law``, ``spinning_friction``, ``cube_logger``,
``robot_logger``: the scene's systems sit in the variation's own diagram), one row
per port, one edge per connection; depth 2 opens the torque law's and the table
spinning friction's own diagrams. This module adds a caption with
the variation's factors and writes it through :func:`cc_drake.scenarios.dag.write_dag`
(``.dot`` always; ``.svg``/``.png``/``.pdf`` with Graphviz).

:func:`parse_diagram_dot` reads such DOT text back into system names and
named connections, so that tests (and users) can check what is wired to what
without reading HTML-like labels.
"""

from __future__ import annotations

import dataclasses
import html
import os
import re
from pathlib import Path

from cc_drake.factors import FACTOR_NAMES, FACTOR_UNITS, Factors

_NODE = re.compile(r"^(s\w+) \[shape=none, border=0, label=<(.*?)\n>\];", re.MULTILINE | re.DOTALL)
_HEADER = re.compile(r"<B>(.*?)</B><BR/>\s*name=([^\n<]*)")
_PORT = re.compile(r'<TD PORT="([uy]\d+)"[^>]*>(.*?)</TD>', re.DOTALL)
_EDGE = re.compile(r"^(s\w+):(y\d+):e -> (s\w+):(u\d+):w", re.MULTILINE)
_TAG = re.compile(r"<[^>]+>")


@dataclasses.dataclass(frozen=True)
class Connection:
    """One wire of a diagram: an output port feeding an input port."""

    source: str
    """Name of the system that owns the output port."""
    output_port: str
    destination: str
    """Name of the system that owns the input port."""
    input_port: str


@dataclasses.dataclass(frozen=True)
class DiagramGraph:
    """What a Drake diagram's DOT text says.

    Attributes:
        systems: system name -> class name (e.g. ``"plant": "MultibodyPlant"``).
        connections: the wires, in the order Drake lists them.
    """

    systems: dict[str, str]
    connections: list[Connection]


def factors_caption(factors: Factors) -> str:
    """One line naming the factor values, e.g. ``"mass 0.25 kg, size 0.075 m, ..."``.

    >>> factors_caption(Factors())[:27]
    'mass 0.25 kg, size 0.075 m,'
    """
    parts = []
    for name in FACTOR_NAMES:
        unit = FACTOR_UNITS[name]
        parts.append(
            f"{name.replace('_', ' ')} {getattr(factors, name):g}" + (f" {unit}" if unit else "")
        )
    return ", ".join(parts)


def variation_diagram_dot(
    factors: Factors | None = None,
    *,
    config=None,
    max_depth: int = 1,
    split_plant: bool = False,
) -> str:
    """The DOT text of one variation's diagram, captioned with its factors.

    Args:
        factors: the variation's factors (default: ``Factors()``).
        config: a :class:`cc_drake.scene.SceneConfig`, ``None`` for the defaults
            (with ``spinning_friction=False`` the system is absent).
        max_depth: how deep nested diagrams are drawn (1: the variation's own
            systems, the plant and scene graph among them; 2: also the gains inside
            the torque law and the table spinning friction).
        split_plant: draw the plant as two nodes, inputs and outputs (Drake's
            ``"split": "I/O"`` option), which untangles the feedback loops.
    Returns:
        Graphviz source (Drake's own, plus a graph label).
    """
    from cc_drake.scene import Variation

    factors = Factors() if factors is None else factors
    variation = Variation(factors, config)
    options = {"plant/split": "I/O"} if split_plant else {}
    text = variation.diagram.GetGraphvizString(max_depth=max_depth, options=options)
    caption = html.escape(f"cc-drake: one variation ({factors_caption(factors)})")
    first_line, rest = text.split("\n", 1)
    return f'{first_line}\nlabel="{caption}";\nlabelloc="t";\nfontsize=18;\n{rest}'


def write_variation_diagram(
    out: str | os.PathLike,
    factors: Factors | None = None,
    *,
    config=None,
    max_depth: int = 1,
    split_plant: bool = False,
) -> list[Path]:
    """Writes :func:`variation_diagram_dot` to ``out`` (.dot, .svg, .png or .pdf).

    Returns:
        The paths written, the ``.dot`` first (see :func:`cc_drake.scenarios.dag.write_dag`;
        it raises ``GraphvizNotFoundError`` for a rendering without Graphviz,
        after writing the ``.dot``).
    """
    from cc_drake.scenarios.dag import write_dag

    text = variation_diagram_dot(
        factors, config=config, max_depth=max_depth, split_plant=split_plant
    )
    return write_dag(text, out)


def _PlainText(label_html: str) -> str:
    return html.unescape(_TAG.sub("", label_html)).strip()


def parse_diagram_dot(text: str) -> DiagramGraph:
    """Reads the systems and connections out of Drake's DOT text.

    Works on the text of :meth:`System.GetGraphvizString` with the default
    options or ``"split": "I/O"`` (both halves of a split system carry its
    name).

    Raises:
        ValueError: the text has no Drake system nodes.
    """
    systems: dict[str, str] = {}
    node_names: dict[str, str] = {}
    ports: dict[tuple[str, str], str] = {}
    for node_id, label in _NODE.findall(text):
        header = _HEADER.search(label)
        if header is None:
            continue
        class_name, name = _PlainText(header.group(1)), _PlainText(header.group(2))
        systems[name] = class_name
        node_names[node_id] = name
        for port_id, port_label in _PORT.findall(label):
            ports[(node_id, port_id)] = _PlainText(port_label)
    if not systems:
        raise ValueError("parse_diagram_dot: no Drake system nodes in the text")
    connections = [
        Connection(
            source=node_names[source],
            output_port=ports.get((source, output), output),
            destination=node_names[destination],
            input_port=ports.get((destination, input_), input_),
        )
        for source, output, destination, input_ in _EDGE.findall(text)
        if source in node_names and destination in node_names
    ]
    return DiagramGraph(systems=systems, connections=connections)
