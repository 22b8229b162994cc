"""The checker's messages are declared once, in checks/messages.py, each with its code;
a diagnostic fills exactly its message's fields."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from nudge_dsl.checks import messages as M
from nudge_dsl.diagnostics import CODES

CHECKS = Path(M.__file__).parent
DECLARED = {name: value for name, value in vars(M).items() if isinstance(value, M.Message)}
PARSER_CODES = {"E001", "E002", "E003", "E004", "E005", "E006", "E007"}  # made by the parser


def test_a_message_fills_exactly_its_fields() -> None:
    text, hint = M.ARITY.format(
        {"predicate": "p", "expected": "1 argument", "given": "2 are", "indicator": "p/1",
         "where": "declared", "line": 3}
    )  # fmt: skip
    assert text == "`p` takes 1 argument, but 2 are given"
    assert hint == "`p/1` is declared on line 3"
    with pytest.raises(TypeError, match=r"missing \['line'\], unexpected \['row'\]"):
        M.ARITY.format({**dict.fromkeys(M.ARITY.fields - {"line"}, ""), "row": 3})


def test_an_empty_hint_is_no_hint() -> None:
    for nothing in ("", None):  # `known_list` gives None for an empty list
        assert M.UNDEFINED_PREDICATE.format({"indicator": "p/1", "suggestion": nothing})[1] is None


def test_a_hint_a_checker_has_none_for_reads_as_no_hint(tmp_path: Path) -> None:
    from nudge_dsl.checks import check_source
    from nudge_dsl.source import SourceFile

    text = ":- type t = [].\n:- type u = [c].\n:- valuation p(t).\nq :- p(c).\n"
    result = check_source(SourceFile("empty.pl", text))
    (mismatch,) = [d for d in result.diagnostics if d.code == "E103"]
    assert mismatch.hint is None and "None" not in mismatch.message


def test_a_message_needs_a_known_code_and_named_fields() -> None:
    with pytest.raises(ValueError, match="unknown code E999"):
        M.Message("E999", "no such code")
    with pytest.raises(ValueError, match="name every field"):
        M.Message("E101", "undefined predicate `{}`")


def test_every_code_but_the_parsers_has_a_message() -> None:
    assert {m.code for m in DECLARED.values()} == set(CODES) - PARSER_CODES


def test_every_message_is_used_and_no_code_is_written_out_elsewhere() -> None:
    sources = {p.name: p.read_text() for p in CHECKS.glob("*.py") if p.name != "messages.py"}
    text = "\n".join(sources.values())
    text += (CHECKS.parent / "runtime" / "factories.py").read_text()  # NO_ENV_TO_TRAIN
    unused = [name for name in DECLARED if not re.search(rf"\b(M\.)?{name}\b", text)]
    assert unused == []
    for name, source in sources.items():
        assert not re.findall(r"\"[EW]\d{3}\"", source), name
