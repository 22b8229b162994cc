"""Random stratified programs checked against an independent answer-set solver (clingo).

`generate(rng)` writes a type-correct, safe, stratified rule file: up to 3 types of 1–8
constants, valuations of arity 0–2, and derived predicates placed in strata. A rule may
read any valuation, any derived predicate of a lower stratum (negated or not) and any of
its own stratum positively (except a predicate's first rule, from which the checker
infers its argument types), so programs recurse and recurse mutually; constants and `_`
appear in heads and bodies. `stable_model` grounds and solves the same rules with clingo;
a stratified program has exactly one answer set, its least model. The compiled program
must give every atom within `TOLERANCE` of 0 or 1 accordingly, row by row of a batch.
"""

from __future__ import annotations

import itertools
import random
from dataclasses import dataclass

import clingo
import torch

from nudge_dsl.checks import check_source
from nudge_dsl.compiler.ir import lower
from nudge_dsl.compiler.reasoner import CompileOptions, TensorProgram
from nudge_dsl.source import SourceFile

TOLERANCE = 1e-3


@dataclass(frozen=True)
class OracleProgram:
    types: dict[str, tuple[str, ...]]
    valuations: dict[str, tuple[str, ...]]  # predicate → argument types
    rules: tuple[str, ...]  # rule text without weights, valid in both languages

    @property
    def text(self) -> str:
        lines = [f":- type {t} = [{', '.join(c)}]." for t, c in self.types.items()]
        lines += [f":- valuation {_atom(p, ts)}." for p, ts in self.valuations.items()]
        lines += [f"1.0 :: {rule}" for rule in self.rules]
        return "\n".join(lines) + "\n"

    def valuation_atoms(self) -> list[str]:
        """Ground valuation atoms in the compiler's column order (row-major per predicate)."""
        return [
            _atom(p, combo)
            for p, ts in self.valuations.items()
            for combo in itertools.product(*(self.types[t] for t in ts))
        ]

    def functions(self) -> dict:
        """A valuation function per predicate that reads its atoms' observation columns."""
        functions, offset = {}, 0
        for predicate, arg_types in self.valuations.items():
            sizes = [len(self.types[t]) for t in arg_types]
            functions[predicate] = _column_reader(offset, sizes)
            offset += _product(sizes)
        return functions


def _product(sizes: list[int]) -> int:
    total = 1
    for size in sizes:
        total *= size
    return total


def _column_reader(offset: int, sizes: list[int]):
    def valuation(obs, *args):
        index = torch.zeros((), dtype=torch.long)
        for arg, size in zip(args, sizes, strict=True):
            index = index * size + arg
        return obs[:, offset + index] if args else obs[:, offset]

    return valuation


def _atom(predicate: str, args) -> str:
    return f"{predicate}({', '.join(args)})" if args else predicate


def generate(rng: random.Random, max_constants: int = 8) -> OracleProgram:
    types = {
        f"t{i}": tuple(f"c{i}_{j}" for j in range(rng.randint(1, max_constants)))
        for i in range(rng.randint(1, 3))
    }
    names = list(types)

    def signature() -> tuple[str, ...]:
        return tuple(rng.choice(names) for _ in range(rng.choice((0, 1, 1, 2, 2))))

    valuations = {f"v{i}": signature() for i in range(rng.randint(1, 4))}
    derived = {f"d{i}": signature() for i in range(rng.randint(1, 5))}
    stratum, level = {}, 0
    for predicate in derived:  # non-decreasing strata: neighbours often share one
        level += rng.random() < 0.4
        stratum[predicate] = level
    rules = []
    for head, head_types in derived.items():
        negative = {**valuations} | {
            d: ts for d, ts in derived.items() if stratum[d] < stratum[head]
        }
        same = {d: ts for d, ts in derived.items() if stratum[d] == stratum[head]}
        for number in range(rng.randint(1, 3)):
            # the first rule reads lower strata only, so every argument type is inferred
            positive = negative if number == 0 else negative | same
            rules.append(_rule(rng, head, head_types, positive, negative, types))
    return OracleProgram(types, valuations, tuple(rules))


def _rule(rng, head, head_types, positive, negative, types) -> str:
    bound: dict[str, str] = {}
    literals = []
    for _ in range(0 if rng.random() < 0.1 else rng.randint(1, 3)):
        predicate = rng.choice(sorted(positive))
        args = []
        for type_name in positive[predicate]:
            roll = rng.random()
            if roll < 0.2:
                args.append(rng.choice(types[type_name]))
            elif roll < 0.3:
                args.append("_")
            else:
                variable = f"{type_name.upper()}V{rng.randint(0, 1)}"
                args.append(variable)
                bound[variable] = type_name
        literals.append(_atom(predicate, args))
    for _ in range(rng.choice((0, 0, 1, 2))):
        predicate = rng.choice(sorted(negative))
        args = []
        for type_name in negative[predicate]:
            choices = sorted(v for v, t in bound.items() if t == type_name)
            if choices and rng.random() < 0.7:
                args.append(rng.choice(choices))
            else:
                args.append(rng.choice(types[type_name]))
        literals.append("not " + _atom(predicate, args))
    head_args = []
    for type_name in head_types:
        choices = sorted(v for v, t in bound.items() if t == type_name)
        if choices and rng.random() < 0.8:
            head_args.append(rng.choice(choices))
        else:
            head_args.append(rng.choice(types[type_name]))
    head_atom = _atom(head, head_args)
    return f"{head_atom} :- {', '.join(literals)}." if literals else f"{head_atom}."


def stable_model(program: OracleProgram, facts: set[str]) -> set[str]:
    """The unique answer set of the rules plus `facts`, as atom names without spaces."""
    control = clingo.Control(["--warn=none", "--models=0"])
    text = "\n".join(program.rules) + "\n" + "".join(f"{f.replace(' ', '')}.\n" for f in facts)
    control.add("base", [], text)
    control.ground([("base", [])])
    models = []
    with control.solve(yield_=True) as handle:
        for model in handle:
            models.append({str(symbol) for symbol in model.symbols(atoms=True)})
    assert len(models) == 1, f"a stratified program has one answer set, got {len(models)}"
    return models[0]


@dataclass(frozen=True)
class Agreement:
    mismatches: list[tuple[int, str, float]]  # batch row, atom, compiled value
    largest_false: float
    smallest_true: float
    atoms: int


def compile_oracle_program(program: OracleProgram) -> TensorProgram:
    checked = check_source(SourceFile("oracle.pl", program.text), valuations=program.functions())
    assert checked.ok, [d.render() for d in checked.errors] + [program.text]
    return TensorProgram(lower(checked), CompileOptions())


def agreement(program: OracleProgram, rows: torch.Tensor) -> Agreement:
    """Compare every atom of every batch row with clingo's model of that row's facts."""
    compiled = compile_oracle_program(program)
    with torch.no_grad():
        values = compiled(rows)
    names = compiled.atom_names()
    columns = program.valuation_atoms()
    mismatches, largest_false, smallest_true, atoms = [], 0.0, 1.0, 0
    for b in range(rows.shape[0]):
        facts = {name for name, v in zip(columns, rows[b].tolist(), strict=True) if v > 0.5}
        model = stable_model(program, facts)
        row = values[b].tolist()
        for i in range(2, len(names)):
            name = names[i]
            value = row[i]
            atoms += 1
            if name.replace(" ", "") in model:
                smallest_true = min(smallest_true, value)
                if value < 1 - TOLERANCE:
                    mismatches.append((b, name, value))
            else:
                largest_false = max(largest_false, value)
                if value > TOLERANCE:
                    mismatches.append((b, name, value))
    return Agreement(mismatches, largest_false, smallest_true, atoms)


def random_rows(program: OracleProgram, rng: random.Random, batch: int) -> torch.Tensor:
    """0/1 valuations, each row with its own chance of truth (sparse to dense)."""
    columns = len(program.valuation_atoms())
    rows = []
    for _ in range(batch):
        chance = rng.choice((0.1, 0.3, 0.5, 0.8))
        rows.append([float(rng.random() < chance) for _ in range(columns)])
    return torch.tensor(rows)
