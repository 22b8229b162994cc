"""The compiler (installed as `nudge_dsl.compiler`): a checked rule program becomes a
sparse differentiable tensor program. Stages, one module each: `ir` (typed IR),
`grounding`, `tensorize`, `valuation`, `reasoner` (forward chaining) and `cost`."""

from .cost import CostReport, MemoryBudgetError, estimate, parse_size
from .ir import CompileError, TypedProgram, lower, lower_file
from .reasoner import CompileOptions, TensorProgram, compile_file, compile_program
from .valuation import ValuationError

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
