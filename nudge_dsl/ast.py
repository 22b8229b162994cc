"""The syntax tree: frozen dataclasses, each carrying the span it was parsed from.

Spans never take part in equality, so two trees that differ only in layout are equal;
the formatter's round-trip law `parse(fmt(x)) == parse(x)` relies on that.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from .source import Span

NO_SPAN = Span(0, 0, 1, 1, 1, 1)


def _span() -> Span:
    return field(default=NO_SPAN, compare=False, repr=False)


@dataclass(frozen=True)
class Variable:
    name: str
    span: Span = _span()

    @property
    def is_anonymous(self) -> bool:
        return self.name == "_"


@dataclass(frozen=True)
class Constant:
    name: str
    span: Span = _span()

    @property
    def starts_with_digit(self) -> bool:
        return self.name[0].isdigit()


Term = Variable | Constant


@dataclass(frozen=True)
class Atom:
    predicate: str
    args: tuple[Term, ...] = ()
    span: Span = _span()
    name_span: Span = _span()

    @property
    def arity(self) -> int:
        return len(self.args)

    @property
    def indicator(self) -> str:
        """`name/arity`, the way Prolog users name a predicate."""
        return f"{self.predicate}/{self.arity}"

    def variables(self) -> tuple[Variable, ...]:
        return tuple(arg for arg in self.args if isinstance(arg, Variable))


@dataclass(frozen=True)
class Literal:
    atom: Atom
    negated: bool = False
    span: Span = _span()


@dataclass(frozen=True)
class Rule:
    """`[weight ::] head [:- body].`; a rule with an empty body is a fact."""

    head: Atom
    body: tuple[Literal, ...] = ()
    weight: float | None = None
    span: Span = _span()
    weight_span: Span = _span()

    @property
    def is_fact(self) -> bool:
        return not self.body


@dataclass(frozen=True)
class Name:
    """A bare identifier that refers to something by name (an action, an option, a value)."""

    value: str
    span: Span = _span()


class Typed:
    """`arity` and Prolog's `name/arity` for anything with a `name` and `arg_types`."""

    name: str
    arg_types: tuple

    @property
    def arity(self) -> int:
        return len(self.arg_types)

    @property
    def indicator(self) -> str:
        return f"{self.name}/{self.arity}"


@dataclass(frozen=True)
class Signature(Typed):
    """`name(type, ...)`: a predicate and the types of its arguments."""

    name: str
    arg_types: tuple[Name, ...] = ()
    span: Span = _span()
    name_span: Span = _span()


Value = int | float | str | bool | Name | tuple["Value", ...]


@dataclass(frozen=True)
class Keyword:
    """`name = value` in an `env` or `option` declaration."""

    name: str
    value: Value
    span: Span = _span()
    value_span: Span = _span()


@dataclass(frozen=True)
class EnvDecl:
    """`:- env meetingroom with n_floors = 4.`, `:- env "corridor.py:Corridor".` or
    `:- env gym("CartPole-v1").`"""

    name: str
    keywords: tuple[Keyword, ...] = ()
    span: Span = _span()
    name_span: Span = _span()
    is_reference: bool = False  # a quoted "module:Class" or "file.py:Class"
    is_gym_id: bool = False  # `gym("ID")`: any id gymnasium has registered


@dataclass(frozen=True)
class TypeDecl:
    """`:- type enemy = [e1, e2].`"""

    name: str
    constants: tuple[Constant, ...] = ()
    span: Span = _span()
    name_span: Span = _span()


@dataclass(frozen=True)
class ValuationDecl:
    """`:- valuation close(player, enemy) = "module:function".`"""

    signature: Signature
    binding: str | None = None
    span: Span = _span()
    binding_span: Span = _span()


@dataclass(frozen=True)
class ActionDecl:
    """`:- action go_north(agent) = north.`"""

    signature: Signature
    action: Name
    span: Span = _span()


@dataclass(frozen=True)
class OptionDecl:
    """`:- option to_door(agent) over [north, south] until at_door(agent) within 30
    with hidden = [16, 16].`: the goal (a conjunction) and time-out (steps) are optional."""

    signature: Signature
    choices: tuple[Name, ...]
    keywords: tuple[Keyword, ...] = ()
    span: Span = _span()
    goal: tuple[Literal, ...] = ()
    timeout: int | None = None
    timeout_span: Span = _span()


Declaration = EnvDecl | TypeDecl | ValuationDecl | ActionDecl | OptionDecl
Clause = Declaration | Rule


@dataclass(frozen=True)
class Comment:
    """A `%` line comment or a `/* */` block comment, verbatim."""

    text: str
    span: Span = _span()


@dataclass(frozen=True)
class Program:
    clauses: tuple[Clause, ...] = ()
    comments: tuple[Comment, ...] = ()

    def of_kind(self, kind: type) -> list:
        return [clause for clause in self.clauses if isinstance(clause, kind)]

    @property
    def rules(self) -> list[Rule]:
        return self.of_kind(Rule)
