"""The rule graph of a program: valuation sources → valuation predicates → rules → heads.

One graph model, three renderings: Graphviz DOT, Mermaid (for Markdown) and a rich tree
for the terminal. With learned weights, each rule → head edge carries its weight. An
option's goal is a node of its own: its literals point into it, and it points to the
option it ends (`until`).
"""

from __future__ import annotations

import io
import re
import shutil
import subprocess
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from rich.console import Console
from rich.tree import Tree

from nudge_dsl import ast
from nudge_dsl.compiler import TypedProgram
from nudge_dsl.errors import UserError
from nudge_dsl.formatter import format_literal

KINDS = ("source", "valuation", "derived", "rule", "goal", "option", "action", "env_action")


@dataclass(frozen=True)
class Node:
    id: str
    label: str
    kind: str  # one of KINDS


@dataclass(frozen=True)
class Edge:
    source: str
    target: str
    label: str = ""
    negated: bool = False


@dataclass(frozen=True)
class RuleGraph:
    name: str
    nodes: tuple[Node, ...]
    edges: tuple[Edge, ...]
    rule_text: tuple[str, ...]  # per rule node, in order: the rule as written

    def node(self, node_id: str) -> Node:
        return next(n for n in self.nodes if n.id == node_id)


class GraphRenderError(UserError, RuntimeError):
    """The graph cannot be drawn as asked; the message says what to install or change."""


def _weight(value: float) -> str:
    return f"{value:.2f}"


def rule_graph(program: TypedProgram, weights: Sequence[float] | None = None) -> RuleGraph:
    nodes: dict[str, Node] = {}
    edges: list[Edge] = []
    actions = {a.signature.name: a.action.value for a in program.program.of_kind(ast.ActionDecl)}
    bindings = {  # a valuation bound by file shows the binding as written
        v.signature.name: v.binding if ":" in v.binding else f"{v.binding}:{v.signature.name}"
        for v in program.program.of_kind(ast.ValuationDecl)
        if v.binding and v.binding.split(":")[0].endswith(".py")
    }
    for name, predicate in program.predicates.items():
        label = f"{name}/{predicate.arity}"
        nodes[f"p_{name}"] = Node(f"p_{name}", label, predicate.kind)
        function = program.functions.get(name)
        if predicate.kind == "valuation" and function is not None:
            source = (
                bindings.get(name)
                or f"{function.__module__.rsplit('.', 1)[-1]}.{function.__name__}"
            )
            nodes.setdefault(f"s_{source}", Node(f"s_{source}", source, "source"))
            edges.append(Edge(f"s_{source}", f"p_{name}"))
        if predicate.kind == "action" and name in actions:
            target = f"a_{actions[name]}"
            nodes.setdefault(target, Node(target, actions[name], "env_action"))
            edges.append(Edge(f"p_{name}", target))
    options = {o.signature.name: o for o in program.program.of_kind(ast.OptionDecl)}
    for name, decl in options.items():  # the hierarchy: an option over options
        for child in (c.value for c in decl.choices if c.value in options):
            edges.append(Edge(f"p_{name}", f"p_{child}", "chooses"))
        if decl.goal or decl.timeout is not None:
            nodes[f"g_{name}"] = Node(f"g_{name}", _goal_label(decl), "goal")
            for literal in decl.goal:
                source = f"p_{literal.atom.predicate}"
                edges.append(Edge(source, f"g_{name}", negated=literal.negated))
            edges.append(Edge(f"g_{name}", f"p_{name}", "until"))
    texts = []
    for rule in program.rules:
        rule_id = f"r{rule.index + 1}"
        nodes[rule_id] = Node(rule_id, f"R{rule.index + 1}", "rule")
        texts.append(rule.text)
        for literal in rule.body:
            edges.append(Edge(f"p_{literal.predicate}", rule_id, negated=literal.negated))
        label = _weight(weights[rule.index]) if weights is not None else ""
        edges.append(Edge(rule_id, f"p_{rule.head.predicate}", label))
    order = {kind: i for i, kind in enumerate(KINDS)}
    ordered = sorted(nodes.values(), key=lambda n: order[n.kind])  # stable: file order within
    name = Path(program.source.name).name
    return RuleGraph(name, tuple(ordered), tuple(edges), tuple(texts))


def _goal_label(decl: ast.OptionDecl) -> str:
    parts = []
    if decl.goal:
        parts.append("until " + ", ".join(format_literal(lit) for lit in decl.goal))
    if decl.timeout is not None:
        parts.append(f"within {decl.timeout}")
    return " ".join(parts)


# --- DOT ----------------------------------------------------------------------------------

_DOT_STYLE = {
    "source": 'shape=note, style=filled, fillcolor="#f2f2f2"',
    "valuation": 'shape=ellipse, style=filled, fillcolor="#dbe9f6"',
    "derived": 'shape=ellipse, style=filled, fillcolor="#fff2cc"',
    "rule": 'shape=box, style="rounded,filled", fillcolor="#ffffff", fontsize=10',
    "goal": 'shape=hexagon, style=filled, fillcolor="#f8cecc", fontsize=10',
    "option": 'shape=doubleoctagon, style=filled, fillcolor="#d5e8d4"',
    "action": 'shape=box, style=filled, fillcolor="#d5e8d4"',
    "env_action": 'shape=cds, style=filled, fillcolor="#e1d5e7"',
}


def _quote(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def to_dot(graph: RuleGraph) -> str:
    lines = [
        f"digraph {_quote(graph.name)} {{",
        "  rankdir=LR;",
        '  node [fontname="Helvetica"];',
        '  edge [fontname="Helvetica", fontsize=10];',
    ]
    rules = iter(graph.rule_text)
    for node in graph.nodes:
        tooltip = f", tooltip={_quote(next(rules))}" if node.kind == "rule" else ""
        style = _DOT_STYLE[node.kind]
        lines.append(f"  {_quote(node.id)} [label={_quote(node.label)}, {style}{tooltip}];")
    for edge in graph.edges:
        if edge.negated:
            suffix = ' [label="not", style=dashed, arrowhead=odot]'
        else:
            suffix = f" [label={_quote(edge.label)}]" if edge.label else ""
        lines.append(f"  {_quote(edge.source)} -> {_quote(edge.target)}{suffix};")
    lines.append("}")
    return "\n".join(lines) + "\n"


# --- Mermaid ------------------------------------------------------------------------------

_MERMAID_SHAPE = {
    "source": ("[/", "/]"),
    "valuation": ("([", "])"),
    "derived": ("(", ")"),
    "rule": ("{{", "}}"),
    "goal": ("[/", "\\]"),
    "option": ("[[", "]]"),
    "action": ("[", "]"),
    "env_action": (">", "]"),
}


def _mermaid_id(node_id: str) -> str:
    return re.sub(r"[^A-Za-z0-9_]", "_", node_id)


def to_mermaid(graph: RuleGraph) -> str:
    lines = ["flowchart LR"]
    for node in graph.nodes:
        opening, closing = _MERMAID_SHAPE[node.kind]
        lines.append(f'  {_mermaid_id(node.id)}{opening}"{node.label}"{closing}')
    for edge in graph.edges:
        source, target = _mermaid_id(edge.source), _mermaid_id(edge.target)
        if edge.negated:
            lines.append(f"  {source} -. not .-> {target}")
        elif edge.label:
            lines.append(f"  {source} -- {edge.label} --> {target}")
        else:
            lines.append(f"  {source} --> {target}")
    return "\n".join(lines) + "\n"


# --- the terminal tree --------------------------------------------------------------------


def to_tree(graph: RuleGraph) -> Tree:
    """Each head, its rules (with weights), each rule's body and where its values come from."""
    tree = Tree(f"[bold]{graph.name}[/]")
    into: dict[str, list[Edge]] = {}
    for edge in graph.edges:
        into.setdefault(edge.target, []).append(edge)
    texts = dict(zip((n.id for n in graph.nodes if n.kind == "rule"), graph.rule_text, strict=True))
    chooses: dict[str, list[str]] = {}
    for edge in graph.edges:
        if edge.label == "chooses":
            chooses.setdefault(edge.source, []).append(graph.node(edge.target).label)
    for head in (n for n in graph.nodes if n.kind in ("option", "action", "derived")):
        branch = tree.add(f"[bold]{head.label}[/] ({head.kind})")
        if head.id in chooses:
            branch.add(f"chooses among {', '.join(chooses[head.id])}")
        for edge in (e for e in into.get(head.id, []) if e.label == "until"):
            goal = branch.add(graph.node(edge.source).label)
            for body in into.get(edge.source, []):
                goal.add(_literal_line(graph, into, body))
        for edge in (e for e in into.get(head.id, []) if e.label not in ("chooses", "until")):
            weight = f"{edge.label} :: " if edge.label else ""
            rule = branch.add(f"{graph.node(edge.source).label}  {weight}{texts[edge.source]}")
            for body in into.get(edge.source, []):
                rule.add(_literal_line(graph, into, body))
    return tree


def _literal_line(graph: RuleGraph, into: dict[str, list[Edge]], body: Edge) -> str:
    """A body or goal literal, and where a valuation's values come from."""
    literal = graph.node(body.source)
    origin = [graph.node(e.source).label for e in into.get(literal.id, [])]
    where = f" ← {', '.join(origin)}" if literal.kind == "valuation" and origin else ""
    return f"{'not ' if body.negated else ''}{literal.label} ({literal.kind}){where}"


def tree_text(graph: RuleGraph, width: int = 100) -> str:
    """The tree as plain text, without colour: for files and golden tests."""
    buffer = io.StringIO()
    Console(file=buffer, width=width, color_system=None, force_terminal=False).print(to_tree(graph))
    return buffer.getvalue()


# --- drawing with Graphviz ----------------------------------------------------------------

IMAGE_FORMATS = ("svg", "png", "pdf")
TEXT_FORMATS = ("dot", "gv", "mmd", "md", "txt")


def render_image(dot: str, path: Path) -> None:
    """Draw DOT text to `path` (SVG, PNG or PDF by its suffix) with Graphviz's `dot`."""
    fmt = path.suffix.lstrip(".").lower()
    if fmt not in IMAGE_FORMATS:
        raise GraphRenderError(
            f"{path}: cannot draw a `.{fmt}` image; use .svg, .png or .pdf "
            "(or .dot / .mmd for text)"
        )
    binary = shutil.which("dot")
    if binary is None:
        raise GraphRenderError(
            f"{path}: drawing images needs Graphviz's `dot` program, which is not installed "
            "(apt install graphviz, brew install graphviz); or write DOT text with -o graph.dot"
        )
    done = subprocess.run(
        [binary, f"-T{fmt}", "-o", str(path)], input=dot, text=True, capture_output=True
    )
    if done.returncode != 0:
        raise GraphRenderError(f"{path}: dot failed: {done.stderr.strip()}")


# --- writing a graph in the format asked for ----------------------------------------------

GRAPH_FORMATS = ("dot", "mermaid", "tree")


def check_output(path: Path | None) -> None:
    """Refuse, before any work, an output file whose suffix names no format we write."""
    suffix = path.suffix.lower().lstrip(".") if path is not None else ""
    if path is not None and suffix not in (*IMAGE_FORMATS, *TEXT_FORMATS):
        raise GraphRenderError(
            f"{path}: write .svg, .png or .pdf to draw, or .dot, .mmd, .md or .txt for text"
        )


def graph_text(graph: RuleGraph, form: str) -> str:
    """The graph as `dot`, `mermaid` or a `tree` of plain text."""
    writers = {"dot": to_dot, "mermaid": to_mermaid, "tree": tree_text}
    if form not in writers:
        raise GraphRenderError(f"unknown graph format `{form}`: use {', '.join(GRAPH_FORMATS)}")
    return writers[form](graph)


def write_graph(graph: RuleGraph, form: str, path: Path) -> None:
    """An image (drawn by Graphviz, whatever `form`) for .svg/.png/.pdf; else the text."""
    check_output(path)
    if path.suffix.lower().lstrip(".") in IMAGE_FORMATS:
        render_image(to_dot(graph), path)
        return
    try:
        path.write_text(graph_text(graph, form), encoding="utf-8")
    except OSError as error:
        raise GraphRenderError(f"cannot write {path}: {error.strerror}") from None
