"""Spelling suggestions for hints: the closest known name to a mistyped one."""

from __future__ import annotations

import difflib
from collections.abc import Iterable


def closest(name: str, candidates: Iterable[str]) -> str | None:
    matches = difflib.get_close_matches(name, sorted(set(candidates)), n=1, cutoff=0.6)
    return matches[0] if matches else None


def did_you_mean(name: str, candidates: Iterable[str]) -> str | None:
    match = closest(name, candidates)
    return f"did you mean `{match}`?" if match else None


_DIGIT_LOOKALIKES = {"0": "O", "1": "I", "2": "Z", "5": "S", "6": "G", "8": "B"}


def variable_lookalike(token: str) -> str | None:
    """`O2` for `02`: the variable a digit-led constant was probably meant to be."""
    first = _DIGIT_LOOKALIKES.get(token[0])
    return first + token[1:] if first else None
