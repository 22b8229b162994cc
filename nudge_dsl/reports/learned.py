"""Reading what was learned: the rule file with its learned weights.

`learned_program` prints a valid rule file: the declarations as written, then the rules
grouped by head (in order of first appearance) and sorted by learned weight, each in the
language's weighted form `0.93 :: head :- body.`. It re-parses and recompiles to the same
program with the same weights, up to the order of rules (see `learned_rules`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

from nudge_dsl import ast
from nudge_dsl.errors import UserError
from nudge_dsl.formatter import format_clause, format_program, format_rule

if TYPE_CHECKING:
    from nudge_dsl.training.session import Session

WEIGHT_DIGITS = 6


@dataclass(frozen=True)
class LearnedRule:
    rule: ast.Rule  # the rule with its learned weight, rounded to WEIGHT_DIGITS
    index: int  # its position among the rules of the trained file
    head: str  # name/arity

    @property
    def weight(self) -> float:
        return self.rule.weight


def learned_rules(
    program: ast.Program, weights: Sequence[float], min_weight: float | None = None
) -> list[LearnedRule]:
    """Rules with learned weights, grouped by head and sorted by weight (highest first)."""
    rules = program.rules
    if len(rules) != len(weights):
        raise ValueError(f"{len(rules)} rules but {len(weights)} weights")
    learned = [
        LearnedRule(
            replace(rule, weight=round(float(weight), WEIGHT_DIGITS)),
            index,
            f"{rule.head.predicate}/{len(rule.head.args)}",
        )
        for index, (rule, weight) in enumerate(zip(rules, weights, strict=True))
    ]
    heads = list(dict.fromkeys(rule.head for rule in learned))
    ordered = sorted(learned, key=lambda r: (heads.index(r.head), -r.weight, r.index))
    if min_weight is not None:
        ordered = [r for r in ordered if r.weight >= min_weight]
    return ordered


def learned_program(
    program: ast.Program,
    weights: Sequence[float],
    min_weight: float | None = None,
    title: str | None = None,
) -> str:
    """The rule file of `learned_rules`: declarations kept, one comment line per head."""
    lines = [f"% {line}" for line in (title or "").splitlines()]
    declarations = [c for c in program.clauses if not isinstance(c, ast.Rule)]
    if lines and declarations:
        lines.append("")
    lines += [format_clause(decl) for decl in declarations]
    head = None
    for learned in learned_rules(program, weights, min_weight):
        if learned.head != head:
            head = learned.head
            lines += ["", f"% {head}"]
        lines.append(format_rule(learned.rule))
    return "\n".join(lines).lstrip("\n") + "\n"


def learned_json(
    program: ast.Program, weights: Sequence[float], min_weight: float | None = None
) -> list[dict]:
    """The same rules as data: head, weight, rule text (unweighted) and source line."""
    return [
        {
            "head": learned.head,
            "weight": learned.weight,
            "rule": format_rule(replace(learned.rule, weight=None)),
            "line": learned.rule.span.line,
        }
        for learned in learned_rules(program, weights, min_weight)
    ]


def weighted_program(program: ast.Program, weights: Sequence[float]) -> str:
    """The rule file in its own order with each rule's learned weight, comments kept."""
    rules = iter(weights)
    clauses = tuple(
        replace(clause, weight=round(float(next(rules)), WEIGHT_DIGITS))
        if isinstance(clause, ast.Rule)
        else clause
        for clause in program.clauses
    )
    return format_program(replace(program, clauses=clauses))


class NoRulesError(UserError, ValueError):
    """The run's meta policy is neural: it learned weights, not rules."""


def run_weights(session: Session) -> list[float] | None:
    """The learned weight of each rule of a run's logic meta policy; None for a neural one."""
    from nudge_dsl.runtime.policies import LogicPolicy

    meta = session.trainer.agent.meta
    return meta.program.rule_weights.tolist() if isinstance(meta, LogicPolicy) else None


def run_rules(session: Session, min_weight: float | None = None, as_json: bool = False):
    """A trained run's program as a rule file with its learned weights (or as data)."""
    from nudge_dsl.bindings import anchor_bindings

    weights = run_weights(session)
    if weights is None:
        raise NoRulesError(
            f"{session.directory}: the meta policy is neural, so there are no rules to print"
        )
    meta_program = session.trainer.agent.meta.program.program.program
    program = anchor_bindings(meta_program, session.rule_file.parent)
    if as_json:
        return learned_json(program, weights, min_weight)
    title = f"learned by {session.directory.name} ({session.trainer.steps:,} steps)"
    return learned_program(program, weights, min_weight, title)
