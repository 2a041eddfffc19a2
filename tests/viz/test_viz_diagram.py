"""``cc-drake diagram``: the Drake diagram of one variation, as DOT and pictures."""

from __future__ import annotations

import shutil

import pydot
import pytest

from cc_drake import Factors
from cc_drake.cli import main
from cc_drake.viz.diagram import (
    Connection,
    parse_diagram_dot,
    variation_diagram_dot,
    write_variation_diagram,
)

SYSTEMS = {
    "plan_source": "TrajectorySource",
    "plant": "MultibodyPlant",
    "scene_graph": "SceneGraph",
    "torque_law": "Diagram",
    "spinning_friction": "Diagram",
    "cube_logger": "VectorLogSink",
    "robot_logger": "VectorLogSink",
}
"""A variation's systems (depth 1) at the default 4 ms step (no torque hold): the
scene's plant, scene graph and systems sit in the variation's own builder."""

WIRES = {
    ("plan_source", "y0", "torque_law", "joint_targets"),
    ("plant", "cube_state", "cube_logger", "data"),
    ("plant", "trifinger_state", "robot_logger", "data"),
    ("torque_law", "torque", "plant", "trifinger_actuation"),
    ("plant", "trifinger_state", "torque_law", "robot_state"),
    ("plant", "cube_state", "spinning_friction", "cube_state"),
    ("plant", "cube_generalized_contact_forces", "spinning_friction", "contact_force"),
    ("spinning_friction", "generalized_force", "plant", "applied_generalized_force"),
    ("plant", "geometry_pose", "scene_graph", "plant_pose"),
    ("plant", "deformable_body_configuration", "scene_graph", "plant_configuration"),
    ("scene_graph", "query", "plant", "geometry_query"),
}
"""Connected by the plant's and the scene's systems' port names."""

INSIDE = {"kp_target": "MatrixGain", "select": "SparseMatrixGain"}
"""Inside the torque law and the spinning friction (depth 2)."""

needs_graphviz = pytest.mark.skipif(
    shutil.which("dot") is None,
    reason="Graphviz's 'dot' is not installed (apt-get install graphviz)",
)


def _Wires(connections: list[Connection]) -> set[tuple[str, str, str, str]]:
    return {(c.source, c.output_port, c.destination, c.input_port) for c in connections}


def test_dot_file_has_the_systems_and_their_connections(tmp_path):
    paths = write_variation_diagram(tmp_path / "variation.dot", Factors(mass=0.1, gravity=-4.0))
    assert paths == [tmp_path / "variation.dot"]
    text = paths[0].read_text(encoding="utf-8")
    (graph,) = pydot.graph_from_dot_data(text)  # valid DOT for Graphviz tools
    assert graph.get_type() == "digraph"
    parsed = parse_diagram_dot(text)
    assert parsed.systems == SYSTEMS
    assert _Wires(parsed.connections) == WIRES
    assert "mass 0.1 kg" in text and "gravity -4 m/s²" in text


def test_the_systems_inside_and_the_split_plant_keep_the_wiring():
    parsed = parse_diagram_dot(variation_diagram_dot(split_plant=True))
    assert _Wires(parsed.connections) == WIRES
    inside = parse_diagram_dot(variation_diagram_dot(max_depth=2))
    assert INSIDE.items() <= inside.systems.items()
    assert ("kp_target", "y0", "pd", "u0") in _Wires(inside.connections)


def test_without_spinning_friction_the_system_is_absent():
    from cc_drake.scene import SceneConfig

    parsed = parse_diagram_dot(
        variation_diagram_dot(config=SceneConfig(spinning_friction=False), max_depth=2))
    assert "spinning_friction" not in parsed.systems
    assert not any("spinning_friction" in wire for wire in _Wires(parsed.connections))


def test_parse_rejects_text_without_drake_systems():
    with pytest.raises(ValueError, match="no Drake system"):
        parse_diagram_dot("digraph g { a -> b }")


@needs_graphviz
def test_cli_renders_svg_and_png(tmp_path, capsys):
    for name in ("diagram.svg", "diagram.png"):
        out = tmp_path / name
        assert main(["diagram", "--mass", "0.05", "--size", "0.06", "--out", str(out)]) == 0
        assert out.stat().st_size > 3_000
    printed = capsys.readouterr().out.split()
    assert str(tmp_path / "diagram.dot") in printed and str(tmp_path / "diagram.png") in printed
    svg = (tmp_path / "diagram.svg").read_text(encoding="utf-8")
    for name in SYSTEMS:
        assert f"name={name}" in svg
    assert "size 0.06 m" in svg


def test_cli_rejects_an_invalid_factor(tmp_path, capsys):
    assert main(["diagram", "--mass", "-1", "--out", str(tmp_path / "d.dot")]) == 2
    assert "mass = -1.0 is invalid" in capsys.readouterr().err
    assert not (tmp_path / "d.dot").exists()


def test_cli_rejects_an_unknown_format(tmp_path, capsys):
    assert main(["diagram", "--out", str(tmp_path / "d.jpg")]) == 2
    assert "extension must be .dot" in capsys.readouterr().err
