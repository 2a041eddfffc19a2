"""Causal DAGs of scenarios and of the system (docs/design.md#dags), and ``cc-drake dag``."""

import re
import shutil

import pydot
import pytest

import cc_drake.scenarios.dag as dag
from cc_drake.cli import main
from cc_drake.factors import FACTOR_NAMES
from cc_drake.scenarios import get_scenario
from cc_drake.scenarios.dag import (
    OBSERVATION,
    GraphvizNotFoundError,
    dag_edges,
    scenario_dag,
    system_dag,
    write_dag,
)

HAS_DOT = shutil.which("dot") is not None
M1_EDGES = {
    ("gravity", "lateral_friction"),
    ("gravity", OBSERVATION),
    ("lateral_friction", OBSERVATION),
}
M2_EDGES = M1_EDGES | {("gravity", "spinning_friction"), ("spinning_friction", OBSERVATION)}


def nodes_and_edges(graph: pydot.Dot) -> tuple[set[str], set[tuple[str, str]]]:
    nodes = {node.get_name() for node in graph.get_nodes()}
    edges = {(edge.get_source(), edge.get_destination()) for edge in graph.get_edges()}
    return nodes, edges


def parsed(text: str) -> tuple[set[str], set[tuple[str, str]]]:
    """Nodes declared and edges of DOT source text, one statement a line."""
    nodes = set(re.findall(r"^(\w+) \[", text, flags=re.MULTILINE))
    edges = set(re.findall(r"^(\w+) -> (\w+)", text, flags=re.MULTILINE))
    return nodes, edges


@pytest.mark.parametrize("factor", FACTOR_NAMES)
def test_rq1_dag_is_one_factor_to_the_observation(factor):
    graph = scenario_dag(get_scenario(f"rq1/{factor}"))
    assert nodes_and_edges(graph) == ({factor, OBSERVATION}, {(factor, OBSERVATION)})


@pytest.mark.parametrize("name", ["rq5/C1", "rq5/C2"])
def test_m1_dag_is_gravity_to_lateral_friction(name):
    graph = scenario_dag(get_scenario(name))
    assert nodes_and_edges(graph) == ({"gravity", "lateral_friction", OBSERVATION}, M1_EDGES)


@pytest.mark.parametrize("name", ["rq5/C3", "rq5/C4", "rq5/C5", "rq5/C6"])
def test_m2_dag_is_gravity_confounding_both_frictions(name):
    graph = scenario_dag(get_scenario(name))
    nodes = {"gravity", "lateral_friction", "spinning_friction", OBSERVATION}
    assert nodes_and_edges(graph) == (nodes, M2_EDGES)


def test_rq4_dag_has_no_arrow_between_the_factors():
    assert set(dag_edges(get_scenario("rq4/mass/size"))) == {
        ("mass", OBSERVATION),
        ("size", OBSERVATION),
    }


def test_system_dag_is_five_factors_to_the_observation():
    nodes, edges = nodes_and_edges(system_dag())
    assert nodes == set(FACTOR_NAMES) | {OBSERVATION}
    assert edges == {(factor, OBSERVATION) for factor in FACTOR_NAMES}


def test_write_dag_writes_dot_source_that_parses_back(tmp_path):
    written = write_dag(scenario_dag(get_scenario("rq5/C3")), tmp_path / "sub" / "c3.dot")
    assert written == [tmp_path / "sub" / "c3.dot"]
    text = written[0].read_text()
    assert text.startswith("digraph rq5_C3 {")
    assert parsed(text)[1] == M2_EDGES


def test_write_dag_takes_dot_text_for_drake_diagrams(tmp_path):
    source = "digraph d {\na [label=A];\na -> b;\n}\n"
    written = write_dag(source, tmp_path / "diagram.dot")
    assert written[0].read_text() == source


def test_write_dag_rejects_unknown_extensions(tmp_path):
    with pytest.raises(ValueError, match=r"out = .*graph\.jpg' is invalid"):
        write_dag(system_dag(), tmp_path / "graph.jpg")


@pytest.mark.skipif(not HAS_DOT, reason="Graphviz 'dot' is not installed")
@pytest.mark.parametrize("extension", ["svg", "png"])
def test_write_dag_renders_with_graphviz(tmp_path, extension):
    written = write_dag(system_dag(), tmp_path / f"system.{extension}")
    assert written == [tmp_path / "system.dot", tmp_path / f"system.{extension}"]
    data = written[1].read_bytes()
    assert data.startswith(b"\x89PNG") if extension == "png" else b"<svg" in data


def test_without_graphviz_the_dot_is_written_and_the_error_says_so(tmp_path, monkeypatch):
    monkeypatch.setattr(dag.shutil, "which", lambda program: None)
    with pytest.raises(
        GraphvizNotFoundError, match=r"wrote .*system\.dot.*'dot' is not on the PATH"
    ):
        write_dag(system_dag(), tmp_path / "system.svg")
    assert (tmp_path / "system.dot").is_file()
    assert not (tmp_path / "system.svg").exists()


def test_cli_writes_the_dag_of_a_named_scenario(tmp_path, capsys):
    out = tmp_path / "c1.dot"
    assert main(["dag", "--scenario", "rq5/C1", "--out", str(out)]) == 0
    assert parsed(out.read_text()) == ({"gravity", "lateral_friction", OBSERVATION}, M1_EDGES)
    assert str(out) in capsys.readouterr().out


def test_cli_reads_a_scenario_file_and_writes_the_system_dag(tmp_path, monkeypatch):
    scenario_file = tmp_path / "mine.yaml"
    scenario_file.write_text(
        "name: mine\ngroups:\n  - cells: [{ranges: {size: [0.05, 0.06]}}]\n"
        "  - cells: [{ranges: {size: [0.09, 0.1]}}]\n"
    )
    monkeypatch.chdir(tmp_path)
    assert main(["dag", "--scenario", str(scenario_file)]) == 0  # default out: mine.dot
    assert parsed((tmp_path / "mine.dot").read_text()) == (
        {"size", OBSERVATION},
        {("size", OBSERVATION)},
    )
    assert main(["dag", "--system", "--out", "system.dot"]) == 0
    assert parsed((tmp_path / "system.dot").read_text())[0] == set(FACTOR_NAMES) | {OBSERVATION}


@pytest.mark.skipif(not HAS_DOT, reason="Graphviz 'dot' is not installed")
def test_cli_renders_svg(tmp_path):
    out = tmp_path / "rq1_mass.svg"
    assert main(["dag", "--scenario", "rq1/mass", "--out", str(out)]) == 0
    assert b"<svg" in out.read_bytes() and (tmp_path / "rq1_mass.dot").is_file()


def test_cli_reports_bad_input_as_a_clean_error(tmp_path, capsys, monkeypatch):
    assert main(["dag", "--scenario", "rq1/colour", "--out", str(tmp_path / "x.dot")]) == 2
    assert "cc-drake dag: error: unknown factor 'colour'" in capsys.readouterr().err
    monkeypatch.setattr(dag.shutil, "which", lambda program: None)
    assert main(["dag", "--system", "--out", str(tmp_path / "s.svg")]) == 2
    assert "'dot' is not on the PATH" in capsys.readouterr().err
    assert (tmp_path / "s.dot").is_file()


def test_cli_lists_the_builtin_names(capsys):
    assert main(["dag", "--list"]) == 0
    names = capsys.readouterr().out.split()
    assert "rq2/gravity/R/6" in names and "rq5/C6" in names and len(names) == 124
