"""Programs the old soft-or got wrong, as golden files, and wide existentials.

Each `golden/semantics/NAME.pl` names its true valuation atoms in a `% facts:` line
(`all` for every one); `NAME.expected` holds the pass count of each layer and every
derived atom's value. The true atoms must also be clingo's answer set. To rewrite the
expectations after a deliberate change: `NUDGE_BLESS=1 pytest tests/test_compiler_reproducers.py`.
"""

from __future__ import annotations

import itertools
import os
from pathlib import Path

import pytest
import torch
from oracle import OracleProgram, stable_model

from nudge_dsl import ast
from nudge_dsl.checks import check_source
from nudge_dsl.compiler.ir import lower
from nudge_dsl.compiler.reasoner import CompileOptions, TensorProgram
from nudge_dsl.parser import parse_text
from nudge_dsl.source import SourceFile

GOLDEN = Path(__file__).parent / "golden" / "semantics"
PROGRAMS = sorted(GOLDEN.glob("*.pl"))


def as_oracle_program(text: str) -> OracleProgram:
    program = parse_text(text).program
    types = {d.name: tuple(c.name for c in d.constants) for d in program.of_kind(ast.TypeDecl)}
    valuations = {
        d.signature.name: tuple(t.value for t in d.signature.arg_types)
        for d in program.of_kind(ast.ValuationDecl)
    }
    rules = tuple(
        line for line in text.splitlines() if (line and line[0].isalpha()) or "::" in line
    )
    return OracleProgram(types, valuations, tuple(r.split(":: ")[-1] for r in rules))


def facts_of(text: str, program: OracleProgram) -> set[str]:
    line = next(line for line in text.splitlines() if line.startswith("% facts:"))
    words = line.removeprefix("% facts:").strip()
    if words == "all":
        return set(program.valuation_atoms())
    return {atom.replace(",", ", ") for atom in words.replace(", ", ",").split()}


def evaluate(text: str, facts: set[str], program: OracleProgram) -> TensorProgram:
    checked = check_source(SourceFile("golden.pl", text), valuations=program.functions())
    assert checked.ok, [d.render() for d in checked.errors]
    compiled = TensorProgram(lower(checked), CompileOptions())
    row = torch.tensor([[float(a in facts) for a in program.valuation_atoms()]])
    return compiled, compiled(row)[0]


def render(compiled: TensorProgram, values: torch.Tensor, program: OracleProgram) -> str:
    names = compiled.atom_names()
    lines = [f"passes per layer: {', '.join(map(str, compiled.last_passes))}"]
    valuation_atoms = len(program.valuation_atoms())
    for i in range(2 + valuation_atoms, len(names)):
        lines.append(f"{names[i]} {values[i].item():.4f}")
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize("path", PROGRAMS, ids=lambda p: p.stem)
def test_reproducer_matches_its_golden_values_and_the_answer_set(path: Path) -> None:
    text = path.read_text()
    program = as_oracle_program(text)
    facts = facts_of(text, program)
    compiled, values = evaluate(text, facts, program)
    actual = render(compiled, values, program)
    expected = path.with_suffix(".expected")
    if os.environ.get("NUDGE_BLESS"):
        expected.write_text(actual)
    assert actual == expected.read_text()
    names = compiled.atom_names()
    model = stable_model(program, facts)
    derived = range(2 + len(program.valuation_atoms()), len(names))
    assert {names[i].replace(" ", "") for i in derived if values[i] > 0.5} == model - {
        f.replace(" ", "") for f in facts
    }
    assert all(values[i] < 1e-3 or values[i] > 1 - 1e-3 for i in derived)


def test_unrelated_recursion_does_not_change_the_closure() -> None:
    results = {}
    for name in ("transitive_closure", "unrelated_recursion"):
        text = (GOLDEN / f"{name}.pl").read_text()
        program = as_oracle_program(text)
        compiled, values = evaluate(text, facts_of(text, program), program)
        results[name] = (compiled.values_of(values[None], "d0"), compiled.last_passes)
    closure, passes = results["transitive_closure"]
    beside, passes_beside = results["unrelated_recursion"]
    assert torch.equal(closure, beside)
    assert passes_beside[:2] == passes  # the closure's own layers, then d3's single pass
    assert passes_beside[2] == 1


def test_a_converged_row_keeps_its_values_while_others_repeat() -> None:
    # with a tolerance of 0.1, row 0 (a chain of weak edges) settles after one pass
    # alone; row 1 (a chain of certain edges) needs ten
    names = [f"n{i}" for i in range(11)]
    text = (
        f":- type t = [{', '.join(names)}].\n:- valuation e(t, t).\n"
        "1.0 :: path(X, Y) :- e(X, Y).\n1.0 :: path(X, Y) :- e(X, Z), path(Z, Y).\n"
    )
    size = len(names)
    functions = {"e": lambda obs, x, y: obs[:, x * size + y]}
    checked = check_source(SourceFile("rows.pl", text), valuations=functions)
    compiled = TensorProgram(lower(checked), CompileOptions(fixpoint_tolerance=0.1))
    obs = torch.zeros(2, size * size)
    for i in range(10):
        obs[0, i * size + i + 1] = 0.3
        obs[1, i * size + i + 1] = 1.0
    with torch.no_grad():
        alone = compiled(obs[:1])
        assert compiled.last_passes[-1] == 1
        together = compiled(obs)
        assert compiled.last_passes[-1] == 10
    assert torch.equal(together[:1], alone)


def wide_program(constants: int, negations: int) -> tuple[str, dict]:
    names = ", ".join(f"k{i}" for i in range(constants))
    lines = [f":- type t = [{names}].", ":- valuation u."]
    lines += [f":- valuation e{j}(t)." for j in range(negations)]
    lines += [f"1.0 :: h{j} :- e{j}(Y)." for j in range(negations)]
    lines.append("1.0 :: k :- u, " + ", ".join(f"not h{j}" for j in range(negations)) + ".")
    functions = {"u": lambda obs: obs[:, 0]}
    functions |= {f"e{j}": (lambda obs, y: obs[:, 1 + y]) for j in range(negations)}
    return "\n".join(lines) + "\n", functions


def test_an_existential_over_ten_thousand_false_atoms_is_false() -> None:
    text, functions = wide_program(10_000, 8)
    checked = check_source(SourceFile("wide.pl", text), valuations=functions)
    compiled = TensorProgram(lower(checked), CompileOptions())
    obs = torch.zeros(3, 10_001)
    obs[:, 0] = 1.0
    obs[2, 1 + 9_999] = 1.0  # row 2: one e holds, so every h holds
    values = compiled(obs)
    h = torch.stack([compiled.values_of(values, f"h{j}")[:, 0] for j in range(8)], dim=1)
    k = compiled.values_of(values, "k")[:, 0]
    assert torch.all(h[:2] == 0.0)
    assert torch.all(1 - h[:2] >= 0.999)  # `not h`
    assert torch.all(k[:2] >= 0.999)  # the conjunction of eight such negations
    assert torch.all(h[2] > 0.999) and k[2] < 1e-3


@pytest.mark.parametrize("size", [1, 2, 100, 10_000])
def test_one_true_row_among_false_ones_keeps_its_exact_value(size: int) -> None:
    names = ", ".join(f"k{i}" for i in range(size))
    text = f":- type t = [{names}].\n:- valuation e(t).\n0.8 :: h :- e(Y).\n"
    checked = check_source(SourceFile("one.pl", text), valuations={"e": lambda obs, y: obs[:, y]})
    compiled = TensorProgram(lower(checked), CompileOptions())
    for value in (1.0, 0.6, 0.3, 1e-4):
        obs = torch.zeros(1, size)
        obs[0, size // 2] = value
        h = compiled.values_of(compiled(obs), "h")
        assert h.item() == pytest.approx(0.8 * value, rel=1e-5)


def test_the_pass_count_follows_the_longest_derivation_not_the_atom_count() -> None:
    for length in (5, 20, 40):
        names = ", ".join(f"c{i}" for i in range(length))
        text = (
            f":- type t = [{names}].\n:- valuation e(t, t).\n"
            "1.0 :: path(X, Y) :- e(X, Y).\n1.0 :: path(X, Y) :- e(X, Z), path(Z, Y).\n"
        )
        functions = {"e": lambda obs, x, y, n=length: obs[:, x * n + y]}
        checked = check_source(SourceFile("chain.pl", text), valuations=functions)
        compiled = TensorProgram(lower(checked), CompileOptions())
        obs = torch.zeros(1, length * length)
        for i in range(length - 1):
            obs[0, i * length + i + 1] = 1.0
        values = compiled.values_of(compiled(obs), "path").view(length, length)
        expected = torch.triu(torch.ones(length, length), diagonal=1)
        assert torch.equal(values > 0.5, expected > 0.5)
        # the longest derivation has length - 2 recursive steps; one more pass confirms it
        assert compiled.last_passes == (1, length - 1)


def test_every_atom_of_a_product_of_types_is_named_lazily() -> None:
    names = ", ".join(f"k{i}" for i in range(400))
    text = f":- type t = [{names}].\n:- valuation e(t, t).\n1.0 :: p(X, Y) :- e(X, Y).\n"
    checked = check_source(SourceFile("big.pl", text), valuations={"e": lambda o, x, y: o})
    compiled = TensorProgram(lower(checked), CompileOptions())
    atom_names = compiled.atom_names()
    assert len(atom_names) == 2 + 2 * 400 * 400
    assert atom_names[2] == "e(k0, k0)"
    assert atom_names[-1] == "p(k399, k399)"
    assert atom_names[2 + 400 * 400 + 401] == "p(k1, k1)"
    assert list(itertools.islice(atom_names, 3)) == ["false", "true", "e(k0, k0)"]
