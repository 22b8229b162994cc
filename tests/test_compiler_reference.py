"""The compiled program against the reference least model, on crisp valuations."""

from __future__ import annotations

from pathlib import Path

import pytest
import torch
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from nudge_dsl.checks import check_source
from nudge_dsl.compiler.ir import lower
from nudge_dsl.compiler.reasoner import CompileOptions, TensorProgram
from nudge_dsl.source import SourceFile
from random_programs import RandomProgram, random_programs
from reference import least_model

ROOT = Path(__file__).resolve().parent.parent
PROGRAMS = 1_000


def crisp_agreement(program: RandomProgram, text: str, rows: torch.Tensor) -> None:
    checked = program.check(text)
    assert checked.ok, [d.render() for d in checked.errors]
    compiled = TensorProgram(lower(checked), CompileOptions(default_weight=1.0))
    values = compiled(rows)
    names = compiled.atom_names()
    facts_columns = program.valuation_atoms()
    for b in range(rows.shape[0]):
        facts = {name for name, v in zip(facts_columns, rows[b].tolist(), strict=True) if v}
        model = least_model(checked, facts)
        for i, name in enumerate(names[2:], start=2):
            assert (values[b, i].item() > 0.5) == (name in model), (text, name, values[b, i])


@settings(max_examples=PROGRAMS, deadline=None, suppress_health_check=list(HealthCheck))
@given(random_programs(), st.randoms(use_true_random=False))
def test_random_programs_match_the_least_model(program: RandomProgram, rng) -> None:
    columns = len(program.valuation_atoms())
    rows = torch.tensor([[rng.random() < 0.5 for _ in range(columns)] for _ in range(3)]).float()
    crisp_agreement(program, program.text, rows)


@pytest.mark.parametrize("name", ["meetingroom.pl", "meetingroom_flat.pl"])
def test_shipped_rules_match_the_least_model(name: str) -> None:
    checked = check_source(SourceFile.read(ROOT / "rules" / name))
    compiled = TensorProgram(lower(checked), CompileOptions(default_weight=1.0))
    generator = torch.Generator().manual_seed(0)
    obs = torch.randint(-1, 2, (64, 58), generator=generator).float()
    obs[:, 9:] = torch.randint(0, 2, (64, 49), generator=generator).float()
    values = compiled(obs)
    names = compiled.atom_names()
    valuation_atoms = [
        i for i, n in enumerate(names) if n.split("(")[0] in checked.symbols.functions
    ]
    for b in range(obs.shape[0]):
        facts = {names[i] for i in valuation_atoms if values[b, i] > 0.5}
        model = least_model(checked, facts)
        derived = [i for i in range(2, len(names)) if i not in valuation_atoms]
        assert {names[i] for i in derived if values[b, i] > 0.5} == model - facts
