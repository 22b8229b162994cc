"""The default semantics against clingo's answer sets on random stratified programs."""

from __future__ import annotations

import random
from collections import Counter

import pytest
import torch
from oracle import agreement, compile_oracle_program, generate, random_rows

from nudge_dsl import ast
from nudge_dsl.graphs import strongly_connected_components
from nudge_dsl.parser import parse_text

PROGRAMS = 300
BATCH = 4


@pytest.mark.parametrize("block", range(10))
def test_random_programs_match_the_answer_set(block: int) -> None:
    for seed in range(block * PROGRAMS // 10, (block + 1) * PROGRAMS // 10):
        rng = random.Random(seed)
        program = generate(rng)
        result = agreement(program, random_rows(program, rng, BATCH))
        assert not result.mismatches, (seed, program.text, result.mismatches[:5])


def test_the_generator_reaches_what_the_issue_asks_for() -> None:
    programs = [generate(random.Random(seed)) for seed in range(PROGRAMS)]
    assert max(len(c) for p in programs for c in p.types.values()) == 8
    counts = {"recursive": 0, "mutual": 0, "negated derived": 0, "constant in head": 0}
    for p in programs:
        rules = parse_text(p.text).program.of_kind(ast.Rule)
        edges: dict[str, set[str]] = {}
        for rule in rules:
            edges.setdefault(rule.head.predicate, set()).update(
                lit.atom.predicate for lit in rule.body if lit.atom.predicate.startswith("d")
            )
            counts["negated derived"] += any(
                lit.negated and lit.atom.predicate.startswith("d") for lit in rule.body
            )
            counts["constant in head"] += any(isinstance(a, ast.Constant) for a in rule.head.args)
        component = strongly_connected_components(edges)
        sizes = Counter(component.values())
        counts["recursive"] += any(h in edges[h] for h in edges) or max(sizes.values()) > 1
        counts["mutual"] += max(sizes.values()) > 1
    assert all(count >= 30 for count in counts.values()), counts


def test_batch_rows_are_independent() -> None:
    for seed in range(30):
        rng = random.Random(seed)
        program = generate(rng)
        compiled = compile_oracle_program(program)
        rows = random_rows(program, rng, 6)
        with torch.no_grad():
            together = compiled(rows)
            alone = torch.cat([compiled(rows[b : b + 1]) for b in range(len(rows))])
        assert torch.equal(together, alone), program.text
