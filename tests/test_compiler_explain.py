"""Explanations and the crisp reading, against the forward pass and the least model."""

from __future__ import annotations

import math
import os
from dataclasses import replace
from pathlib import Path

import pytest
import torch
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from nudge_dsl import ast
from nudge_dsl.compiler import compile_file
from nudge_dsl.compiler.crisp import crisp_values, firing_weights
from nudge_dsl.compiler.explain import explain
from nudge_dsl.compiler.ir import lower
from nudge_dsl.compiler.reasoner import CompileOptions, TensorProgram
from nudge_dsl.envs.meetingroom.vector import MeetingRoomVector
from random_programs import RandomProgram, random_programs
from reference import least_model

ROOT = Path(__file__).resolve().parent.parent
GOLDEN = ROOT / "tests" / "golden" / "reports"


def observations(count: int, seed: int) -> torch.Tensor:
    env = MeetingRoomVector(count, n_buildings=1, n_floors=4)
    obs = [torch.as_tensor(env.reset(seed=seed)[0])]
    generator = torch.Generator().manual_seed(seed)
    for _ in range(10):
        actions = torch.randint(6, (count,), generator=generator).numpy()
        obs.append(torch.as_tensor(env.step(actions)[0]))
    return torch.cat(obs)


@pytest.mark.parametrize("name", ["meetingroom.pl", "meetingroom_flat.pl"])
def test_head_values_are_the_soft_or_of_their_derivations(name: str) -> None:
    program = compile_file(str(ROOT / "rules" / name))
    rows = observations(8, seed=4)
    with torch.no_grad():
        values = program(rows)
    derived = list(
        range(
            2
            + sum(
                program.atoms.count(p)
                for p in program.program.functions
                if p in program.atoms.offsets
            ),
            program.atoms.size,
        )
    )
    for b in range(rows.shape[0]):
        for explanation, atom in zip(explain(program, values[b], derived), derived, strict=True):
            terms = [d.value for d in explanation.derivations]
            expected = min(
                program.gamma * math.log1p(sum(math.expm1(t / program.gamma) for t in terms)), 1.0
            )
            assert explanation.value == pytest.approx(expected, abs=1e-5), explanation.atom
            assert float(values[b, atom]) == pytest.approx(explanation.value)


def test_explanation_text_matches_golden() -> None:
    program = compile_file(str(ROOT / "rules" / "meetingroom.pl"), default_weight=0.9)
    values = program(observations(1, seed=1)[:1])[0]
    atoms = [
        a
        for head in ("to_target", "to_elevator", "switch_floor")
        for a in program.atoms.atoms_of(head)
    ]
    text = "\n".join(line for e in explain(program, values, atoms) for line in e.lines()) + "\n"
    path = GOLDEN / "meetingroom_explanation.txt"
    if os.environ.get("NUDGE_BLESS"):
        path.write_text(text, encoding="utf-8")
    assert text == path.read_text(encoding="utf-8")


def only_rules(checked, kept: list[bool]):
    program = checked.program
    rules = iter(kept)
    clauses = tuple(c for c in program.clauses if not isinstance(c, ast.Rule) or next(rules))
    return replace(checked, program=replace(program, clauses=clauses))


@settings(max_examples=200, deadline=None, suppress_health_check=list(HealthCheck))
@given(random_programs(), st.randoms(use_true_random=False))
def test_crisp_reading_is_the_least_model_of_the_kept_rules(program: RandomProgram, rng) -> None:
    checked = program.check()
    compiled = TensorProgram(lower(checked), CompileOptions())
    columns = len(program.valuation_atoms())
    rows = torch.tensor([[rng.random() for _ in range(columns)] for _ in range(3)])
    kept = [rng.random() < 0.7 for _ in checked.program.rules]
    initial = compiled.initial_values(rows)
    values = crisp_values(compiled, initial, torch.tensor(kept, dtype=torch.bool))
    names = compiled.atom_names()
    reference = only_rules(checked, kept)
    for b in range(rows.shape[0]):
        facts = {
            name
            for name, v in zip(program.valuation_atoms(), rows[b].tolist(), strict=True)
            if v > 0.5
        }
        model = least_model(reference, facts) & set(names)  # unread valuations have no atoms
        assert {names[i] for i in range(2, len(names)) if values[b, i] > 0.5} == model


def test_firing_weights_take_the_strongest_firing_rule() -> None:
    program = compile_file(str(ROOT / "rules" / "meetingroom.pl"))
    with torch.no_grad():
        program.rule_logits.copy_(torch.logit(torch.tensor([0.9, 0.3, 0.6, 0.8])))
    kept = torch.tensor([True, True, True, False])
    initial = torch.zeros(1, program.atoms.size)
    initial[0, 1] = 1.0  # TRUE
    for name in ("below_target", "in_elevator", "not_on_target_floor"):
        initial[0, program.atoms.atoms_of(name)[0]] = 0.8
    values = crisp_values(program, initial, kept)
    heads = [program.atoms.atoms_of(h)[0] for h in ("to_target", "to_elevator", "switch_floor")]
    scores = firing_weights(program, values, kept, heads)
    torch.testing.assert_close(scores, torch.tensor([[0.0, 0.3, 0.0]]))  # switch_floor pruned


def test_shown_literal_values_multiply_to_the_derivation() -> None:
    """Each body literal shows what the rule multiplies: under `not`, 1 − the atom's value."""
    program = compile_file(str(ROOT / "rules" / "keydoor.pl"))
    obs = torch.zeros(2, 19)
    obs[1, 8] = 1.0  # has the key
    values = program(obs)
    atoms = [a for head in ("get_key", "open_door") for a in program.atoms.atoms_of(head)]
    negated = 0
    for b in range(2):
        for explanation in explain(program, values[b], atoms):
            for d in explanation.derivations:
                product = math.prod(body.literal_value for body in d.body)
                assert d.value == pytest.approx(d.weight * product, abs=1e-6)
                negated += sum(body.negated for body in d.body)
                for body in d.body:
                    assert str(body).endswith(f"{body.literal_value:.2f}")
    assert negated > 0
