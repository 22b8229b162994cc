"""Diagnostics: stable codes, the located messages built from them, and their rendering."""

from __future__ import annotations

import json
from collections.abc import Iterable
from dataclasses import dataclass
from enum import Enum

from .source import SourceFile, Span


class Severity(str, Enum):
    ERROR = "error"
    WARNING = "warning"


@dataclass(frozen=True)
class Code:
    """A stable diagnostic code; `E0xx` syntax, `E1xx` semantic, `W2xx` lint."""

    id: str
    severity: Severity
    title: str


CODES: dict[str, Code] = {
    code.id: code
    for code in (
        Code("E001", Severity.ERROR, "unexpected token"),
        Code("E002", Severity.ERROR, "unexpected character"),
        Code("E003", Severity.ERROR, "unterminated string or comment"),
        Code("E004", Severity.ERROR, "missing full stop"),
        Code("E005", Severity.ERROR, "invalid escape or number"),
        Code("E006", Severity.ERROR, "malformed NUDGE rule-set line"),
        Code("E007", Severity.ERROR, "file is not UTF-8"),
        Code("E101", Severity.ERROR, "undefined predicate"),
        Code("E102", Severity.ERROR, "arity mismatch"),
        Code("E103", Severity.ERROR, "type mismatch makes the rule dead"),
        Code("E104", Severity.ERROR, "unsafe variable"),
        Code("E105", Severity.ERROR, "unknown constant"),
        Code("E106", Severity.ERROR, "duplicate declaration"),
        Code("E107", Severity.ERROR, "cycle through negation"),
        Code("E108", Severity.ERROR, "valuation function not found"),
        Code("E109", Severity.ERROR, "valuation function has the wrong arity"),
        Code("E110", Severity.ERROR, "unknown environment action"),
        Code("E111", Severity.ERROR, "unknown or missing environment"),
        Code("E112", Severity.ERROR, "unknown type"),
        Code("E113", Severity.ERROR, "unknown option or action in an option's choices"),
        Code("E114", Severity.ERROR, "rule weight out of range"),
        Code("E115", Severity.ERROR, "rule derives a valuation predicate"),
        Code("E116", Severity.ERROR, "invalid keyword argument"),
        Code("E117", Severity.ERROR, "cycle in the option hierarchy"),
        Code("E118", Severity.ERROR, "rule for an option that its parent chooses neurally"),
        Code("E119", Severity.ERROR, "empty type"),
        Code("E120", Severity.ERROR, "argument type that cannot be inferred"),
        Code("E121", Severity.ERROR, "goal that reads an option or action head"),
        Code("E122", Severity.ERROR, "time-out outside 1 to 2**31 - 1 steps"),
        Code("W201", Severity.WARNING, "singleton variable"),
        Code("W202", Severity.WARNING, "duplicate rule"),
        Code("W203", Severity.WARNING, "unused declaration"),
        Code("W204", Severity.WARNING, "head that no rule derives"),
        Code("W205", Severity.WARNING, "constant that looks like a variable"),
        Code("W206", Severity.WARNING, "goal that holds wherever the option is chosen"),
        Code("W207", Severity.WARNING, "goal that can never hold"),
        Code("W208", Severity.WARNING, "option checkpoint file missing"),
    )
}


@dataclass(frozen=True)
class Diagnostic:
    """One located problem: where, which code, what is wrong, and how to fix it."""

    source: SourceFile
    span: Span
    code: str
    message: str
    hint: str | None = None

    @property
    def severity(self) -> Severity:
        return CODES[self.code].severity

    @property
    def is_error(self) -> bool:
        return self.severity is Severity.ERROR

    @property
    def headline(self) -> str:
        """`path:line:col: error[E101]: message`, the first line of the rendering."""
        span = self.span
        return (
            f"{self.source.name}:{span.line}:{span.column}: "
            f"{self.severity.value}[{self.code}]: {self.message}"
        )

    def render(self) -> str:
        """The headline, the source line, a caret under the span, and the hint."""
        line_text = self.source.line_text(self.span.line).expandtabs(1)
        gutter = str(self.span.line)
        pad = " " * len(gutter)
        width = _caret_width(self.span, len(line_text))
        lines = [
            self.headline,
            f"{gutter} | {line_text}".rstrip(),
            f"{pad} | {' ' * (self.span.column - 1)}{'^' * width}",
        ]
        if self.hint:
            lines.append(f"{pad} = hint: {self.hint}")
        return "\n".join(lines)

    def to_json(self) -> dict[str, object]:
        span = self.span
        return {
            "path": self.source.name,
            "line": span.line,
            "column": span.column,
            "end_line": span.end_line,
            "end_column": span.end_column,
            "severity": self.severity.value,
            "code": self.code,
            "message": self.message,
            "hint": self.hint,
        }


def _caret_width(span: Span, line_length: int) -> int:
    if span.end_line != span.line:
        return max(1, line_length - span.column + 1)
    return max(1, span.end_column - span.column)


def sort_diagnostics(diagnostics: Iterable[Diagnostic]) -> list[Diagnostic]:
    return sorted(diagnostics, key=lambda d: (d.source.name, d.span.start_offset, d.code))


def summary_line(diagnostics: list[Diagnostic], files: int) -> str:
    errors = sum(d.is_error for d in diagnostics)
    warnings = len(diagnostics) - errors
    checked = f"{files} file{'s' if files != 1 else ''} checked"
    if not diagnostics:
        return f"{checked}: no problems"
    parts = []
    if errors:
        parts.append(f"{errors} error{'s' if errors != 1 else ''}")
    if warnings:
        parts.append(f"{warnings} warning{'s' if warnings != 1 else ''}")
    return f"{checked}: {', '.join(parts)}"


def render_text(diagnostics: list[Diagnostic], files: int) -> str:
    blocks = [d.render() for d in diagnostics]
    return "\n\n".join([*blocks, summary_line(diagnostics, files)])


def render_json(diagnostics: list[Diagnostic], files: int) -> str:
    errors = sum(d.is_error for d in diagnostics)
    return json.dumps(
        {
            "files": files,
            "errors": errors,
            "warnings": len(diagnostics) - errors,
            "diagnostics": [d.to_json() for d in diagnostics],
        },
        indent=2,
    )
