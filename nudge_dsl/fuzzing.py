"""Mutations of rule files and the front-end invariants they must keep, for fuzzing.

Used by the test suite and by `benchmarks/fuzz_front_end.py`: whatever the input,
the front end returns diagnostics whose spans lie inside the text, never a traceback.
"""

from __future__ import annotations

import random
import re
from collections.abc import Iterator
from dataclasses import dataclass

from .checks import check_source
from .diagnostics import render_json, render_text
from .formatter import format_program
from .parser import parse
from .source import SourceFile

_TOKEN = re.compile(r"\s+|:-|::|\\\+|[A-Za-z0-9_]+|\"[^\"\n]*\"|.", re.DOTALL)
_ALPHABET = "abcXYZ_019 .,:-()[]=\"%/*\\+\n\t'@;"


def tokens(text: str) -> list[str]:
    return _TOKEN.findall(text)


def mutate(text: str, rng: random.Random) -> str:
    """One random edit: delete, duplicate or replace a token, swap characters, truncate."""
    parts = tokens(text) or [""]
    choice = rng.randrange(6)
    index = rng.randrange(len(parts))
    if choice == 0:
        del parts[index]
    elif choice == 1:
        parts.insert(index, parts[index])
    elif choice == 2:
        parts[index] = rng.choice(parts)
    elif choice == 3 and len(text) > 1:
        i = rng.randrange(len(text) - 1)
        return text[:i] + text[i + 1] + text[i] + text[i + 2 :]
    elif choice == 4:
        return text[: rng.randrange(len(text) + 1)]
    else:
        parts.insert(index, rng.choice(_ALPHABET))
    return "".join(parts)


def mutants(corpus: list[SourceFile], count: int, seed: int = 0) -> Iterator[SourceFile]:
    """`count` mutants of the corpus, each one to three edits away from a corpus file."""
    rng = random.Random(seed)
    for _ in range(count):
        source = rng.choice(corpus)
        text = source.text
        for _ in range(rng.randint(1, 3)):
            text = mutate(text, rng)
        yield SourceFile(source.name, text)


@dataclass(frozen=True)
class Violation:
    source: SourceFile
    problem: str


def exercise(source: SourceFile) -> Violation | None:
    """Run the whole front end on `source`; describe any broken invariant."""
    result = check_source(source)
    length = len(source.text)
    for diagnostic in result.diagnostics:
        span = diagnostic.span
        if not (0 <= span.start_offset <= span.end_offset <= length and span.line >= 1):
            return Violation(source, f"span out of range: {diagnostic.headline}")
    render_text(list(result.diagnostics), 1)
    render_json(list(result.diagnostics), 1)
    parsed = parse(source)
    if parsed.ok:
        formatted = format_program(parsed.program)
        again = parse(SourceFile(source.name, formatted))
        if not again.ok or again.program != parsed.program:
            return Violation(source, "formatting changed the program")
    return None
