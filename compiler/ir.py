"""Stage 1, the typed IR: a checked program with every variable typed and every
constant replaced by its index within its type.

A variable whose type has one constant is replaced by that constant here, so grounding
never multiplies it out; each anonymous `_` becomes a fresh variable.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

from nudge_dsl import ast
from nudge_dsl.checks import CheckResult, check_source
from nudge_dsl.diagnostics import Diagnostic, render_text
from nudge_dsl.environments import EnvironmentInfo
from nudge_dsl.formatter import format_rule
from nudge_dsl.source import SourceFile, Span


class CompileError(Exception):
    """The program has errors; `diagnostics` says which, where, and how to fix them."""

    def __init__(self, diagnostics: tuple[Diagnostic, ...]) -> None:
        self.diagnostics = diagnostics
        super().__init__(render_text(list(diagnostics), 1))


@dataclass(frozen=True)
class Predicate(ast.Typed):
    name: str
    kind: str  # "valuation", "action", "option" or "derived"
    arg_types: tuple[str, ...]
    span: Span


@dataclass(frozen=True)
class Term:
    """A typed variable (`variable` set) or a constant index within `type_name`."""

    type_name: str
    variable: str | None = None
    constant: int | None = None


@dataclass(frozen=True)
class Literal:
    predicate: str
    args: tuple[Term, ...]
    negated: bool = False

    def variables(self) -> tuple[str, ...]:
        return tuple(t.variable for t in self.args if t.variable is not None)


@dataclass(frozen=True)
class Rule:
    index: int
    head: Literal
    body: tuple[Literal, ...]
    weight: float | None
    span: Span
    text: str

    @property
    def head_variables(self) -> tuple[str, ...]:
        return tuple(dict.fromkeys(self.head.variables()))

    @property
    def body_only_variables(self) -> tuple[str, ...]:
        head = set(self.head.variables())
        found = (v for literal in self.body for v in literal.variables())
        return tuple(v for v in dict.fromkeys(found) if v not in head)

    def variable_type(self, name: str) -> str:
        for literal in (self.head, *self.body):
            for term in literal.args:
                if term.variable == name:
                    return term.type_name
        raise KeyError(name)


@dataclass(frozen=True)
class TypedProgram:
    source: SourceFile
    types: Mapping[str, tuple[str, ...]]
    predicates: Mapping[str, Predicate]
    rules: tuple[Rule, ...]
    functions: Mapping[str, Callable]
    environment: EnvironmentInfo | None
    program: ast.Program
    goals: Mapping[str, Rule] = field(default_factory=dict)  # option → its goal, as a rule

    def domain_size(self, type_name: str) -> int:
        return len(self.types[type_name])

    def of_kind(self, *kinds: str) -> list[Predicate]:
        return [p for p in self.predicates.values() if p.kind in kinds]


def lower_file(path: str, valuations: Mapping[str, Callable] | None = None) -> TypedProgram:
    return lower(check_source(SourceFile.read(path), valuations=valuations))


def lower(result: CheckResult) -> TypedProgram:
    """The typed IR of a checked program; a program with errors raises `CompileError`."""
    if result.errors or result.symbols is None:
        raise CompileError(result.errors)
    symbols = result.symbols
    types = dict(symbols.types)
    constant_index = {c: (t, i) for t, consts in types.items() for i, c in enumerate(consts)}
    predicates = {
        name: Predicate(name, symbol.kind, tuple(t for t in symbol.arg_types if t), symbol.span)
        for name, symbol in symbols.predicates.items()
    }
    valuation_first = sorted(predicates.values(), key=lambda p: p.kind != "valuation")
    rules = tuple(
        _lower_rule(index, rule, predicates, types, constant_index)
        for index, rule in enumerate(result.program.rules)
    )
    goals = {}
    for decl in result.program.of_kind(ast.OptionDecl):
        if decl.goal:
            head = goal_predicate(decl.signature.name)
            predicates[head] = Predicate(head, "goal", (), decl.span)
            as_rule = ast.Rule(ast.Atom(head), decl.goal, None, decl.span)
            goal = _lower_rule(-1, as_rule, predicates, types, constant_index)
            goals[decl.signature.name] = goal
            del predicates[head]  # goals are compiled on their own (`compiler.goals`)
    return TypedProgram(
        result.source,
        MappingProxyType(types),
        MappingProxyType({p.name: p for p in valuation_first}),
        rules,
        symbols.functions,
        symbols.environment,
        result.program,
        MappingProxyType(goals),
    )


def goal_predicate(option: str) -> str:
    """The 0-ary head an option's goal is compiled into; `:` keeps it apart from user names."""
    return f"goal:{option}"


def _lower_rule(
    index: int,
    rule: ast.Rule,
    predicates: dict[str, Predicate],
    types: dict[str, tuple[str, ...]],
    constant_index: dict[str, tuple[str, int]],
) -> Rule:
    fresh = (f"_#{n}" for n in itertools.count())  # `#` keeps them apart from user names

    def lower_literal(atom: ast.Atom, negated: bool) -> Literal:
        arg_types = predicates[atom.predicate].arg_types
        args = []
        for term, type_name in zip(atom.args, arg_types, strict=True):
            if isinstance(term, ast.Constant):
                args.append(Term(type_name, constant=constant_index[term.name][1]))
            elif len(types[type_name]) == 1:
                args.append(Term(type_name, constant=0))
            else:
                name = next(fresh) if term.is_anonymous else term.name
                args.append(Term(type_name, variable=name))
        return Literal(atom.predicate, tuple(args), negated)

    return Rule(
        index,
        lower_literal(rule.head, False),
        tuple(lower_literal(lit.atom, lit.negated) for lit in rule.body),
        rule.weight,
        rule.span,
        format_rule(rule),
    )
