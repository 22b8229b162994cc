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


def variable_lookalike(token: str) -> str | None:
    """`O2` for `02`: the variable a zero-led constant was probably meant to be."""
    return "O" + token[1:] if len(token) > 1 and token[0] == "0" else None
