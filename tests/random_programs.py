"""Random well-formed rule programs for differential tests against `reference.py`.

Programs are type-correct, safe and stratified by construction: derived predicate d_i
uses valuations and d_j (j < i) freely, itself positively (recursion), and never a
later predicate. Valuation functions read their truth values from the observation, one
column per ground valuation atom, so a test controls every input exactly.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import torch
from hypothesis import strategies as st

from nudge_dsl.checks import CheckResult, check_source
from nudge_dsl.source import SourceFile


@dataclass(frozen=True)
class RandomProgram:
    text: str
    types: dict[str, tuple[str, ...]]
    valuations: dict[str, tuple[str, ...]]  # predicate → argument types
    derived: dict[str, tuple[str, ...]]

    def valuation_atoms(self) -> list[str]:
        names = []
        for predicate, arg_types in self.valuations.items():
            for combo in itertools.product(*(self.types[t] for t in arg_types)):
                names.append(f"{predicate}({', '.join(combo)})" if combo else predicate)
        return names

    def functions(self) -> dict:
        """A function per valuation predicate reading its atoms' columns of the observation."""
        functions, offset = {}, 0
        for predicate, arg_types in self.valuations.items():
            sizes = [len(self.types[t]) for t in arg_types]
            functions[predicate] = _column_reader(offset, sizes)
            offset += int(torch.tensor(sizes).prod()) if sizes else 1
        return functions

    def check(self, text: str | None = None) -> CheckResult:
        return check_source(SourceFile("random.pl", text or self.text), valuations=self.functions())


def _column_reader(offset: int, sizes: list[int]):
    def valuation(obs, *args):
        index = torch.zeros_like(args[0]) if args else torch.zeros(1, dtype=torch.long)
        for arg, size in zip(args, sizes, strict=True):
            index = index * size + arg
        return obs[:, offset + index]

    return valuation


@st.composite
def random_programs(
    draw, allow_negation: bool = True, allow_recursion: bool = True, weights: bool = False
):
    type_count = draw(st.integers(1, 3))
    types = {
        f"t{i}": tuple(f"c{i}_{j}" for j in range(draw(st.integers(1, 3))))
        for i in range(type_count)
    }
    type_names = list(types)
    signature = st.lists(st.sampled_from(type_names), max_size=2).map(tuple)
    valuations = {f"v{i}": draw(signature) for i in range(draw(st.integers(1, 4)))}
    derived = {f"d{i}": draw(signature) for i in range(draw(st.integers(1, 4)))}
    lines = [f":- type {name} = [{', '.join(consts)}]." for name, consts in types.items()]
    lines += [f":- valuation {_signature(p, ts)}." for p, ts in valuations.items()]
    names = list(derived)
    for i, head in enumerate(names):
        for r in range(draw(st.integers(1, 3))):
            usable = {**valuations, **{d: derived[d] for d in names[:i]}}
            if allow_recursion and r > 0:
                usable[head] = derived[head]
            rule = _rule(head, derived[head], usable, types, allow_negation, weights)
            lines.append(draw(rule))
    return RandomProgram("\n".join(lines) + "\n", types, valuations, derived)


def _signature(name: str, arg_types: tuple[str, ...]) -> str:
    return f"{name}({', '.join(arg_types)})" if arg_types else name


@st.composite
def _rule(draw, head, head_types, usable, types, allow_negation, weights):
    candidates = sorted(usable)
    body = []
    bound: dict[str, str] = {}
    length = 0 if draw(st.integers(0, 9)) == 0 else draw(st.integers(1, 3))  # some facts
    for _ in range(length):
        predicate = draw(st.sampled_from(candidates))
        negated = (
            allow_negation and predicate != head and draw(st.booleans()) and draw(st.booleans())
        )
        args = []
        for type_name in usable[predicate]:
            if draw(st.integers(0, 4)) == 0:
                args.append(draw(st.sampled_from(types[type_name])))
            else:
                args.append(f"{type_name.upper()}{draw(st.integers(0, 1))}")
        body.append((predicate, args, negated))
        if not negated:
            for arg, type_name in zip(args, usable[predicate], strict=True):
                if arg[0].isupper():
                    bound[arg] = type_name
    literals = []
    for predicate, args, negated in body:
        if negated:  # an unbound variable in a negated atom becomes a constant
            args = [
                a if not a[0].isupper() or a in bound else types[t][0]
                for a, t in zip(args, usable[predicate], strict=True)
            ]
        atom = f"{predicate}({', '.join(args)})" if args else predicate
        literals.append(("not " if negated else "") + atom)
    head_args = []
    for type_name in head_types:
        choices = [v for v, t in bound.items() if t == type_name]
        if choices and draw(st.integers(0, 4)):
            head_args.append(draw(st.sampled_from(sorted(choices))))
        else:
            head_args.append(draw(st.sampled_from(types[type_name])))
    head_atom = f"{head}({', '.join(head_args)})" if head_args else head
    weight = draw(st.sampled_from(["", "0.75 :: ", "0.3 :: "])) if weights else "1.0 :: "
    if not literals:
        return f"{weight}{head_atom}."
    return f"{weight}{head_atom} :- {', '.join(literals)}."
