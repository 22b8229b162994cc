"""Argument types of derived predicates, inferred from the rule bodies that define them.

A head argument takes the type of the first body argument its variable meets, or of its
constant. Inferring one predicate's types can settle another's, so rules are revisited:
a rule is queued again only when a predicate in its body gains a type, and each argument
gains one at most once, which keeps the work linear in the size of the program.
"""

from __future__ import annotations

from collections import defaultdict, deque
from collections.abc import Mapping, Sequence

from . import ast

ArgumentTypes = tuple[str | None, ...]


def infer_derived_types(
    rules: Sequence[ast.Rule],
    known: Mapping[str, ArgumentTypes],
    derived: frozenset[str],
    constant_types: Mapping[str, str],
) -> dict[str, ArgumentTypes]:
    """The argument types of each derived predicate (None where no rule determines one).

    `known` gives every predicate's types so far (declared ones from their signatures,
    derived ones all None); its tuples' lengths are the predicates' arities.
    """
    types = {name: list(arguments) for name, arguments in known.items()}
    readers: dict[str, list[int]] = defaultdict(list)  # predicate → rules whose bodies read it
    for index, rule in enumerate(rules):
        if rule.head.predicate in derived:
            for predicate in {literal.atom.predicate for literal in rule.body}:
                readers[predicate].append(index)
    queue = deque(i for i, rule in enumerate(rules) if rule.head.predicate in derived)
    queued = set(queue)
    while queue:
        index = queue.popleft()
        queued.discard(index)
        head = rules[index].head
        found = _variable_types(rules[index], types)
        settled = types[head.predicate]
        gained = False
        for position, term in enumerate(head.args[: len(settled)]):
            if settled[position] is None:
                inferred = _term_type(term, found, constant_types)
                if inferred is not None:
                    settled[position] = inferred
                    gained = True
        if gained:
            for reader in readers.get(head.predicate, ()):
                if reader not in queued:
                    queue.append(reader)
                    queued.add(reader)
    return {name: tuple(types[name]) for name in derived}


def _variable_types(rule: ast.Rule, types: Mapping[str, list[str | None]]) -> dict[str, str]:
    """The first type each variable meets in the rule's body (atoms of a wrong arity skipped)."""
    found: dict[str, str] = {}
    for literal in rule.body:
        atom = literal.atom
        arguments = types.get(atom.predicate)
        if arguments is None or len(arguments) != atom.arity:
            continue
        for term, type_name in zip(atom.args, arguments, strict=True):
            if isinstance(term, ast.Variable) and not term.is_anonymous and type_name is not None:
                found.setdefault(term.name, type_name)
    return found


def _term_type(
    term: ast.Term, variable_types: Mapping[str, str], constant_types: Mapping[str, str]
) -> str | None:
    if isinstance(term, ast.Constant):
        return constant_types.get(term.name)
    return variable_types.get(term.name)
