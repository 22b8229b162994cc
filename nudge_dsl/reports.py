"""Reading what was learned: the rule file with its learned weights."""

from __future__ import annotations

from dataclasses import replace

from . import ast
from .formatter import format_program


def weighted_program(program: ast.Program, weights: list[float]) -> str:
    """The rule file with each rule's weight set to its learned value, comments kept."""
    rules = iter(weights)
    clauses = tuple(
        replace(clause, weight=round(float(next(rules)), 6))
        if isinstance(clause, ast.Rule)
        else clause
        for clause in program.clauses
    )
    return format_program(replace(program, clauses=clauses))
