"""Static checks over a parsed program: semantic errors (E1xx) and lints (W2xx).

Each check is a small method that reads the symbol table and appends diagnostics;
a root cause is reported once, where it occurs, with a hint where one exists.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Callable, Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

from . import ast, bindings
from .diagnostics import Diagnostic, sort_diagnostics
from .environments import (
    EnvironmentInfo,
    EnvironmentResolver,
    environment_from_reference,
    find_environment,
    known_environments,
)
from .graphs import strongly_connected_components
from .parser import ParseResult, parse
from .source import SourceFile, Span
from .suggest import did_you_mean, variable_lookalike
from .type_inference import infer_derived_types

OPTION_PARTS = ("actor", "critic", "terminator")
OPTION_KEYWORDS = ("hidden", "checkpoint", "frozen")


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


@dataclass(frozen=True)
class CheckResult:
    source: SourceFile
    program: ast.Program
    diagnostics: tuple[Diagnostic, ...]
    symbols: Symbols | None = None

    @property
    def errors(self) -> tuple[Diagnostic, ...]:
        return tuple(d for d in self.diagnostics if d.is_error)

    @property
    def ok(self) -> bool:
        return not self.errors


def check_source(
    source: SourceFile,
    environments: EnvironmentResolver = find_environment,
    valuations: Mapping[str, Callable] | None = None,
) -> CheckResult:
    """Parse and check a file; syntax and semantic diagnostics together, sorted.

    `valuations` supplies functions for valuation predicates by name, in place of their
    bindings (tests and programmatic use); they are arity-checked all the same.
    """
    parsed = parse(source)
    checker = _Checker(source, parsed.program, environments, parsed.unparsed_names, valuations)
    diagnostics = sort_diagnostics([*parsed.diagnostics, *checker.run()])
    return CheckResult(source, parsed.program, tuple(diagnostics), checker.symbols())


def check_program(
    parsed: ParseResult, source: SourceFile, environments: EnvironmentResolver = find_environment
) -> list[Diagnostic]:
    checker = _Checker(source, parsed.program, environments, parsed.unparsed_names)
    return checker.run()


@dataclass
class _PredicateInfo:
    name: str
    kind: str  # "valuation", "action", "option" or "derived"
    arity: int
    span: Span
    types: list[str | None] = field(default_factory=list)
    declaration: ast.Declaration | None = None


class _Checker:
    def __init__(
        self,
        source: SourceFile,
        program: ast.Program,
        environments: EnvironmentResolver,
        unparsed_names: frozenset[str],
        valuations: Mapping[str, Callable] | None = None,
    ) -> None:
        self.source = source
        self.program = program
        self.environments = environments
        self.unparsed_names = unparsed_names
        self.supplied_functions = dict(valuations or {})
        self.functions: dict[str, Callable] = {}
        self.diagnostics: list[Diagnostic] = []
        self.types: dict[str, ast.TypeDecl] = {}
        self.constant_types: dict[str, str] = {}
        self.predicates: dict[str, _PredicateInfo] = {}
        self.environment: EnvironmentInfo | None = None
        self.environment_decl: ast.EnvDecl | None = None
        self.options: dict[str, ast.OptionDecl] = {}
        self.cyclic_options: set[str] = set()
        self.unsafe_head_positions: set[tuple[str, int]] = set()
        self.dead_rules: set[int] = set()

    def report(self, span: Span, code: str, message: str, hint: str | None = None) -> None:
        self.diagnostics.append(Diagnostic(self.source, span, code, message, hint))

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

    def run(self) -> list[Diagnostic]:
        self.collect_environment()
        self.collect_types()
        self.collect_declarations()
        self.collect_derived_predicates()
        self.check_signature_types()
        self.check_actions()
        self.check_options()
        self.check_valuations()
        self.infer_derived_types()
        for rule in self.program.rules:
            self.check_rule(rule)
        self.check_inferred_types()
        self.check_stratification()
        self.check_duplicate_rules()
        self.check_unused()
        return self.diagnostics

    # --- declarations -----------------------------------------------------------------

    def collect_environment(self) -> None:
        for decl in self.program.of_kind(ast.EnvDecl):
            if self.environment_decl is not None:
                self.report(
                    decl.span,
                    "E106",
                    "a second `env` declaration",
                    f"it is declared on line {self.environment_decl.span.line}",
                )
                continue
            self.environment_decl = decl
            if decl.is_reference:
                lookup = environment_from_reference(decl.name, self.source.directory)
                if lookup.info is None:
                    self.report(
                        decl.name_span, "E111", f"environment `{decl.name}`: {lookup.problem}"
                    )
                    continue
            else:
                lookup = self.environments(decl.name)
            if lookup.info is None:
                problem = f" ({lookup.problem})" if lookup.problem else ""
                known = known_environments()
                hint = did_you_mean(decl.name, known) or (
                    f"known environments: {', '.join(known)}" if known else None
                )
                self.report(
                    decl.name_span, "E111", f"unknown environment `{decl.name}`{problem}", hint
                )
                continue
            self.environment = lookup.info
            self.check_env_keywords(decl, lookup.info)

    def check_env_keywords(self, decl: ast.EnvDecl, info: EnvironmentInfo) -> None:
        seen: set[str] = set()
        for keyword in decl.keywords:
            spec = info.keyword(keyword.name)
            if keyword.name in seen:
                self.report(keyword.span, "E116", f"keyword `{keyword.name}` given twice")
            seen.add(keyword.name)
            if spec is None:
                self.report(
                    keyword.span,
                    "E116",
                    f"`{info.name}` has no keyword `{keyword.name}`",
                    did_you_mean(keyword.name, [k.name for k in info.keywords])
                    or _known_list("keywords", [k.name for k in info.keywords]),
                )
            elif not _value_has_kind(keyword.value, spec.kind):
                self.report(
                    keyword.value_span,
                    "E116",
                    f"`{keyword.name}` expects {_kind_name(spec.kind)}, "
                    f"got {_describe_value(keyword.value)}",
                    spec.description or None,
                )

    def collect_types(self) -> None:
        for decl in self.program.of_kind(ast.TypeDecl):
            if decl.name in self.types:
                first = self.types[decl.name]
                self.report(
                    decl.name_span,
                    "E106",
                    f"type `{decl.name}` is declared twice",
                    f"first declared on line {first.span.line}; merge the two lists",
                )
                continue
            self.types[decl.name] = decl
            if not decl.constants:
                self.report(
                    decl.name_span,
                    "E119",
                    f"type `{decl.name}` has no constants",
                    "list its objects: `:- type enemy = [e1, e2].`",
                )
            for constant in decl.constants:
                owner = self.constant_types.get(constant.name)
                if owner is not None:
                    self.report(
                        constant.span,
                        "E106",
                        f"constant `{constant.name}` already belongs to type `{owner}`",
                        "a constant belongs to exactly one type",
                    )
                    continue
                self.constant_types[constant.name] = decl.name
                if _looks_like_variable(constant):
                    self.report_lookalike(constant)

    def collect_declarations(self) -> None:
        for decl in self.program.clauses:
            if isinstance(decl, ast.ValuationDecl | ast.ActionDecl | ast.OptionDecl):
                kind = {
                    ast.ValuationDecl: "valuation",
                    ast.ActionDecl: "action",
                    ast.OptionDecl: "option",
                }[type(decl)]
                self.declare(decl.signature, kind, decl)
                if isinstance(decl, ast.OptionDecl) and decl.signature.name not in self.options:
                    self.options[decl.signature.name] = decl

    def declare(self, signature: ast.Signature, kind: str, decl: ast.Declaration) -> None:
        existing = self.predicates.get(signature.name)
        if existing is not None:
            self.report(
                signature.name_span,
                "E106",
                f"`{signature.name}` is already declared as {_article(existing.kind)} "
                f"on line {existing.span.line}",
                "each predicate is declared once",
            )
            return
        types = [arg.value if arg.value in self.types else None for arg in signature.arg_types]
        self.predicates[signature.name] = _PredicateInfo(
            signature.name, kind, signature.arity, signature.name_span, types, decl
        )

    def collect_derived_predicates(self) -> None:
        for rule in self.program.rules:
            head = rule.head
            if head.predicate not in self.predicates:
                self.predicates[head.predicate] = _PredicateInfo(
                    head.predicate, "derived", head.arity, head.name_span, [None] * head.arity
                )

    def check_signature_types(self) -> None:
        for decl in self.declarations():
            for arg in decl.signature.arg_types:
                if arg.value not in self.types:
                    self.report(
                        arg.span,
                        "E112",
                        f"unknown type `{arg.value}`",
                        did_you_mean(arg.value, self.types)
                        or f"declare it: `:- type {arg.value} = [...]`.",
                    )

    def declarations(self) -> Iterator[ast.ValuationDecl | ast.ActionDecl | ast.OptionDecl]:
        for info in self.predicates.values():
            if info.declaration is not None:
                yield info.declaration

    def check_actions(self) -> None:
        for decl in self.program.of_kind(ast.ActionDecl):
            self.check_action_name(decl.action)

    def check_action_name(self, action: ast.Name) -> bool:
        """Report an action the environment lacks; True when the name is a known action."""
        if self.environment is None:
            if self.environment_decl is None:
                self.report(
                    action.span,
                    "E111",
                    f"action `{action.value}` needs an environment, and none is declared",
                    "declare one first: `:- env meetingroom.`",
                )
            return False
        if action.value in self.environment.actions:
            return True
        self.report(
            action.span,
            "E110",
            f"`{self.environment.name}` has no action `{action.value}`",
            did_you_mean(action.value, self.environment.actions)
            or _known_list("actions", self.environment.actions),
        )
        return False

    def check_options(self) -> None:
        for decl in self.options.values():
            seen: set[str] = set()
            for choice in decl.choices:
                if choice.value in seen:
                    self.report(choice.span, "E113", f"`{choice.value}` is listed twice")
                seen.add(choice.value)
                if choice.value in self.options:
                    continue
                if self.environment is not None and choice.value in self.environment.actions:
                    continue
                head = self.predicates.get(choice.value)
                if head is not None and head.kind == "action":
                    self.report(
                        choice.span,
                        "E113",
                        f"`{choice.value}` is an action head; options choose over env actions "
                        "or other options",
                        f"name the env action `{head.declaration.action.value}`",
                    )
                    continue
                if self.environment is None:
                    if self.environment_decl is None:
                        self.report(
                            choice.span,
                            "E111",
                            f"`{choice.value}` is not an option, and without an environment "
                            "it cannot be an action",
                            "declare one first: `:- env meetingroom.`",
                        )
                    continue
                candidates = [*self.options, *self.environment.actions]
                self.report(
                    choice.span,
                    "E113",
                    f"`{choice.value}` is neither an option nor an action of "
                    f"`{self.environment.name}`",
                    did_you_mean(choice.value, candidates)
                    or _known_list("actions", self.environment.actions),
                )
            self.check_option_keywords(decl)
        self.check_option_cycles()

    def check_option_keywords(self, decl: ast.OptionDecl) -> None:
        seen: set[str] = set()
        for keyword in decl.keywords:
            if keyword.name in seen:
                self.report(keyword.span, "E116", f"keyword `{keyword.name}` given twice")
            seen.add(keyword.name)
            problem = _option_keyword_problem(keyword)
            if keyword.name not in OPTION_KEYWORDS:
                self.report(
                    keyword.span,
                    "E116",
                    f"options have no keyword `{keyword.name}`",
                    did_you_mean(keyword.name, OPTION_KEYWORDS)
                    or _known_list("keywords", OPTION_KEYWORDS),
                )
            elif problem is not None:
                message, hint = problem
                self.report(keyword.value_span, "E116", message, hint)

    def check_option_cycles(self) -> None:
        children = {
            name: [c.value for c in decl.choices if c.value in self.options]
            for name, decl in self.options.items()
        }
        for name, decl in self.options.items():
            path = _find_path(children, name, name)
            if path is not None:
                self.cyclic_options.update(path)
            if path is not None and path[0] == min(path):
                choice = next(c for c in decl.choices if c.value == path[1 % len(path)])
                chain = " → ".join([*path, name])
                self.report(
                    choice.span,
                    "E117",
                    f"options choose over each other in a cycle: {chain}",
                    "an option may choose only over lower-level options and actions",
                )

    def check_valuations(self) -> None:
        module = self.environment.valuation_module if self.environment else None
        for decl in self.program.of_kind(ast.ValuationDecl):
            info = self.predicates.get(decl.signature.name)
            if info is None or info.declaration is not decl:
                continue
            span = decl.binding_span if decl.binding is not None else decl.signature.name_span
            name = decl.signature.name
            if name in self.supplied_functions:
                function = self.supplied_functions[name]
                binding = bindings.Binding("<supplied>", getattr(function, "__name__", name), False)
            else:
                binding = bindings.parse_binding(decl.binding, name, module)
                if binding is None:
                    self.report_missing_valuation_module(decl, span)
                    continue
                resolution = bindings.resolve(binding, self.source.directory)
                if resolution.function is None:
                    self.report(
                        span,
                        "E108",
                        f"valuation `{decl.signature.indicator}`: {resolution.problem}",
                        resolution.hint,
                    )
                    continue
                function = resolution.function
            problem = bindings.arity_problem(function, decl.signature.arity)
            if problem is None:
                self.functions[name] = function
            else:
                self.report(
                    span,
                    "E109",
                    f"`{binding.describe()}` {problem}, but `{decl.signature.indicator}` passes "
                    f"{decl.signature.arity + 1}: the observation batch and "
                    f"{_count(decl.signature.arity, 'argument')}",
                    f"a valuation function takes the observation batch, then one argument per "
                    f"predicate argument: `def {binding.function}(obs"
                    + "".join(f", {t.value}" for t in decl.signature.arg_types)
                    + ")`",
                )

    def report_missing_valuation_module(self, decl: ast.ValuationDecl, span: Span) -> None:
        if self.environment is not None:
            message = (
                f"`{self.environment.name}` has no valuation library to find "
                f"`{decl.signature.name}` in"
            )
        elif self.environment_decl is not None:
            return  # the unknown environment is already reported
        else:
            message = f"valuation `{decl.signature.name}` names no function and no environment"
        self.report(
            span,
            "E108",
            message,
            'bind it: `= "package.module:function"` or `= "file.py"` next to the rule file',
        )

    # --- rules ------------------------------------------------------------------------

    def infer_derived_types(self) -> None:
        """Give each derived predicate's arguments the types its rules' bodies imply."""
        derived = frozenset(n for n, info in self.predicates.items() if info.kind == "derived")
        known = {name: tuple(info.types) for name, info in self.predicates.items()}
        inferred = infer_derived_types(self.program.rules, known, derived, self.constant_types)
        for name, types in inferred.items():
            self.predicates[name].types = list(types)

    def check_inferred_types(self) -> None:
        for info in self.predicates.values():
            if info.kind != "derived" or info.name in self.unparsed_names:
                continue
            for position, type_name in enumerate(info.types, start=1):
                if type_name is None and (info.name, position) not in self.unsafe_head_positions:
                    self.report(
                        info.span,
                        "E120",
                        f"the type of argument {position} of `{info.name}` cannot be inferred",
                        "bind the argument in a rule body through a declared predicate, "
                        "or write a constant",
                    )

    def variable_types(self, rule: ast.Rule) -> dict[str, str]:
        """The first type each variable meets in the rule's body."""
        found: dict[str, str] = {}
        for literal in rule.body:
            for variable, type_name in self.typed_variables(literal.atom):
                found.setdefault(variable.name, type_name)
        return found

    def typed_variables(self, atom: ast.Atom) -> Iterator[tuple[ast.Variable, str]]:
        info = self.predicates.get(atom.predicate)
        if info is None or info.arity != atom.arity:
            return
        for arg, type_name in zip(atom.args, info.types, strict=True):
            if isinstance(arg, ast.Variable) and not arg.is_anonymous and type_name is not None:
                yield arg, type_name

    def term_type(self, term: ast.Term, variable_types: dict[str, str]) -> str | None:
        if isinstance(term, ast.Constant):
            return self.constant_types.get(term.name)
        return variable_types.get(term.name)

    def check_rule(self, rule: ast.Rule) -> None:
        if rule.weight is not None and not 0.0 <= rule.weight <= 1.0:
            self.report(
                rule.weight_span,
                "E114",
                f"rule weight {rule.weight:g} is outside [0, 1]",
                "weights are probabilities; the learned-rule printer writes them the same way",
            )
        self.check_head(rule)
        atoms_known = all(self.check_atom(literal.atom) for literal in rule.body)
        head_known = self.check_arity(rule.head)
        if atoms_known and head_known:
            self.check_types(rule)
        unsafe = self.check_safety(rule)
        self.check_singletons(rule, unsafe)

    def check_head(self, rule: ast.Rule) -> None:
        info = self.predicates[rule.head.predicate]
        if info.kind == "valuation":
            self.report(
                rule.head.name_span,
                "E115",
                f"`{rule.head.predicate}` is a valuation predicate; rules cannot derive it",
                "rename the head, or remove the `valuation` declaration to make it derived",
            )
        parent = self.option_parent(rule.head.predicate)
        if info.kind == "option" and parent is not None and parent not in self.cyclic_options:
            self.report(
                rule.head.name_span,
                "E118",
                f"option `{rule.head.predicate}` is chosen by the neural option `{parent}`, "
                "so this rule has no effect",
                f"remove the rule, or remove `{rule.head.predicate}` from `{parent}`'s choices",
            )

    def option_parent(self, name: str) -> str | None:
        for parent, decl in self.options.items():
            if any(choice.value == name for choice in decl.choices):
                return parent
        return None

    def check_atom(self, atom: ast.Atom) -> bool:
        """Report an undefined predicate or a wrong arity; True when the atom is usable."""
        if atom.predicate not in self.predicates:
            if atom.predicate not in self.unparsed_names:
                self.report(
                    atom.name_span,
                    "E101",
                    f"undefined predicate `{atom.indicator}`",
                    did_you_mean(atom.predicate, self.predicates)
                    or f"declare it (`:- valuation {atom.predicate}(...)`.) or give it a rule",
                )
            return False
        return self.check_arity(atom)

    def check_arity(self, atom: ast.Atom) -> bool:
        info = self.predicates[atom.predicate]
        if info.arity == atom.arity:
            return True
        where = "declared" if info.declaration is not None else "first used"
        self.report(
            atom.span,
            "E102",
            f"`{atom.predicate}` takes {_count(info.arity, 'argument')}, "
            f"but {_count(atom.arity, 'is', 'are')} given",
            f"`{info.name}/{info.arity}` is {where} on line {info.span.line}",
        )
        return False

    def check_types(self, rule: ast.Rule) -> None:
        """A variable or constant whose types disagree makes every grounding of the rule dead."""
        first_seen: dict[str, tuple[str, ast.Atom, int]] = {}
        conflicting: set[str] = set()
        for atom in [*(literal.atom for literal in rule.body), rule.head]:
            info = self.predicates[atom.predicate]
            typed_args = zip(atom.args, info.types, strict=True)
            for position, (arg, expected) in enumerate(typed_args, start=1):
                if isinstance(arg, ast.Constant):
                    if not self.check_constant(arg, expected, atom, position):
                        self.dead_rules.add(id(rule))
                    continue
                if arg.is_anonymous or expected is None:
                    continue
                if arg.name not in first_seen:
                    first_seen[arg.name] = (expected, atom, position)
                    continue
                seen_type, seen_atom, seen_position = first_seen[arg.name]
                if seen_type != expected and arg.name not in conflicting:
                    conflicting.add(arg.name)
                    self.dead_rules.add(id(rule))
                    self.report(
                        arg.span,
                        "E103",
                        f"`{arg.name}` is {_a(expected)} as argument {position} of "
                        f"`{atom.predicate}` but {_a(seen_type)} as argument {seen_position} of "
                        f"`{seen_atom.predicate}`, so the rule can never fire",
                        "no constant has both types; use separate variables or fix a declaration",
                    )

    def check_constant(
        self, constant: ast.Constant, expected: str | None, atom: ast.Atom, position: int
    ) -> bool:
        actual = self.constant_types.get(constant.name)
        if actual is None:
            lookalike = variable_lookalike(constant.name)
            hint = (
                f"variables start with an uppercase letter: did you mean `{lookalike}`?"
                if lookalike
                else did_you_mean(constant.name, self.constant_types)
                or "declare it in a type: `:- type t = [...]`."
            )
            self.report(constant.span, "E105", f"unknown constant `{constant.name}`", hint)
            return False
        if expected is not None and actual != expected:
            self.report(
                constant.span,
                "E103",
                f"`{constant.name}` is {_a(actual)}, but argument {position} of "
                f"`{atom.predicate}` is {_a(expected)}, so the rule can never fire",
                _known_list(
                    f"`{expected}` constants", [c.name for c in self.types[expected].constants]
                ),
            )
            return False
        return True

    def check_safety(self, rule: ast.Rule) -> set[str]:
        """Report variables no positive body atom binds; return their names."""
        bound = {
            arg.name
            for literal in rule.body
            if not literal.negated
            for arg in literal.atom.variables()
        }
        unsafe: list[tuple[ast.Variable, str]] = [
            (arg, "the head") for arg in rule.head.variables() if arg.name not in bound
        ]
        self.unsafe_head_positions |= {
            (rule.head.predicate, position)
            for position, arg in enumerate(rule.head.args, start=1)
            if isinstance(arg, ast.Variable) and arg.name not in bound
        }
        unsafe += [
            (arg, f"`not {literal.atom.predicate}`")
            for literal in rule.body
            if literal.negated
            for arg in literal.atom.variables()
            if arg.name not in bound or arg.is_anonymous
        ]
        reported: set[str] = set()
        for variable, where in unsafe:
            if variable.name in reported and not variable.is_anonymous:
                continue
            reported.add(variable.name)
            if variable.is_anonymous:
                hint = (
                    '`not p(X, _)` would read as "some Y with not p(X, Y)"; for "no Y", '
                    "derive `has_p(X) :- p(X, _).` and write `not has_p(X)`"
                )
            else:
                hint = (
                    "every variable of the head and of a negated atom must also occur in a "
                    "positive body atom"
                )
            self.report(
                variable.span,
                "E104",
                f"variable `{variable.name}` in {where} is not bound by a positive body atom",
                hint,
            )
        return reported

    def check_singletons(self, rule: ast.Rule, unsafe: set[str]) -> None:
        occurrences: dict[str, list[ast.Variable]] = defaultdict(list)
        for atom in [rule.head, *(literal.atom for literal in rule.body)]:
            for variable in atom.variables():
                occurrences[variable.name].append(variable)
        for name, found in occurrences.items():
            if len(found) == 1 and not name.startswith("_") and name not in unsafe:
                self.report(
                    found[0].span,
                    "W201",
                    f"variable `{name}` occurs only once in the rule",
                    f"write `_` (or `_{name}`) if any value will do",
                )

    def check_stratification(self) -> None:
        """Negation is sound only when no predicate depends negatively on itself."""
        edges: dict[str, set[str]] = defaultdict(set)
        for rule in self.program.rules:
            for literal in rule.body:
                edges[rule.head.predicate].add(literal.atom.predicate)
        component = strongly_connected_components(edges)
        reported: set[int] = set()
        for rule in self.program.rules:
            for literal in rule.body:
                head, body = rule.head.predicate, literal.atom.predicate
                cycle = component.get(head)
                if literal.negated and cycle == component.get(body) and cycle not in reported:
                    reported.add(cycle)
                    self.report(
                        literal.span,
                        "E107",
                        f"`{head}` depends on `not {body}`, which depends on `{head}`",
                        "negation must not take part in a recursive cycle",
                    )

    def check_duplicate_rules(self) -> None:
        seen: dict[tuple, ast.Rule] = {}
        for rule in self.program.rules:
            key = _canonical_rule(rule)
            if key in seen:
                self.report(
                    rule.span,
                    "W202",
                    f"this rule repeats the rule on line {seen[key].span.line}",
                    "remove one of the two",
                )
            else:
                seen[key] = rule

    def check_unused(self) -> None:
        used_in_bodies = {
            literal.atom.predicate for rule in self.program.rules for literal in rule.body
        }
        heads = {rule.head.predicate for rule in self.program.rules}
        used_types = {arg.value for decl in self.declarations() for arg in decl.signature.arg_types}
        for name, decl in self.types.items():
            if name not in used_types and name not in self.unparsed_names:
                self.report(
                    decl.name_span,
                    "W203",
                    f"type `{name}` is never used",
                    "remove it, or use it in a declaration",
                )
        for info in self.predicates.values():
            if info.name in self.unparsed_names:
                continue
            if info.kind == "valuation" and info.name not in used_in_bodies:
                self.report(
                    info.span,
                    "W203",
                    f"valuation `{info.name}` is never used in a rule",
                    "remove the declaration, or use it in a rule body",
                )
            if info.kind in ("action", "option") and info.name not in heads:
                if info.kind == "option" and self.option_parent(info.name) is not None:
                    continue
                self.report(
                    info.span,
                    "W204",
                    f"no rule derives the {info.kind} head `{info.name}`, so it is never chosen",
                    f"add a rule `{info.name}(...) :- ...`, or remove the declaration",
                )

    def report_lookalike(self, constant: ast.Constant) -> None:
        lookalike = variable_lookalike(constant.name)
        self.report(
            constant.span,
            "W205",
            f"constant `{constant.name}` looks like a variable",
            f"variables start with an uppercase letter (`{lookalike}`); rename the constant "
            "if a constant is meant",
        )


# --- helpers --------------------------------------------------------------------------


def _looks_like_variable(constant: ast.Constant) -> bool:
    return variable_lookalike(constant.name) is not None


def _count(number: int, singular: str, plural: str | None = None) -> str:
    if plural is not None:
        return f"{number} {singular if number == 1 else plural}"
    return f"{number} {singular}{'' if number == 1 else 's'}"


def _a(type_name: str) -> str:
    """The type name in backticks after its article: an `agent`, a `player`."""
    return f"an `{type_name}`" if type_name[0] in "aeiou" else f"a `{type_name}`"


def _article(kind: str) -> str:
    return f"an {kind}" if kind[0] in "aeiou" else f"a {kind}"


def _known_list(what: str, names: Iterable[str]) -> str | None:
    names = list(names)
    return f"the {what} are {', '.join(f'`{n}`' for n in names)}" if names else None


def _value_has_kind(value: ast.Value, kind: type | tuple[type, ...]) -> bool:
    kinds = kind if isinstance(kind, tuple) else (kind,)
    if isinstance(value, bool):
        return bool in kinds
    if isinstance(value, int):
        return int in kinds or float in kinds
    if isinstance(value, ast.Name):
        return str in kinds
    return isinstance(value, kinds)


def _kind_name(kind: type | tuple[type, ...]) -> str:
    names = {
        int: "an integer",
        float: "a number",
        bool: "`true` or `false`",
        str: "a string",
        tuple: "a list",
    }
    kinds = kind if isinstance(kind, tuple) else (kind,)
    return " or ".join(names.get(k, k.__name__) for k in kinds)


def _describe_value(value: ast.Value) -> str:
    if isinstance(value, bool):
        return f"`{str(value).lower()}`"
    if isinstance(value, ast.Name):
        return f"the name `{value.value}`"
    if isinstance(value, tuple):
        return "a list"
    if isinstance(value, str):
        return "a string"
    return f"`{value}`"


def _option_keyword_problem(keyword: ast.Keyword) -> tuple[str, str | None] | None:
    value = keyword.value
    if keyword.name == "hidden":
        if not (
            isinstance(value, tuple)
            and value
            and all(isinstance(v, int) and not isinstance(v, bool) and v > 0 for v in value)
        ):
            return "`hidden` expects a list of positive layer widths", "e.g. `hidden = [16, 16]`"
    elif keyword.name == "checkpoint":
        if not isinstance(value, str) or isinstance(value, ast.Name):
            return "`checkpoint` expects a string path", 'e.g. `checkpoint = "to_target.pt"`'
    elif keyword.name == "frozen":
        parts = value if isinstance(value, tuple) else None
        if isinstance(value, bool):
            return None
        if parts is None or not all(
            isinstance(p, ast.Name) and p.value in OPTION_PARTS for p in parts
        ):
            return (
                "`frozen` expects `true`, `false` or a list of parts",
                f"the parts are {', '.join(OPTION_PARTS)}: e.g. `frozen = [actor, terminator]`",
            )
    return None


def _find_path(children: dict[str, list[str]], start: str, goal: str) -> list[str] | None:
    """A path of option names from `start` back to `goal`, if the options form a cycle."""
    stack = [(start, [start])]
    visited: set[str] = set()
    while stack:
        node, path = stack.pop()
        for child in children.get(node, []):
            if child == goal:
                return path
            if child not in visited:
                visited.add(child)
                stack.append((child, [*path, child]))
    return None


def _canonical_rule(rule: ast.Rule) -> tuple:
    """A key equal for rules that differ only in variable names and body order."""
    literals = sorted(
        rule.body, key=lambda lit: (lit.atom.predicate, lit.negated, _term_shape(lit.atom))
    )
    names: dict[str, str] = {}

    def rename(term: ast.Term) -> tuple[str, str]:
        if isinstance(term, ast.Constant):
            return ("c", term.name)
        if term.is_anonymous:
            return ("v", "_")
        return ("v", names.setdefault(term.name, f"V{len(names)}"))

    head = (rule.head.predicate, tuple(rename(a) for a in rule.head.args))
    body = tuple(
        (lit.negated, lit.atom.predicate, tuple(rename(a) for a in lit.atom.args))
        for lit in literals
    )
    return head, tuple(sorted(body))


def _term_shape(atom: ast.Atom) -> tuple:
    return tuple(("c", a.name) if isinstance(a, ast.Constant) else ("v",) for a in atom.args)


def check_files(paths: Iterable[str], *, warnings: bool) -> list[Diagnostic]:
    """Check each file; with `warnings=False` only errors are kept (`nudge check`)."""
    found: list[Diagnostic] = []
    for path in paths:
        result = check_source(SourceFile.read(path))
        found += [d for d in result.diagnostics if warnings or d.is_error]
    return found
