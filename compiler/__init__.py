"""The compiler (installed as `nudge_dsl.compiler`): a checked rule program becomes a
sparse differentiable tensor program. Stages, one module each: `ir` (typed IR),
`semantics` (compile options, torch-free), `grounding`, `tensorize`, `valuation`,
`reasoner` (forward chaining) and `cost`.

Names load on first use (PEP 562), so reading the typed IR never imports torch.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

_HOMES = {
    "CostReport": "cost",
    "MemoryBudgetError": "cost",
    "estimate": "cost",
    "parse_size": "cost",
    "CompileError": "ir",
    "TypedProgram": "ir",
    "lower": "ir",
    "lower_file": "ir",
    "CompileOptions": "semantics",
    "TensorProgram": "reasoner",
    "compile_file": "reasoner",
    "compile_program": "reasoner",
    "ValuationError": "valuation",
}

__all__ = [
    "CompileError",
    "CompileOptions",
    "CostReport",
    "MemoryBudgetError",
    "TensorProgram",
    "TypedProgram",
    "ValuationError",
    "compile_file",
    "compile_program",
    "estimate",
    "lower",
    "lower_file",
    "parse_size",
]

if TYPE_CHECKING:
    from .cost import CostReport, MemoryBudgetError, estimate, parse_size
    from .ir import CompileError, TypedProgram, lower, lower_file
    from .reasoner import TensorProgram, compile_file, compile_program
    from .semantics import CompileOptions
    from .valuation import ValuationError


def __getattr__(name: str):
    home = _HOMES.get(name)
    if home is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{home}", __name__), name)
    globals()[name] = value  # later lookups skip this hook
    return value
