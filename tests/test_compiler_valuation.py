"""Valuation calls: one per predicate per forward, and located errors in debug mode."""

from __future__ import annotations

import pytest
import torch

from nudge_dsl.checks import check_source
from nudge_dsl.compiler import CompileOptions, TensorProgram, ValuationError, lower
from nudge_dsl.source import SourceFile

TEXT = ":- type e = [e1, e2, e3].\n:- valuation near(e).\nrun(X) :- near(X).\nwary :- near(_).\n"


def program(function, debug: bool = True) -> TensorProgram:
    checked = check_source(SourceFile("world.pl", TEXT), valuations={"near": function})
    return TensorProgram(lower(checked), CompileOptions(debug=debug))


def test_each_valuation_is_called_once_with_all_groundings_stacked() -> None:
    calls = []

    def near(obs, enemy):
        calls.append(enemy.tolist())
        return obs[:, enemy]

    values = program(near)(torch.tensor([[0.0, 1.0, 0.0]]))
    assert calls == [[0, 1, 2]]
    assert values.shape == (1, 2 + 3 + 3 + 1)


@pytest.mark.parametrize(
    "result, message",
    [
        (lambda obs, e: obs[:, 0], "returned shape (2,), expected (2, 3)"),
        (lambda obs, e: obs[:, e] * float("nan"), "returned NaN (batch rows [0, 1])"),
        (lambda obs, e: obs[:, e] * 0 + torch.tensor([1.0, 1.5, 2.0]), "values in [1, 2], outside"),
        (lambda obs, e: [0.5], "returned list, not a tensor"),
    ],
)
def test_debug_mode_names_the_predicate_and_its_declaration(result, message) -> None:
    with pytest.raises(ValuationError) as raised:
        program(result)(torch.rand(2, 3))
    assert str(raised.value).startswith("world.pl:2:14: valuation `near/1` (")
    assert message in str(raised.value)


def test_range_is_not_checked_outside_debug_mode() -> None:
    values = program(lambda obs, e: obs[:, e] + 1, debug=False)(torch.zeros(1, 3))
    assert values[0, 2:5].tolist() == [1.0, 1.0, 1.0]


def test_boolean_results_become_truth_values() -> None:
    values = program(lambda obs, e: obs[:, e] > 0.5)(torch.tensor([[0.9, 0.1, 0.7]]))
    assert values[0, 2:5].tolist() == [1.0, 0.0, 1.0]
