from __future__ import annotations

from pathlib import Path

from nudge_dsl import ast
from nudge_dsl.parser import _lark, parse_text


def only_clause(text: str):
    result = parse_text(text)
    assert result.ok, [d.render() for d in result.diagnostics]
    (clause,) = result.program.clauses
    return clause


def test_rule_with_weight_negation_and_constants() -> None:
    rule = only_clause("0.8 :: to_target(X) :- on_floor(X, f1), not wall(X), \\+ far(X, 2).")
    assert rule == ast.Rule(
        ast.Atom("to_target", (ast.Variable("X"),)),
        (
            ast.Literal(ast.Atom("on_floor", (ast.Variable("X"), ast.Constant("f1")))),
            ast.Literal(ast.Atom("wall", (ast.Variable("X"),)), negated=True),
            ast.Literal(ast.Atom("far", (ast.Variable("X"), ast.Constant("2"))), negated=True),
        ),
        0.8,
    )


def test_facts_and_zero_arity_atoms() -> None:
    assert only_clause("ready.") == ast.Rule(ast.Atom("ready"))
    assert only_clause("go :- ready.").body == (ast.Literal(ast.Atom("ready")),)


def test_declarations() -> None:
    assert only_clause(':- env meetingroom with n_floors = 4, goal = "target", fixed = true.') == (
        ast.EnvDecl(
            "meetingroom",
            (
                ast.Keyword("n_floors", 4),
                ast.Keyword("goal", "target"),
                ast.Keyword("fixed", True),
            ),
        )
    )
    assert only_clause(":- type enemy = [e1, e2, 3].") == ast.TypeDecl(
        "enemy", (ast.Constant("e1"), ast.Constant("e2"), ast.Constant("3"))
    )
    assert only_clause(':- valuation close(player, enemy) = "m:f".') == ast.ValuationDecl(
        ast.Signature("close", (ast.Name("player"), ast.Name("enemy"))), "m:f"
    )
    assert only_clause(":- action up(agent) = next.") == ast.ActionDecl(
        ast.Signature("up", (ast.Name("agent"),)), ast.Name("next")
    )
    option = only_clause(":- option o(agent) over [a, b] with hidden = [8, 8], frozen = [actor].")
    assert option == ast.OptionDecl(
        ast.Signature("o", (ast.Name("agent"),)),
        (ast.Name("a"), ast.Name("b")),
        (ast.Keyword("hidden", (8, 8)), ast.Keyword("frozen", (ast.Name("actor"),))),
    )


def test_spans_are_one_based_and_half_open() -> None:
    rule = only_clause("a(X) :-\n    b(X).")
    assert (rule.span.line, rule.span.column, rule.span.end_line, rule.span.end_column) == (
        1,
        1,
        2,
        10,
    )
    body_atom = rule.body[0].atom
    assert (body_atom.name_span.line, body_atom.name_span.column) == (2, 5)
    assert body_atom.name_span.end_column == 6


def test_comments_are_kept_with_positions() -> None:
    result = parse_text("% one\na. /* two\nlines */ b.\n")
    assert [(c.text, c.span.line) for c in result.program.comments] == [
        ("% one", 1),
        ("/* two\nlines */", 2),
    ]


def test_recovery_reports_each_bad_clause_and_keeps_the_good_ones() -> None:
    result = parse_text("a(X) :- b(X\nc :- d.\ne :- @.\nf :- g\nh :- i.\n")
    assert [d.code for d in result.diagnostics] == ["E001", "E002", "E004"]
    assert [c.head.predicate for c in result.program.clauses] == ["c", "f", "h"]


def test_missing_full_stop_at_end_of_file_is_repaired() -> None:
    result = parse_text("a :- b")
    assert [d.code for d in result.diagnostics] == ["E004"]
    assert result.program.clauses == (ast.Rule(ast.Atom("a"), (ast.Literal(ast.Atom("b")),)),)


def test_names_in_unparsed_clauses_are_remembered() -> None:
    assert parse_text("helper(X) :- p(X) q.\n").unparsed_names == {"helper", "p", "q"}


def test_every_terminal_is_named() -> None:
    names = {terminal.name for terminal in _lark().terminals}
    assert not [name for name in names if name.startswith("__")]
    grammar = (Path(__file__).parent.parent / "nudge_dsl" / "grammar.lark").read_text()
    rules = [line for line in grammar.splitlines() if ":" in line and not line.startswith("//")]
    assert not any('"' in line.split(":", 1)[1] for line in rules if line[:1].islower())


def test_messages_never_mention_internal_names() -> None:
    texts = ["a(", ":- option o over", "0.5 a.", ":- type t = [", "a :- not", "[", "a(X) :- b(X) c"]
    for text in texts:
        for diagnostic in parse_text(text).diagnostics:
            assert "__" not in diagnostic.message and "$END" not in diagnostic.message
            assert diagnostic.message.islower() or diagnostic.message[0].islower()


def test_parse_tables_are_cached_only_where_no_one_else_can_write(tmp_path, monkeypatch) -> None:
    """Lark unpickles its cache: a file another user could plant must never be read."""
    from nudge_dsl.parser import _table_cache

    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "private"))
    cache = _table_cache("grammar")
    assert (
        cache is not None and (tmp_path / "private" / "nudge-dsl").stat().st_mode & 0o777 == 0o700
    )
    shared = tmp_path / "shared"
    (shared / "nudge-dsl").mkdir(parents=True)
    (shared / "nudge-dsl").chmod(0o777)
    monkeypatch.setenv("XDG_CACHE_HOME", str(shared))
    assert _table_cache("grammar") is None
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("XDG_CACHE_HOME", "relative")  # the XDG spec says to ignore it
    _table_cache("grammar")
    assert not (tmp_path / "relative").exists()
