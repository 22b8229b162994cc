"""The type-splitting transformation for a metamorphic test.

Type `t = [c1, ..., cn]` becomes `t_a = [c1..ck]` and `t_b = [ck+1..cn]`. Each predicate
over `t` is specialised per part of its `t` arguments (`p__ab`), and each rule is copied
once per assignment of parts to its `t` variables. Atoms keep their truth values under
the renaming `p__ab(x, y) → p(x, y)`.
"""

from __future__ import annotations

import itertools
import re
from dataclasses import dataclass

import torch

from random_programs import RandomProgram

ATOM = re.compile(r"(not )?(\w+)(?:\(([^)]*)\))?")


@dataclass(frozen=True)
class Split:
    program: RandomProgram
    renaming: dict[str, str]  # specialised atom name → original atom name
    original: RandomProgram

    def observation(self, obs: torch.Tensor) -> torch.Tensor:
        columns = {name: i for i, name in enumerate(self.original.valuation_atoms())}
        order = [columns[self.renaming[name]] for name in self.program.valuation_atoms()]
        return obs[:, order]


def split_type(program: RandomProgram, rng) -> Split | None:
    candidates = [t for t, consts in program.types.items() if len(consts) > 1]
    if not candidates:
        return None
    target = rng.choice(sorted(candidates))
    constants = program.types[target]
    cut = rng.randrange(1, len(constants))
    part_of = {c: "a" if i < cut else "b" for i, c in enumerate(constants)}
    types = {t: c for t, c in program.types.items() if t != target}
    types[f"{target}_a"], types[f"{target}_b"] = constants[:cut], constants[cut:]
    signatures = {**program.valuations, **program.derived}

    def specialise(predicate: str, parts: tuple[str, ...]) -> tuple[str, tuple[str, ...]]:
        arg_types, chosen, new_types = signatures[predicate], iter(parts), []
        suffix = ""
        for type_name in arg_types:
            if type_name == target:
                part = next(chosen)
                suffix += part
                new_types.append(f"{target}_{part}")
            else:
                new_types.append(type_name)
        return (f"{predicate}__{suffix}" if suffix else predicate), tuple(new_types)

    valuations = {}
    for predicate, arg_types in program.valuations.items():
        count = sum(t == target for t in arg_types)
        for parts in itertools.product("ab", repeat=count):
            name, new_types = specialise(predicate, parts)
            valuations[name] = new_types

    rules = []
    for line in program.text.splitlines():
        if line.startswith(":-"):
            continue
        weight, _, rule = line.rpartition(":: ")
        head, _, body = rule.rstrip(".").partition(" :- ")  # a fact has no body
        literals = [head, *(m.group(0) for m in ATOM.finditer(body) if m.group(2))]
        variables = sorted(
            {
                arg
                for literal in literals
                for arg, type_name in _typed_args(literal, signatures)
                if type_name == target and arg[0].isupper()
            }
        )
        for parts in itertools.product("ab", repeat=len(variables)):
            assignment = dict(zip(variables, parts, strict=True))
            specialised = [
                _specialise_literal(lit, signatures, target, assignment, part_of, specialise)
                for lit in literals
            ]
            rules.append((weight, specialised[0], specialised[1:]))

    derivable: set[str] = set()
    while True:  # least fixpoint: a specialisation no rule can derive is false
        known = set(valuations) | derivable
        grown = {
            head.split("(")[0]
            for _, head, body in rules
            if all(lit.startswith("not ") or lit.split("(")[0] in known for lit in body)
        }
        if grown <= derivable:
            break
        derivable |= grown
    known = set(valuations) | derivable
    pruned = []
    for weight, head, body in rules:
        name = head.split("(")[0]
        positives = [lit.split("(")[0] for lit in body if not lit.startswith("not ")]
        if name not in derivable or any(p not in known for p in positives):
            continue
        kept = [
            lit
            for lit in body
            if not lit.startswith("not ") or lit.removeprefix("not ").split("(")[0] in known
        ]
        pruned.append((weight, head, kept))
    rules = pruned

    lines = [f":- type {t} = [{', '.join(c)}]." for t, c in types.items()]
    lines += [
        f":- valuation {name}({', '.join(ts)})." if ts else f":- valuation {name}."
        for name, ts in valuations.items()
    ]
    for weight, head, body in rules:
        prefix = f"{weight}:: " if weight else ""
        lines.append(f"{prefix}{head} :- {', '.join(body)}." if body else f"{prefix}{head}.")
    split = RandomProgram("\n".join(lines) + "\n", types, valuations, {})
    renaming = {}
    for name in split.valuation_atoms() + _all_atoms(
        split, program, derivable, signatures, specialise, target
    ):
        renaming[name] = re.sub(r"__[ab]+", "", name)
    return Split(split, renaming, program)


def _typed_args(literal: str, signatures):
    match = ATOM.fullmatch(literal)
    args = [a.strip() for a in match.group(3).split(",")] if match.group(3) else []
    return zip(args, signatures[match.group(2)], strict=True)


def _specialise_literal(literal, signatures, target, assignment, part_of, specialise):
    match = ATOM.fullmatch(literal)
    args = [a.strip() for a in match.group(3).split(",")] if match.group(3) else []
    parts = tuple(
        (assignment[arg] if arg[0].isupper() else part_of[arg])
        for arg, type_name in zip(args, signatures[match.group(2)], strict=True)
        if type_name == target
    )
    name, _ = specialise(match.group(2), parts)
    atom = f"{name}({', '.join(args)})" if args else name
    return (match.group(1) or "") + atom


def _all_atoms(split, program, derivable, signatures, specialise, target):
    names = []
    for predicate, arg_types in program.derived.items():
        count = sum(t == target for t in arg_types)
        for parts in itertools.product("ab", repeat=count):
            name, new_types = specialise(predicate, parts)
            if name not in derivable:
                continue
            for combo in itertools.product(*(split.types[t] for t in new_types)):
                names.append(f"{name}({', '.join(combo)})" if combo else name)
    return names
