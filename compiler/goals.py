"""Option goals (`until ...`), compiled on their own and read crisply.

Each goal becomes a 0-ary rule `goal:NAME :- <goal>.`; with the rules its derived
predicates need, it forms a program of its own, so the meta policy's learned weights
never move a goal. A goal is read the way `compiler.crisp` reads a program: valuations
thresholded at 0.5, every rule kept, Boolean forward chaining; a goal's variables are
existential. The result is one Boolean per option and observation.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from types import MappingProxyType

import torch
from torch import nn

from .crisp import crisp_values
from .ir import Predicate, TypedProgram, goal_predicate
from .reasoner import TensorProgram
from .semantics import CompileOptions


def goal_program(program: TypedProgram, options: Sequence[str]) -> TypedProgram | None:
    """The goals of `options` (those that have one) and the rules they read, or None."""
    goals = [program.goals[name] for name in options if name in program.goals]
    if not goals:
        return None
    needed: set[str] = set()
    frontier = [literal.predicate for goal in goals for literal in goal.body]
    while frontier:
        predicate = frontier.pop()
        if predicate in needed:
            continue
        needed.add(predicate)
        for rule in program.rules:
            if rule.head.predicate == predicate:
                frontier += [literal.predicate for literal in rule.body]
    kept = [rule for rule in program.rules if rule.head.predicate in needed]
    rules = [*kept, *goals]
    rules = tuple(dataclasses.replace(rule, index=i) for i, rule in enumerate(rules))
    predicates = dict(program.predicates)
    for name in options:
        if name in program.goals:
            head = goal_predicate(name)
            predicates[head] = Predicate(head, "goal", (), program.goals[name].span)
    return dataclasses.replace(program, predicates=MappingProxyType(predicates), rules=rules)


class GoalProgram(nn.Module):
    """`reached(obs)`: (B, K) bool, option k's goal holds on each observation (False for
    an option without a goal). It has no parameters."""

    def __init__(self, program: TypedProgram, options: Sequence[str]) -> None:
        super().__init__()
        self.options = tuple(options)
        typed = goal_program(program, self.options)
        self.compiled = None if typed is None else TensorProgram(typed, CompileOptions())
        for parameter in self.parameters():
            parameter.requires_grad_(False)
        columns, has_goal = [], []
        for name in self.options:
            known = self.compiled is not None and name in program.goals
            columns.append(self.compiled.atoms.index(goal_predicate(name), ()) if known else 0)
            has_goal.append(known)
        self.register_buffer("columns", torch.tensor(columns, dtype=torch.long), False)
        self.register_buffer("has_goal", torch.tensor(has_goal, dtype=torch.bool), False)
        rules = 0 if self.compiled is None else len(typed.rules)
        self.register_buffer("kept", torch.ones(rules, dtype=torch.bool), False)

    @property
    def any(self) -> bool:
        return self.compiled is not None

    @torch.no_grad()
    def reached(self, obs: torch.Tensor) -> torch.Tensor:
        if self.compiled is None:
            return torch.zeros(len(obs), len(self.options), dtype=torch.bool)
        values = crisp_values(self.compiled, self.compiled.initial_values(obs), self.kept)
        return (values[:, self.columns] > 0.5) & self.has_goal
