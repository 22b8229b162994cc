"""Type inference over derived predicates: the worklist agrees with a plain fixpoint, and a
long chain written top-down checks in linear time."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from hypothesis import assume, given, settings
from hypothesis import strategies as st

from nudge_dsl.checks import check_source
from nudge_dsl.parser import parse_text
from nudge_dsl.source import SourceFile
from nudge_dsl.type_inference import infer_derived_types

ROOT = Path(__file__).resolve().parent.parent
HEADER = (
    ":- env meetingroom with n_buildings = 1, n_floors = 4.\n:- type agent = [agent].\n"
    ":- valuation on_target_floor(agent).\n"
)
TWO_TYPES = HEADER + ":- type floor = [f0, f1].\n:- valuation on_floor(agent, floor).\n"
SUPPLIED = {"on_floor": lambda obs, agent, floor: obs[:, 0]}


def fixpoint(rules, known, derived, constant_types):
    """The reference: sweep every rule until nothing changes (quadratic, but plainly right)."""
    types = {name: list(arguments) for name, arguments in known.items()}
    changed = True
    while changed:
        changed = False
        for rule in rules:
            if rule.head.predicate not in derived:
                continue
            found: dict[str, str] = {}
            for literal in rule.body:
                arguments = types.get(literal.atom.predicate)
                if arguments is None or len(arguments) != literal.atom.arity:
                    continue
                for term, type_name in zip(literal.atom.args, arguments, strict=True):
                    if hasattr(term, "is_anonymous") and not term.is_anonymous and type_name:
                        found.setdefault(term.name, type_name)
            settled = types[rule.head.predicate]
            for position, term in enumerate(rule.head.args[: len(settled)]):
                inferred = (
                    constant_types.get(term.name)
                    if not hasattr(term, "is_anonymous")
                    else found.get(term.name)
                )
                if settled[position] is None and inferred is not None:
                    settled[position] = inferred
                    changed = True
    return {name: tuple(types[name]) for name in derived}


@st.composite
def derived_programs(draw) -> str:
    """Chains and trees of derived predicates over two typed valuations, in any order."""
    count = draw(st.integers(1, 8))
    rules = []
    for index in range(count):
        later = [f"d{j}(X, Y)" for j in range(index + 1, count)]
        sources = [*later, "on_floor(X, Y)", "on_target_floor(X)", "d0(Y, X)"]
        body = draw(st.lists(st.sampled_from(sources), min_size=1, max_size=3))
        rules.append(f"d{index}(X, Y) :- {', '.join(body)}.")
    return TWO_TYPES + "\n".join(draw(st.permutations(rules))) + "\n"


@settings(max_examples=150, deadline=None)
@given(derived_programs())
def test_the_worklist_agrees_with_the_fixpoint_on_accepted_programs(text: str) -> None:
    accepted = check_source(SourceFile("random.pl", text), valuations=SUPPLIED).ok
    assume(accepted)  # with a type clash the order of visits decides, and the checker refuses
    program = parse_text(text).program
    declared = {"on_target_floor": ("agent",), "on_floor": ("agent", "floor")}
    derived = frozenset(rule.head.predicate for rule in program.rules)
    known = declared | {name: (None, None) for name in derived}
    constants = {"agent": "agent", "f0": "floor", "f1": "floor"}
    assert infer_derived_types(program.rules, known, derived, constants) == fixpoint(
        program.rules, known, derived, constants
    )


def test_a_top_down_chain_gets_its_types() -> None:
    chain = (
        "".join(f"p{i}(X) :- p{i + 1}(X).\n" for i in range(50)) + "p50(X) :- on_target_floor(X).\n"
    )
    result = check_source(SourceFile("chain.pl", HEADER + chain))
    assert result.ok and result.symbols.predicates["p0"].arg_types == ("agent",)


def test_a_20000_rule_chain_checks_in_linear_time(tmp_path: Path) -> None:
    """Sweeping every rule per change took 528 s at 16,000 rules; linear work takes seconds."""
    n = 20_000
    chain = "".join(f"p{i}(X) :- p{i + 1}(X).\n" for i in range(n))
    path = tmp_path / "chain.pl"
    path.write_text(HEADER + chain + f"p{n}(X) :- on_target_floor(X).\n")
    completed = subprocess.run(
        [sys.executable, "-m", "nudge_dsl.cli", "check", str(path)],
        capture_output=True,
        text=True,
        timeout=90,  # generous for a loaded CI machine; benchmarks/check_speed.py times it
        check=False,
    )
    assert completed.returncode == 0, completed.stdout + completed.stderr
