"""The search on a synthetic teacher whose policy is a known rule, and batched scoring."""

from __future__ import annotations

from pathlib import Path

import pytest
import torch

from nudge_dsl.checks import check_source
from nudge_dsl.search.beam import (
    SearchInputError,
    SearchSettings,
    read_search_file,
    search,
    write_rule_file,
)
from nudge_dsl.search.refinement import Literal
from nudge_dsl.search.scoring import scores
from nudge_dsl.search.teacher import TeacherStates
from nudge_dsl.source import SourceFile

SEARCH_FILE = """\
% A search file: two action heads, three valuations, one of them true on every state.
:- env meetingroom.
:- type thing = [it].
:- valuation p(thing).
:- valuation q(thing).
:- valuation always(thing).
:- action a(thing) = north.
:- action b(thing) = south.

% this rule of a searched head is left out of the search
a(X) :- q(X).
"""
FUNCTIONS = {
    "p": lambda obs, x: obs[:, 0],
    "q": lambda obs, x: obs[:, 1],
    "always": lambda obs, x: torch.ones_like(obs[:, 0]),
}


def synthetic_teacher(states: int = 2_000, seed: int = 0) -> TeacherStates:
    """A teacher that picks `north` exactly where p and not q hold, else `south`."""
    generator = torch.Generator().manual_seed(seed)
    obs = torch.randint(0, 2, (states, 2), generator=generator).float()
    north = obs[:, 0] * (1 - obs[:, 1])
    probabilities = torch.stack([north, 1 - north], dim=1).double()
    return TeacherStates(obs, probabilities, ("north", "south"), "meetingroom", "synthetic", seed)


@pytest.fixture
def search_file(tmp_path: Path) -> Path:
    path = tmp_path / "search.pl"
    path.write_text(SEARCH_FILE)
    return path


def test_the_search_recovers_the_teachers_rule_at_depth_2_with_negation(search_file) -> None:
    teacher = synthetic_teacher()
    file = read_search_file(search_file, teacher, True, FUNCTIONS)
    result = search(file, teacher, SearchSettings(beam=4, depth=2, top=2, negation=True))
    best = {head.head.name: head.rules[0] for head in result.heads}
    assert best["a"].clause.text() == "a(X) :- p(X), not q(X)."
    assert best["a"].score == pytest.approx(1.0)
    assert best["a"].depth == 2
    # south is the complement, `not p or q`: no conjunction is exact, the best covers most
    assert best["b"].precision == pytest.approx(1.0)


def test_without_negation_the_rule_is_out_of_reach(search_file) -> None:
    teacher = synthetic_teacher()
    file = read_search_file(search_file, teacher, False, FUNCTIONS)
    result = search(file, teacher, SearchSettings(beam=4, depth=2, top=3))
    found = [r.clause.text() for r in result.heads[0].rules]
    assert "a(X) :- p(X), not q(X)." not in found
    assert found[0] == "a(X) :- p(X)."
    assert result.heads[0].rules[0].score < 1.0


def test_a_literal_true_on_every_state_is_dropped(search_file) -> None:
    teacher = synthetic_teacher()
    file = read_search_file(search_file, teacher, True, FUNCTIONS)
    result = search(file, teacher, SearchSettings(beam=8, depth=3, top=8, negation=True))
    for head in result.heads:
        for rule in head.rules:
            assert "always" not in rule.clause.text()


def test_the_searched_file_checks_keeps_the_declarations_and_drops_the_heads_rules(
    search_file,
) -> None:
    teacher = synthetic_teacher()
    file = read_search_file(search_file, teacher, True, FUNCTIONS)
    settings = SearchSettings(beam=4, depth=2, top=2, negation=True)
    text = write_rule_file(file, search(file, teacher, settings), teacher, settings)
    checked = check_source(SourceFile("searched.pl", text), valuations=FUNCTIONS)
    assert checked.ok, checked.errors
    assert "a(X) :- q(X)." not in text and "this rule of a searched head" not in text
    assert text.startswith("% Found by `nudge search` from the teacher run\n%   synthetic\n")
    assert "A search file" not in text
    assert "% score 1.000, precision 1.000, coverage 1.000, fires on" in text
    # the formatter's layout, so `nudge fmt --check` passes on it
    from nudge_dsl.formatter import format_text

    assert format_text(text) == text


def test_batched_truth_equals_each_candidate_alone(search_file) -> None:
    teacher = synthetic_teacher(300)
    file = read_search_file(search_file, teacher, True, FUNCTIONS)
    from nudge_dsl.search.scoring import CandidateScorer

    scorer = CandidateScorer(file.background, "search.pl", teacher.observations, FUNCTIONS)
    bodies = [
        (Literal("p", ("X",)),),
        (Literal("p", ("X",)), Literal("q", ("X",), True)),
        (Literal("q", ("X",), True),),
        (Literal("always", ("X",)), Literal("q", ("X",))),
    ]
    single = [{"X": "it"}] * len(bodies)
    together = scorer.truth(bodies, single)
    alone = torch.cat([scorer.truth([body], [{"X": "it"}]) for body in bodies])
    assert torch.equal(together, alone)
    p, q = teacher.observations[:, 0].double(), teacher.observations[:, 1].double()
    assert torch.equal(together[1], p * (1 - q))


def test_scores_by_hand() -> None:
    truth = torch.tensor([[1.0, 1.0, 0.0, 0.0], [1.0, 1.0, 1.0, 1.0]], dtype=torch.float64)
    teacher = torch.tensor([[1.0, 0.0, 1.0, 0.0]] * 2, dtype=torch.float64)
    measured = scores(truth, teacher)
    assert measured.precision.tolist() == [0.5, 0.5]
    assert measured.coverage.tolist() == [0.5, 1.0]
    assert measured.score.tolist() == pytest.approx([0.5, 2 / 3])
    assert measured.support.tolist() == [0.5, 1.0]


def test_a_head_the_teacher_never_chooses_is_named(search_file) -> None:
    teacher = TeacherStates(
        torch.zeros(4, 2), torch.ones(4, 2) / 2, ("east", "west"), "meetingroom", "run-x", 0
    )
    with pytest.raises(SearchInputError, match="head `a` goes to `north`, which the teacher"):
        read_search_file(search_file, teacher, False, FUNCTIONS)


def test_the_rules_of_a_head_complement_each_other(search_file) -> None:
    # the teacher goes north where p or q holds: no one conjunction covers it, two rules do
    teacher = synthetic_teacher()
    p, q = teacher.observations[:, 0], teacher.observations[:, 1]
    north = torch.maximum(p, q).double()
    teacher = TeacherStates(
        teacher.observations, torch.stack([north, 1 - north], 1), teacher.choices, "mr", "t", 0
    )
    file = read_search_file(search_file, teacher, True, FUNCTIONS)
    result = search(file, teacher, SearchSettings(beam=4, depth=2, top=3, negation=True))
    a = result.heads[0]
    assert sorted(r.clause.text() for r in a.rules) == ["a(X) :- p(X).", "a(X) :- q(X)."]
    assert a.together == pytest.approx(1.0)
    assert a.rules[0].score < 1.0


def test_rules_follow_the_teachers_most_probable_choice(search_file) -> None:
    # a hesitant teacher: 0.6 for north where p and not q, 0.45 elsewhere
    teacher = synthetic_teacher()
    exact = teacher.probabilities[:, 0]
    north = 0.45 + 0.15 * exact
    hesitant = TeacherStates(
        teacher.observations, torch.stack([north, 1 - north], 1), teacher.choices, "mr", "t", 0
    )
    assert torch.equal(hesitant.chose(0), exact)
    file = read_search_file(search_file, hesitant, True, FUNCTIONS)
    result = search(file, hesitant, SearchSettings(beam=4, depth=2, top=1, negation=True))
    assert result.heads[0].rules[0].clause.text() == "a(X) :- p(X), not q(X)."


def test_kept_rules_are_written_once_and_the_search_ignores_them(tmp_path: Path) -> None:
    path = tmp_path / "search.pl"
    path.write_text(SEARCH_FILE + "b(X) :- q(X).\n")
    teacher = synthetic_teacher()
    file = read_search_file(path, teacher, True, FUNCTIONS)
    settings = SearchSettings(beam=4, depth=2, top=3, negation=True)

    def texts(result) -> dict[str, list[str]]:
        return {h.head.name: [r.clause.text() for r in h.rules] for h in result.heads}

    found = texts(search(file, teacher, settings))
    assert "b(X) :- q(X)." in found["b"]  # what the search finds for b without the kept rule
    keep = SearchSettings(beam=4, depth=2, top=3, negation=True, keep=True)
    result = search(file, teacher, keep)
    # the same choice as without, less the rule whose truth equals the kept one
    assert texts(result) == {
        "a": found["a"],
        "b": [rule for rule in found["b"] if rule != "b(X) :- q(X)."],
    }
    assert result.given == 2 and result.kept
    text = write_rule_file(file, result, teacher, keep)
    assert "% The search file's own rules of these heads are kept, above the found ones.\n" in text
    assert text.count("a(X) :- q(X).") == 1 and text.count("b(X) :- q(X).") == 1
    assert text.index("b(X) :- q(X).") < text.index("a(X) :- p(X), not q(X).")
    assert check_source(SourceFile("searched.pl", text), valuations=FUNCTIONS).ok
    from nudge_dsl.formatter import format_text

    assert format_text(text) == text
    plain = write_rule_file(file, search(file, teacher, settings), teacher, settings)
    assert "kept" not in plain and "a(X) :- q(X)." not in plain
