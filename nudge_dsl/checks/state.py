"""What every check reads and writes: the symbol table being built and the diagnostics."""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

from nudge_dsl import ast
from nudge_dsl.diagnostics import Diagnostic
from nudge_dsl.environments import EnvironmentInfo, EnvironmentResolver
from nudge_dsl.source import SourceFile, Span

from .messages import Message

OPTION_PARTS = ("actor", "critic", "terminator")
OPTION_KEYWORDS = ("hidden", "checkpoint", "frozen", "bonus", "step_cost", "extrinsic")
GOAL_KEYWORDS = ("bonus", "step_cost", "extrinsic")  # the intrinsic reward: need `until`


@dataclass(frozen=True)
class PredicateSymbol(ast.Typed):
    """What the checker learned of a predicate: its kind, argument types and where it is."""

    name: str
    kind: str  # "valuation", "action", "option" or "derived"
    arg_types: tuple[str | None, ...]
    span: Span
    declaration: ast.Declaration | None = None


@dataclass(frozen=True)
class Symbols:
    """The symbol table of a checked program, for the compiler and the runtime."""

    types: Mapping[str, tuple[str, ...]]
    predicates: Mapping[str, PredicateSymbol]
    functions: Mapping[str, Callable]
    environment: EnvironmentInfo | None
    environment_decl: ast.EnvDecl | None


@dataclass
class PredicateInfo:
    """A predicate while checking goes on: its argument types fill in as checks learn them."""

    name: str
    kind: str  # "valuation", "action", "option" or "derived"
    arity: int
    span: Span
    types: list[str | None] = field(default_factory=list)
    declaration: ast.Declaration | None = None


class CheckerState:
    """The state the check mixins share; `Checker` (in `__init__`) runs them in order."""

    def __init__(
        self,
        source: SourceFile,
        program: ast.Program,
        environments: EnvironmentResolver,
        unparsed_names: frozenset[str],
        valuations: Mapping[str, Callable] | None = None,
        meta: str = "logic",
    ) -> None:
        self.source = source
        self.meta = meta  # "neural": a neural meta policy reads the file; its heads need no rules
        self.program = program
        self.environments = environments
        self.unparsed_names = unparsed_names
        self.supplied_functions = dict(valuations or {})
        self.functions: dict[str, Callable] = {}
        self.diagnostics: list[Diagnostic] = []
        self.types: dict[str, ast.TypeDecl] = {}
        self.constant_types: dict[str, str] = {}
        self.predicates: dict[str, PredicateInfo] = {}
        self.environment: EnvironmentInfo | None = None
        self.environment_decl: ast.EnvDecl | None = None
        self.options: dict[str, ast.OptionDecl] = {}
        self.cyclic_options: set[str] = set()
        self.unsafe_head_positions: set[tuple[str, int]] = set()
        self.dead_rules: set[int] = set()

    def report(self, span: Span, message: Message, **values: object) -> None:
        text, hint = message.format(values)
        self.diagnostics.append(Diagnostic(self.source, span, message.code, text, hint))

    def symbols(self) -> Symbols:
        types = {name: tuple(c.name for c in decl.constants) for name, decl in self.types.items()}
        predicates = {
            name: PredicateSymbol(name, info.kind, tuple(info.types), info.span, info.declaration)
            for name, info in self.predicates.items()
        }
        return Symbols(
            MappingProxyType(types),
            MappingProxyType(predicates),
            MappingProxyType(dict(self.functions)),
            self.environment,
            self.environment_decl,
        )

    def declarations(self) -> Iterator[ast.ValuationDecl | ast.ActionDecl | ast.OptionDecl]:
        for info in self.predicates.values():
            if info.declaration is not None:
                yield info.declaration

    def option_parent(self, name: str) -> str | None:
        for parent, decl in self.options.items():
            if any(choice.value == name for choice in decl.choices):
                return parent
        return None
