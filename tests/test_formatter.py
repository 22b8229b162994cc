from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given, settings

from conftest import GOLDEN_RULES, SHIPPED_RULES
from nudge_dsl.formatter import format_program, format_text
from nudge_dsl.parser import parse_text
from strategies import programs

FORMATTABLE = [p for p in [*SHIPPED_RULES, *GOLDEN_RULES] if parse_text(p.read_text()).ok]


def test_canonical_layout() -> None:
    messy = (
        "% leading comment\n"
        "to_target( X ):-on_target_floor( X ),not  below(X) . % trailing\n"
        "\n\n\n"
        ":- option   o(agent) over[north,south]with hidden=[16,16],frozen=true.\n"
        "a(X) :- b(X), /* inside */ c(X).\n"
        "0.50 :: d(X) :- \\+ e(X).\n"
        "long_head_name(X) :- first_body_atom(X), second_body_atom(X), third_body_atom(X),"
        " four(X).\n"
    )
    assert format_text(messy) == (
        "% leading comment\n"
        "to_target(X) :- on_target_floor(X), not below(X).  % trailing\n"
        "\n"
        ":- option o(agent) over [north, south] with hidden = [16, 16], frozen = true.\n"
        "/* inside */\n"
        "a(X) :- b(X), c(X).\n"
        "0.5 :: d(X) :- not e(X).\n"
        "long_head_name(X) :-\n"
        "    first_body_atom(X),\n"
        "    second_body_atom(X),\n"
        "    third_body_atom(X),\n"
        "    four(X).\n"
    )


def test_long_declarations_wrap_before_with() -> None:
    text = (
        ':- env meetingroom with n_buildings = 1, n_floors = 4, max_steps = 100, goal = "target".\n'
    )
    assert format_text(text) == (
        ":- env meetingroom\n"
        '    with n_buildings = 1, n_floors = 4, max_steps = 100, goal = "target".\n'
    )


def test_numbers_and_strings_survive() -> None:
    text = '0.00001 :: a :- b.\n:- valuation p(t) = "q\\"u\\\\o\\tte".\n'
    formatted = format_text(text)
    assert formatted == '1.0e-05 :: a :- b.\n:- valuation p(t) = "q\\"u\\\\o\\tte".\n'
    assert parse_text(formatted).program == parse_text(text).program


def test_files_with_syntax_errors_are_not_formatted() -> None:
    assert format_text("a :- b") is None


@pytest.mark.parametrize("path", SHIPPED_RULES, ids=lambda p: p.name)
def test_shipped_rules_are_formatted(path: Path) -> None:
    assert format_text(path.read_text()) == path.read_text()


@pytest.mark.parametrize("path", FORMATTABLE, ids=lambda p: p.name)
def test_idempotent_and_meaning_preserving_on_corpus(path: Path) -> None:
    text = path.read_text()
    once = format_text(text)
    assert format_text(once) == once
    assert parse_text(once).program == parse_text(text).program
    assert [c.text for c in parse_text(once).program.comments] == [
        c.text for c in parse_text(text).program.comments
    ]


@settings(max_examples=300, deadline=None)
@given(programs)
def test_random_programs_round_trip(program) -> None:
    text = format_program(program)
    parsed = parse_text(text)
    assert parsed.ok, [d.render() for d in parsed.diagnostics]
    assert parsed.program == program
    assert format_program(parsed.program) == text
