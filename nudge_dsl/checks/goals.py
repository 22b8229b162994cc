"""Checks of option goals (`until ...`) and time-outs (`within N`).

A goal is checked like a rule body: its predicates must exist with the right arity and
types, and a variable in a negated literal must occur in a positive one. Its variables
are existential ("some X with ..."). A goal reads the state, so it may not read the
meta policy's own choices (option and action heads). Goals sit above every stratum, so
they cannot close a cycle through negation. Two lints flag goals that end the option at
once or never.
"""

from __future__ import annotations

from nudge_dsl import ast

from . import messages as M
from .state import CheckerState

_Key = tuple[bool, str, tuple[str | None, ...]]  # (negated, predicate, constant or None)
MAX_TIMEOUT = 2**31 - 1  # steps; the runtime counts them in int64 tensors


class GoalChecks(CheckerState):
    def check_goals(self) -> None:
        for decl in self.options.values():
            if decl.timeout is not None and not 1 <= decl.timeout <= MAX_TIMEOUT:
                self.report(
                    decl.timeout_span,
                    M.TIMEOUT_RANGE,
                    option=decl.signature.name,
                    timeout=decl.timeout,
                    most=MAX_TIMEOUT,
                )
            if decl.goal:
                self.check_goal(decl)

    def check_goal(self, decl: ast.OptionDecl) -> None:
        usable = True
        for literal in decl.goal:
            known = self.check_atom(literal.atom)
            usable &= known
            path = self._path_to_a_choice(literal.atom.predicate) if known else None
            if path is not None:
                usable = False
                head = self.predicates[path[-1]]
                through = f" (through {' → '.join(path)})" if len(path) > 1 else ""
                self.report(
                    literal.atom.name_span,
                    M.GOAL_READS_CHOICE,
                    option=decl.signature.name,
                    kind=head.kind,
                    head=head.name,
                    through=through,
                )
        if usable:
            outcome = "the goal can never hold"
            self.check_atom_types([lit.atom for lit in decl.goal], id(decl), outcome)
        self.check_goal_safety(decl)

    def _path_to_a_choice(self, predicate: str) -> list[str] | None:
        """Predicates from `predicate` through derived rules to an option or action head."""
        stack, seen = [[predicate]], {predicate}
        while stack:
            path = stack.pop()
            info = self.predicates.get(path[-1])
            if info is not None and info.kind in ("option", "action"):
                return path
            for rule in self.program.rules:
                if rule.head.predicate == path[-1] and info is not None and info.kind == "derived":
                    for literal in rule.body:
                        if literal.atom.predicate not in seen:
                            seen.add(literal.atom.predicate)
                            stack.append([*path, literal.atom.predicate])
        return None

    def check_goal_safety(self, decl: ast.OptionDecl) -> None:
        bound = {arg.name for lit in decl.goal if not lit.negated for arg in lit.atom.variables()}
        reported: set[str] = set()
        for literal in decl.goal:
            if not literal.negated:
                continue
            for variable in literal.atom.variables():
                if variable.is_anonymous or variable.name not in bound:
                    if variable.name in reported and not variable.is_anonymous:
                        continue
                    reported.add(variable.name)
                    self.report(
                        variable.span,
                        M.UNSAFE_GOAL_VARIABLE,
                        variable=variable.name,
                        predicate=literal.atom.predicate,
                        option=decl.signature.name,
                    )

    # --- lints ------------------------------------------------------------------------

    def check_goal_reach(self) -> None:
        """W206: the goal holds wherever the option is chosen; W207: it can never hold."""
        for decl in self.options.values():
            known = all(lit.atom.predicate in self.predicates for lit in decl.goal)
            if not decl.goal or not known or id(decl) in self.dead_rules:  # E103 said it
                continue
            name = decl.signature.name
            goal = [self._literal_key(lit) for lit in decl.goal]
            if self._never_holds(decl, goal):
                span = decl.goal[0].span.to(decl.goal[-1].span)
                self.report(span, M.GOAL_NEVER_HOLDS, option=name)
                continue
            rules = [rule for rule in self.program.rules if rule.head.predicate == name]
            names = [
                v.name for lit in decl.goal for v in lit.atom.variables() if not v.is_anonymous
            ]
            shared = len(names) != len(set(names))  # a join: literal-by-literal would not do
            if rules and not shared and all(self._implies(rule, goal) for rule in rules):
                span = decl.goal[0].span.to(decl.goal[-1].span)
                self.report(span, M.GOAL_ALWAYS_HOLDS, option=name)

    def _never_holds(self, decl: ast.OptionDecl, goal: list[_Key]) -> bool:
        ground = {key for key in goal if None not in key[2]}
        if any((not negated, p, args) in ground for negated, p, args in ground):
            return True
        for literal in decl.goal:
            info = self.predicates[literal.atom.predicate]
            if info.kind == "derived" and not literal.negated:
                rules = [r for r in self.program.rules if r.head.predicate == info.name]
                if all(id(rule) in self.dead_rules for rule in rules):
                    return True
        return False

    def _implies(self, rule: ast.Rule, goal: list[_Key]) -> bool:
        """Every goal literal appears in the rule's body (a goal variable matches anything)."""
        body = [self._literal_key(lit) for lit in rule.body]
        return all(any(_matches(key, found) for found in body) for key in goal)

    def _literal_key(self, literal: ast.Literal) -> _Key:
        """Constants by name; a variable of a one-constant type is that constant."""
        info = self.predicates.get(literal.atom.predicate)  # None: reported as E101
        types = info.types if info is not None else [None] * literal.atom.arity
        args = []
        for arg, type_name in zip(literal.atom.args, types, strict=False):
            if isinstance(arg, ast.Constant):
                args.append(arg.name)
            elif type_name in self.types and len(self.types[type_name].constants) == 1:
                args.append(self.types[type_name].constants[0].name)
            else:
                args.append(None)
        return literal.negated, literal.atom.predicate, tuple(args)


def _matches(goal: _Key, found: _Key) -> bool:
    if goal[:2] != found[:2] or len(goal[2]) != len(found[2]):  # E102 reports an arity
        return False
    return all(g is None or g == f for g, f in zip(goal[2], found[2], strict=True))
