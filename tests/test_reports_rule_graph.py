"""Rule graphs: golden DOT, Mermaid and tree output for the shipped files; drawing with dot."""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import pytest
from typer.testing import CliRunner

from nudge_dsl.cli.app import app
from nudge_dsl.compiler import lower_file
from nudge_dsl.reports import rule_graph as graphs

ROOT = Path(__file__).resolve().parent.parent
GOLDEN = ROOT / "tests" / "golden" / "reports"
SHIPPED = ["meetingroom.pl", "meetingroom_flat.pl"]


def matches_golden(name: str, text: str) -> None:
    path = GOLDEN / name
    if os.environ.get("NUDGE_BLESS"):
        path.write_text(text, encoding="utf-8")
    assert text == path.read_text(encoding="utf-8")


def graph_of(name: str, weights=None) -> graphs.RuleGraph:
    return graphs.rule_graph(lower_file(str(ROOT / "rules" / name)), weights)


@pytest.mark.parametrize("name", SHIPPED)
def test_dot_matches_golden(name: str) -> None:
    matches_golden(name.replace(".pl", ".dot"), graphs.to_dot(graph_of(name)))


@pytest.mark.parametrize("name", SHIPPED)
def test_mermaid_matches_golden(name: str) -> None:
    matches_golden(name.replace(".pl", ".mmd"), graphs.to_mermaid(graph_of(name)))


@pytest.mark.parametrize("name", SHIPPED)
def test_tree_matches_golden(name: str) -> None:
    matches_golden(name.replace(".pl", ".tree.txt"), graphs.tree_text(graph_of(name)))


def test_weights_label_rule_edges_and_tree() -> None:
    graph = graph_of("meetingroom.pl", [0.93, 0.12, 0.71, 0.98])
    labels = [e.label for e in graph.edges if e.source.startswith("r")]
    assert labels == ["0.93", "0.12", "0.71", "0.98"]
    assert "R1  0.93 :: to_target(X) :- on_target_floor(X)." in graphs.tree_text(graph)


def test_every_body_literal_and_head_is_an_edge() -> None:
    program = lower_file(str(ROOT / "rules" / "meetingroom_flat.pl"))
    graph = graphs.rule_graph(program)
    for rule in program.rules:
        rule_id = f"r{rule.index + 1}"
        into = {(e.source, e.negated) for e in graph.edges if e.target == rule_id}
        assert into == {(f"p_{lit.predicate}", lit.negated) for lit in rule.body}
        assert any(
            e.source == rule_id and e.target == f"p_{rule.head.predicate}" for e in graph.edges
        )


@pytest.mark.skipif(shutil.which("dot") is None, reason="Graphviz's dot is not installed")
@pytest.mark.parametrize("name", SHIPPED)
def test_dot_accepts_the_graph(name: str) -> None:
    done = subprocess.run(
        ["dot", "-Tsvg"], input=graphs.to_dot(graph_of(name)), text=True, capture_output=True
    )
    assert done.returncode == 0, done.stderr
    assert "<svg" in done.stdout


@pytest.mark.skipif(shutil.which("dot") is None, reason="Graphviz's dot is not installed")
def test_nudge_graph_writes_svg(tmp_path: Path) -> None:
    out = tmp_path / "graph.svg"
    result = CliRunner().invoke(
        app, ["graph", str(ROOT / "rules" / "meetingroom_flat.pl"), "-o", str(out)]
    )
    assert result.exit_code == 0, result.output
    assert out.read_text().lstrip().startswith("<?xml") and "north_free/1" in out.read_text()


def test_nudge_graph_without_dot_says_what_to_install(tmp_path: Path, monkeypatch) -> None:
    monkeypatch.setattr(graphs.shutil, "which", lambda name: None)
    result = CliRunner().invoke(
        app, ["graph", str(ROOT / "rules" / "meetingroom.pl"), "-o", str(tmp_path / "g.png")]
    )
    assert result.exit_code == 1
    assert "needs Graphviz's `dot`" in result.output and "-o graph.dot" in result.output


def test_nudge_graph_of_a_run_shows_learned_weights(trained_run: Path) -> None:
    result = CliRunner().invoke(app, ["graph", str(trained_run), "--format", "mermaid"])
    assert result.exit_code == 0, result.output
    assert result.output.startswith("flowchart LR") and " -- 0." in result.output


def test_nudge_graph_tree_and_text_files(tmp_path: Path) -> None:
    runner = CliRunner()
    tree = runner.invoke(app, ["graph", str(ROOT / "rules" / "meetingroom.pl"), "--format", "tree"])
    assert tree.exit_code == 0 and "switch_floor/1 (option)" in tree.output
    out = tmp_path / "g.mmd"
    written = runner.invoke(
        app,
        ["graph", str(ROOT / "rules" / "meetingroom.pl"), "--format", "mermaid", "-o", str(out)],
    )
    assert written.exit_code == 0 and out.read_text().startswith("flowchart LR")
    tree_file = tmp_path / "g.txt"
    runner.invoke(
        app,
        ["graph", str(ROOT / "rules" / "meetingroom.pl"), "--format", "tree", "-o", str(tree_file)],
    )
    assert tree_file.read_text() == (GOLDEN / "meetingroom.tree.txt").read_text()
    bad = runner.invoke(
        app, ["graph", str(ROOT / "rules" / "meetingroom.pl"), "-o", str(tmp_path / "g.gif")]
    )
    assert bad.exit_code == 1 and ".gif" in bad.output


def test_options_over_options_are_edges_of_the_graph() -> None:
    graph = graph_of("meetingroom_two_levels.pl")
    chooses = {(e.source, e.target) for e in graph.edges if e.label == "chooses"}
    assert chooses == {
        ("p_change_floor", "p_to_elevator"),
        ("p_change_floor", "p_switch_floor"),
        ("p_reach_target", "p_to_target"),
    }
    assert "chooses among to_elevator/1, switch_floor/1" in graphs.tree_text(graph)
    assert "p_change_floor -- chooses --> p_to_elevator" in graphs.to_mermaid(graph)
