"""No input ever produces a traceback: 10,000+ fuzzed inputs through the whole front end."""

from __future__ import annotations

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from conftest import GOLDEN_RULES, SHIPPED_RULES
from nudge_dsl.fuzzing import exercise, mutants
from nudge_dsl.source import SourceFile

CORPUS = [SourceFile.read(path) for path in [*SHIPPED_RULES, *GOLDEN_RULES]]
MUTANTS = 9_000
RANDOM_TEXTS = 1_500
GRAMMAR_ALPHABET = st.sampled_from([*"abXY_09 .,:-()[]=\"%/*\\+\n'@;\t", "not ", ":- "])


def test_mutants_of_the_corpus() -> None:
    violations = [v for v in map(exercise, mutants(CORPUS, MUTANTS, seed=2026)) if v]
    assert not violations, violations[0]


@settings(max_examples=RANDOM_TEXTS // 2, deadline=None, suppress_health_check=list(HealthCheck))
@given(st.text(max_size=200))
def test_random_unicode_text(text: str) -> None:
    assert exercise(SourceFile("fuzz.pl", text)) is None


@settings(max_examples=RANDOM_TEXTS // 2, deadline=None, suppress_health_check=list(HealthCheck))
@given(st.lists(GRAMMAR_ALPHABET, max_size=80).map("".join))
def test_random_text_from_the_grammar_alphabet(text: str) -> None:
    assert exercise(SourceFile("fuzz.pl", text)) is None


def test_fuzz_budget_is_at_least_ten_thousand() -> None:
    assert MUTANTS + RANDOM_TEXTS >= 10_000
