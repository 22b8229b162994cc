"""Checks of the rules: heads, atoms, arities, types, constants, safety and stratification."""

from __future__ import annotations

from collections import defaultdict

from nudge_dsl import ast
from nudge_dsl.graphs import strongly_connected_components
from nudge_dsl.suggest import did_you_mean, variable_lookalike
from nudge_dsl.type_inference import infer_derived_types

from . import messages as M
from .state import CheckerState
from .wording import a_type, counted, known_list


class RuleChecks(CheckerState):
    """Checks each rule against the symbol table the declarations filled."""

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
                        info.span, M.UNINFERRED_TYPE, position=position, predicate=info.name
                    )

    def check_rule(self, rule: ast.Rule) -> set[str]:
        """Check one rule; returns its unsafe variables, which lints do not call singletons."""
        if rule.weight is not None and not 0.0 <= rule.weight <= 1.0:
            self.report(rule.weight_span, M.WEIGHT_RANGE, weight=rule.weight)
        self.check_head(rule)
        atoms_known = all(self.check_atom(literal.atom) for literal in rule.body)
        head_known = self.check_arity(rule.head)
        if atoms_known and head_known:
            self.check_types(rule)
        return self.check_safety(rule)

    def check_head(self, rule: ast.Rule) -> None:
        info = self.predicates[rule.head.predicate]
        if info.kind == "valuation":
            self.report(rule.head.name_span, M.DERIVES_VALUATION, predicate=rule.head.predicate)
        parent = self.option_parent(rule.head.predicate)
        if info.kind == "option" and parent is not None and parent not in self.cyclic_options:
            self.report(
                rule.head.name_span,
                M.RULE_FOR_NEURAL_CHOICE,
                option=rule.head.predicate,
                parent=parent,
            )

    def check_atom(self, atom: ast.Atom) -> bool:
        """Report an undefined predicate or a wrong arity; True when the atom is usable."""
        if atom.predicate not in self.predicates:
            if atom.predicate not in self.unparsed_names:
                self.report(
                    atom.name_span,
                    M.UNDEFINED_PREDICATE,
                    indicator=atom.indicator,
                    suggestion=did_you_mean(atom.predicate, self.predicates)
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
            M.ARITY,
            predicate=atom.predicate,
            expected=counted(info.arity, "argument"),
            given=counted(atom.arity, "is", "are"),
            indicator=f"{info.name}/{info.arity}",
            where=where,
            line=info.span.line,
        )
        return False

    def check_types(self, rule: ast.Rule) -> None:
        """A variable or constant whose types disagree makes every grounding of the rule dead."""
        self.check_atom_types([*(literal.atom for literal in rule.body), rule.head], id(rule))

    def check_atom_types(
        self, atoms: list[ast.Atom], owner: int, outcome: str = "the rule can never fire"
    ) -> None:
        """Types across the atoms of one rule or goal; `owner` joins `dead_rules` on a clash."""
        first_seen: dict[str, tuple[str, ast.Atom, int]] = {}
        conflicting: set[str] = set()
        for atom in atoms:
            info = self.predicates[atom.predicate]
            typed_args = zip(atom.args, info.types, strict=True)
            for position, (arg, expected) in enumerate(typed_args, start=1):
                if isinstance(arg, ast.Constant):
                    if not self.check_constant(arg, expected, atom, position, outcome):
                        self.dead_rules.add(owner)
                    continue
                if arg.is_anonymous or expected is None:
                    continue
                if arg.name not in first_seen:
                    first_seen[arg.name] = (expected, atom, position)
                    continue
                seen_type, seen_atom, seen_position = first_seen[arg.name]
                if seen_type != expected and arg.name not in conflicting:
                    conflicting.add(arg.name)
                    self.dead_rules.add(owner)
                    self.report(
                        arg.span,
                        M.VARIABLE_TYPES_CLASH,
                        variable=arg.name,
                        expected=a_type(expected),
                        position=position,
                        predicate=atom.predicate,
                        seen=a_type(seen_type),
                        seen_position=seen_position,
                        seen_predicate=seen_atom.predicate,
                        outcome=outcome,
                    )

    def check_constant(
        self,
        constant: ast.Constant,
        expected: str | None,
        atom: ast.Atom,
        position: int,
        outcome: str = "the rule can never fire",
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
            self.report(constant.span, M.UNKNOWN_CONSTANT, constant=constant.name, suggestion=hint)
            return False
        if expected is not None and actual != expected:
            self.report(
                constant.span,
                M.CONSTANT_TYPE,
                constant=constant.name,
                actual=a_type(actual),
                position=position,
                predicate=atom.predicate,
                expected=a_type(expected),
                outcome=outcome,
                constants=known_list(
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
                variable.span, M.UNSAFE_VARIABLE, variable=variable.name, where=where, hint=hint
            )
        return reported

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
                    self.report(literal.span, M.NEGATION_CYCLE, head=head, body=body)
