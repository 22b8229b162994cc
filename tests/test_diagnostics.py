from __future__ import annotations

import json

from nudge_dsl.diagnostics import CODES, Diagnostic, Severity, render_json, render_text
from nudge_dsl.source import SourceFile

SOURCE = SourceFile("rules/x.pl", "first line\n\tto_target(X) :- on_targt_floor(X).\n")


def diagnostic(code: str = "E101", hint: str | None = "did you mean `on_target_floor`?"):
    return Diagnostic(
        SOURCE,
        SOURCE.span_at(SOURCE.text.index("on_targt"), 14),
        code,
        "undefined predicate `on_targt_floor/1`",
        hint,
    )


def test_render_with_caret_and_hint() -> None:
    assert diagnostic().render() == (
        "rules/x.pl:2:18: error[E101]: undefined predicate `on_targt_floor/1`\n"
        "2 |  to_target(X) :- on_targt_floor(X).\n"
        "  |                  ^^^^^^^^^^^^^^\n"
        "  = hint: did you mean `on_target_floor`?"
    )


def test_summary_counts_errors_and_warnings() -> None:
    warning = diagnostic("W201", None)
    assert render_text([diagnostic(), warning], 2).splitlines()[-1] == (
        "2 files checked: 1 error, 1 warning"
    )
    assert render_text([], 1) == "1 file checked: no problems"


def test_json_carries_the_same_fields() -> None:
    payload = json.loads(render_json([diagnostic()], 1))
    assert payload["diagnostics"] == [
        {
            "path": "rules/x.pl",
            "line": 2,
            "column": 18,
            "end_line": 2,
            "end_column": 32,
            "severity": "error",
            "code": "E101",
            "message": "undefined predicate `on_targt_floor/1`",
            "hint": "did you mean `on_target_floor`?",
        }
    ]


def test_codes_are_grouped_by_family() -> None:
    for code in CODES.values():
        family = {"E0": "syntax", "E1": "semantic", "W2": "lint"}[code.id[:2]]
        assert (code.severity is Severity.WARNING) == (family == "lint")


def test_empty_span_at_end_of_line_gets_one_caret() -> None:
    source = SourceFile("a.pl", "a :- b")
    found = Diagnostic(source, source.span_at(6, 0), "E004", "missing `.`")
    assert found.render().splitlines()[-1] == "  |       ^"
