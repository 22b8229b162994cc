"""The canonical layout of a rule file, with its comments kept.

Laws (tested): `format(format(x)) == format(x)` and `parse(format(x)) == parse(x)`
up to spans. A comment inside a clause moves above it; a comment on the line where a
clause ends stays at the end of that line; one blank line survives where there were any.
"""

from __future__ import annotations

from dataclasses import dataclass

from . import ast
from .diagnostics import Diagnostic
from .parser import parse
from .source import SourceFile

LINE_WIDTH = 80
INDENT = "    "


@dataclass(frozen=True)
class FormatResult:
    text: str | None
    diagnostics: tuple[Diagnostic, ...]

    @property
    def ok(self) -> bool:
        return self.text is not None


def format_source(source: SourceFile) -> FormatResult:
    """Format a file; a file with syntax errors is left alone and its errors returned."""
    parsed = parse(source)
    if parsed.diagnostics:
        return FormatResult(None, parsed.diagnostics)
    return FormatResult(format_program(parsed.program), ())


def format_text(text: str) -> str | None:
    return format_source(SourceFile("<string>", text)).text


@dataclass(frozen=True)
class _Item:
    text: str
    first_line: int
    last_line: int


def format_program(program: ast.Program) -> str:
    items = _items(program)
    lines: list[str] = []
    previous: _Item | None = None
    for item in items:
        if previous is not None and item.first_line > previous.last_line + 1:
            lines.append("")
        lines.append(item.text)
        previous = item
    return "\n".join(lines) + "\n" if lines else ""


def _items(program: ast.Program) -> list[_Item]:
    """Clauses and comments in source order, each comment placed as leading or trailing."""
    comments = list(program.comments)
    items: list[_Item] = []
    for clause in program.clauses:
        span = clause.span
        leading = [c for c in comments if c.span.start_offset < span.end_offset]
        comments = [c for c in comments if c.span.start_offset >= span.end_offset]
        trailing = [c for c in comments if c.span.line == span.end_line]
        comments = [c for c in comments if c.span.line != span.end_line]
        for comment in leading:
            line = min(comment.span.line, span.line)
            items.append(_Item(comment.text, line, min(comment.span.end_line, span.line - 1)))
        text = format_clause(clause)
        if trailing:
            text += "  " + " ".join(comment.text for comment in trailing)
        last_line = max([span.end_line, *(c.span.end_line for c in trailing)])
        items.append(_Item(text, span.line, last_line))
    items += [_Item(c.text, c.span.line, c.span.end_line) for c in comments]
    return items


def format_clause(clause: ast.Clause) -> str:
    if isinstance(clause, ast.Rule):
        return format_rule(clause)
    return _format_declaration(clause)


def format_rule(rule: ast.Rule) -> str:
    weight = f"{format_number(rule.weight)} :: " if rule.weight is not None else ""
    head = weight + format_atom(rule.head)
    if not rule.body:
        return head + "."
    body = [format_literal(literal) for literal in rule.body]
    single = f"{head} :- {', '.join(body)}."
    if len(single) <= LINE_WIDTH:
        return single
    return f"{head} :-\n" + ",\n".join(INDENT + literal for literal in body) + "."


def format_literal(literal: ast.Literal) -> str:
    return ("not " if literal.negated else "") + format_atom(literal.atom)


def format_atom(atom: ast.Atom) -> str:
    if not atom.args:
        return atom.predicate
    return f"{atom.predicate}({', '.join(arg.name for arg in atom.args)})"


def format_signature(signature: ast.Signature) -> str:
    if not signature.arg_types:
        return signature.name
    return f"{signature.name}({', '.join(t.value for t in signature.arg_types)})"


def _format_declaration(decl: ast.Declaration) -> str:
    if isinstance(decl, ast.EnvDecl):
        name = format_string(decl.name) if decl.is_reference else decl.name
        name = f"gym({format_string(decl.name)})" if decl.is_gym_id else name
        return _with_keywords(f":- env {name}", decl.keywords)
    if isinstance(decl, ast.TypeDecl):
        return f":- type {decl.name} = [{', '.join(c.name for c in decl.constants)}]."
    if isinstance(decl, ast.ValuationDecl):
        binding = f" = {format_string(decl.binding)}" if decl.binding is not None else ""
        return f":- valuation {format_signature(decl.signature)}{binding}."
    if isinstance(decl, ast.ActionDecl):
        return f":- action {format_signature(decl.signature)} = {decl.action.value}."
    return _format_option(decl)


def _format_option(decl: ast.OptionDecl) -> str:
    """One line when it fits; otherwise `until`, `within` and `with` each on their own."""
    choices = ", ".join(choice.value for choice in decl.choices)
    opening = f":- option {format_signature(decl.signature)} over [{choices}]"
    parts = []
    if decl.goal:
        parts.append("until " + ", ".join(format_literal(literal) for literal in decl.goal))
    if decl.timeout is not None:
        parts.append(f"within {decl.timeout}")
    if decl.keywords:
        listed = ", ".join(f"{k.name} = {format_value(k.value)}" for k in decl.keywords)
        parts.append(f"with {listed}")
    single = " ".join([opening, *parts]) + "."
    if len(single) <= LINE_WIDTH:
        return single
    return "\n".join([opening, *(INDENT + part for part in parts)]) + "."


def _with_keywords(opening: str, keywords: tuple[ast.Keyword, ...]) -> str:
    if not keywords:
        return opening + "."
    listed = ", ".join(f"{k.name} = {format_value(k.value)}" for k in keywords)
    single = f"{opening} with {listed}."
    if len(single) <= LINE_WIDTH:
        return single
    return f"{opening}\n{INDENT}with {listed}."


def format_value(value: ast.Value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, ast.Name):
        return value.value
    if isinstance(value, tuple):
        return "[" + ", ".join(format_value(item) for item in value) + "]"
    if isinstance(value, str):
        return format_string(value)
    if isinstance(value, float):
        return format_number(value)
    return str(value)


def format_number(number: float) -> str:
    """The shortest text that reads back as the same float and that the lexer accepts."""
    text = repr(float(number))
    if "e" in text:
        mantissa, exponent = text.split("e")
        if "." not in mantissa:
            mantissa += ".0"
        return f"{mantissa}e{exponent}"
    return text


def format_string(text: str) -> str:
    escaped = (
        text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n").replace("\t", "\\t")
    )
    return f'"{escaped}"'
