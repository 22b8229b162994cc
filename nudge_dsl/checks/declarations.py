"""Checks of the declarations: the environment, types, valuations, actions and options."""

from __future__ import annotations

import math

from nudge_dsl import ast, bindings
from nudge_dsl.environments import (
    COMMON_KEYWORDS,
    EnvironmentInfo,
    environment_from_reference,
    known_environments,
)
from nudge_dsl.source import Span
from nudge_dsl.suggest import did_you_mean, variable_lookalike

from . import messages as M
from .state import GOAL_KEYWORDS, OPTION_KEYWORDS, OPTION_PARTS, CheckerState, PredicateInfo
from .wording import counted, known_list, with_article


class DeclarationChecks(CheckerState):
    """Collects what the declarations say into the symbol table, and checks each of them."""

    def collect_environment(self) -> None:
        for decl in self.program.of_kind(ast.EnvDecl):
            if self.environment_decl is not None:
                self.report(decl.span, M.SECOND_ENV, line=self.environment_decl.span.line)
                continue
            self.environment_decl = decl
            if decl.is_gym_id and self.report_bad_action_names(decl):
                continue
            if decl.is_reference or decl.is_gym_id:
                lookup = self.lookup_environment(decl)
                if lookup.info is None:
                    self.report(
                        decl.name_span, M.ENV_NOT_MADE, name=decl.name, problem=lookup.problem
                    )
                    continue
            else:
                lookup = self.environments(decl.name)
            if lookup.info is None:
                problem = f" ({lookup.problem})" if lookup.problem else ""
                known = known_environments()
                hint = did_you_mean(decl.name, known) or (
                    f"known environments: {', '.join(known)}" if known else ""
                )
                self.report(
                    decl.name_span, M.UNKNOWN_ENV, name=decl.name, problem=problem, suggestion=hint
                )
                continue
            self.environment = lookup.info
            self.check_env_keywords(decl, lookup.info)

    def report_bad_action_names(self, decl: ast.EnvDecl) -> bool:
        from nudge_dsl.gym_adapter import ACTIONS, actions_problem

        for keyword in decl.keywords:
            problem = (
                actions_problem(plain_value(keyword.value)) if keyword.name == ACTIONS else None
            )
            if problem is not None:
                self.report(keyword.value_span, M.ACTIONS_KEYWORD, problem=problem)
                return True
        return False

    def lookup_environment(self, decl: ast.EnvDecl):
        if decl.is_reference:
            return environment_from_reference(decl.name, self.source.directory)
        from nudge_dsl.gym_adapter import environment_from_gym_id  # imports gymnasium

        keywords = {
            k.name: plain_value(k.value) for k in decl.keywords if k.name not in COMMON_KEYWORDS
        }
        return environment_from_gym_id(decl.name, keywords, self.source.directory)

    def check_env_keywords(self, decl: ast.EnvDecl, info: EnvironmentInfo) -> None:
        seen: set[str] = set()
        for keyword in decl.keywords:
            common, allowed = COMMON_KEYWORDS.get(keyword.name, (None, ()))
            spec = common or info.keyword(keyword.name)
            if common is not None and plain_value(keyword.value) not in allowed:
                self.report(
                    keyword.value_span,
                    M.KEYWORD_CHOICE,
                    keyword=keyword.name,
                    allowed=", ".join(map(repr, allowed)),
                    description=common.description,
                )
                continue
            if keyword.name in seen:
                self.report(keyword.span, M.KEYWORD_TWICE, keyword=keyword.name)
            seen.add(keyword.name)
            if spec is None:
                known = [k.name for k in info.keywords]
                self.report(
                    keyword.span,
                    M.UNKNOWN_ENV_KEYWORD,
                    env=info.name,
                    keyword=keyword.name,
                    suggestion=did_you_mean(keyword.name, known) or known_list("keywords", known),
                )
            elif not _value_has_kind(keyword.value, spec.kind):
                self.report(
                    keyword.value_span,
                    M.KEYWORD_KIND,
                    keyword=keyword.name,
                    kind=_kind_name(spec.kind),
                    value=_describe_value(keyword.value),
                    description=spec.description,
                )

    def collect_types(self) -> None:
        for decl in self.program.of_kind(ast.TypeDecl):
            if decl.name in self.types:
                first = self.types[decl.name]
                self.report(decl.name_span, M.TYPE_TWICE, name=decl.name, line=first.span.line)
                continue
            self.types[decl.name] = decl
            if not decl.constants:
                self.report(decl.name_span, M.EMPTY_TYPE, name=decl.name)
            for constant in decl.constants:
                owner = self.constant_types.get(constant.name)
                if owner is not None:
                    self.report(constant.span, M.CONSTANT_TWICE, name=constant.name, owner=owner)
                    continue
                self.constant_types[constant.name] = decl.name
                if _looks_like_variable(constant):
                    self.report_lookalike(constant)

    def report_lookalike(self, constant: ast.Constant) -> None:
        lookalike = variable_lookalike(constant.name)
        self.report(
            constant.span, M.CONSTANT_LIKE_VARIABLE, name=constant.name, lookalike=lookalike
        )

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
                M.PREDICATE_TWICE,
                name=signature.name,
                kind=with_article(existing.kind),
                line=existing.span.line,
            )
            return
        types = [arg.value if arg.value in self.types else None for arg in signature.arg_types]
        self.predicates[signature.name] = PredicateInfo(
            signature.name, kind, signature.arity, signature.name_span, types, decl
        )

    def collect_derived_predicates(self) -> None:
        for rule in self.program.rules:
            head = rule.head
            if head.predicate not in self.predicates:
                self.predicates[head.predicate] = PredicateInfo(
                    head.predicate, "derived", head.arity, head.name_span, [None] * head.arity
                )

    def check_signature_types(self) -> None:
        for decl in self.declarations():
            for arg in decl.signature.arg_types:
                if arg.value not in self.types:
                    self.report(
                        arg.span,
                        M.UNKNOWN_TYPE,
                        name=arg.value,
                        suggestion=did_you_mean(arg.value, self.types)
                        or f"declare it: `:- type {arg.value} = [...]`.",
                    )

    def check_actions(self) -> None:
        for decl in self.program.of_kind(ast.ActionDecl):
            self.check_action_name(decl.action)

    def check_action_name(self, action: ast.Name) -> bool:
        """Report an action the environment lacks; True when the name is a known action."""
        if self.environment is None:
            if self.environment_decl is None:
                self.report(action.span, M.ACTION_WITHOUT_ENV, action=action.value)
            return False
        if action.value in self.environment.actions:
            return True
        self.report(
            action.span,
            M.UNKNOWN_ACTION,
            env=self.environment.name,
            action=action.value,
            suggestion=did_you_mean(action.value, self.environment.actions)
            or known_list("actions", self.environment.actions),
        )
        return False

    def check_options(self) -> None:
        for decl in self.options.values():
            seen: set[str] = set()
            for choice in decl.choices:
                if choice.value in seen:
                    self.report(choice.span, M.CHOICE_TWICE, choice=choice.value)
                seen.add(choice.value)
                if choice.value in self.options:
                    continue
                if self.environment is not None and choice.value in self.environment.actions:
                    continue
                head = self.predicates.get(choice.value)
                if head is not None and head.kind == "action":
                    self.report(
                        choice.span,
                        M.CHOICE_IS_ACTION_HEAD,
                        choice=choice.value,
                        action=head.declaration.action.value,
                    )
                    continue
                if self.environment is None:
                    if self.environment_decl is None:
                        self.report(choice.span, M.CHOICE_WITHOUT_ENV, choice=choice.value)
                    continue
                candidates = [*self.options, *self.environment.actions]
                self.report(
                    choice.span,
                    M.UNKNOWN_CHOICE,
                    choice=choice.value,
                    env=self.environment.name,
                    suggestion=did_you_mean(choice.value, candidates)
                    or known_list("actions", self.environment.actions),
                )
            self.check_option_keywords(decl)
        self.check_option_cycles()

    def check_checkpoint_exists(self, decl: ast.OptionDecl, keyword: ast.Keyword) -> None:
        path = self.source.directory / keyword.value
        if not path.is_file():
            name = decl.signature.name
            self.report(
                keyword.value_span,
                M.MISSING_CHECKPOINT,
                option=name,
                checkpoint=keyword.value,
                rule_file=self.source.name,
                path=path,
            )

    def check_option_keywords(self, decl: ast.OptionDecl) -> None:
        seen: set[str] = set()
        for keyword in decl.keywords:
            if keyword.name in seen:
                self.report(keyword.span, M.KEYWORD_TWICE, keyword=keyword.name)
            seen.add(keyword.name)
            problem = _option_keyword_problem(keyword)
            if keyword.name not in OPTION_KEYWORDS:
                self.report(
                    keyword.span,
                    M.UNKNOWN_OPTION_KEYWORD,
                    keyword=keyword.name,
                    suggestion=did_you_mean(keyword.name, OPTION_KEYWORDS)
                    or known_list("keywords", OPTION_KEYWORDS),
                )
            elif problem is not None:
                message, hint = problem
                self.report(keyword.value_span, M.OPTION_KEYWORD_VALUE, problem=message, hint=hint)
            elif keyword.name == "checkpoint":
                self.check_checkpoint_exists(decl, keyword)
            elif keyword.name in GOAL_KEYWORDS and not decl.goal:
                self.report(
                    keyword.span,
                    M.REWARD_WITHOUT_GOAL,
                    keyword=keyword.name,
                    option=decl.signature.name,
                )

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
                self.report(choice.span, M.OPTION_CYCLE, chain=chain)

    def check_constant_names(self, decl: ast.ValuationDecl, function) -> None:
        """A library that reads constants by name (`*, names`) may refuse names it cannot
        read, through its function's `check_constants(names)`: E105 at the declaration."""
        check = getattr(function, "check_constants", None)
        types = [t.value for t in decl.signature.arg_types]
        if check is None or not all(t in self.types for t in types):
            return
        names = tuple(tuple(c.name for c in self.types[t].constants) for t in types)
        problem = check(names)
        if problem is not None:
            self.report(
                decl.signature.name_span,
                M.UNREADABLE_CONSTANT,
                valuation=decl.signature.indicator,
                problem=problem,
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
                        M.VALUATION_NOT_FOUND,
                        valuation=decl.signature.indicator,
                        problem=resolution.problem,
                        hint=resolution.hint or "",
                    )
                    continue
                function = resolution.function
            problem = bindings.arity_problem(function, decl.signature.arity)
            if problem is None:
                self.functions[name] = function
                self.check_constant_names(decl, function)
            else:
                self.report(
                    span,
                    M.VALUATION_ARITY,
                    function=binding.describe(),
                    problem=problem,
                    valuation=decl.signature.indicator,
                    passed=decl.signature.arity + 1,
                    arguments=counted(decl.signature.arity, "argument"),
                    name=binding.function,
                    parameters="".join(f", {t.value}" for t in decl.signature.arg_types),
                )

    def report_missing_valuation_module(self, decl: ast.ValuationDecl, span: Span) -> None:
        name = decl.signature.name
        if self.environment is not None:
            self.report(span, M.NO_VALUATION_LIBRARY, env=self.environment.name, valuation=name)
        elif self.environment_decl is None:  # else the unknown environment is reported already
            self.report(span, M.VALUATION_UNBOUND, valuation=name)


def _looks_like_variable(constant: ast.Constant) -> bool:
    return variable_lookalike(constant.name) is not None


def plain_value(value):
    """A keyword's value as Python: numbers, strings, bools, names as strings, tuples."""
    if isinstance(value, tuple):
        return tuple(plain_value(v) for v in value)
    return getattr(value, "value", value)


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
    elif keyword.name in ("bonus", "step_cost", "extrinsic"):
        number = isinstance(value, int | float) and not isinstance(value, bool)
        if not number or not math.isfinite(value) or value < 0:
            example = f"e.g. `{keyword.name} = 1.0`"
            return f"`{keyword.name}` expects a number of at least 0", example
        if keyword.name == "extrinsic" and value > 1:
            return (
                "`extrinsic` is the share of the environment reward, in [0, 1]",
                "e.g. `extrinsic = 0.5`",
            )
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
