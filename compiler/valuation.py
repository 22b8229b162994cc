"""Stage 4, valuation: each valuation function is called once per forward with all of
its groundings stacked, and (in debug mode) its result is checked."""

from __future__ import annotations

import inspect
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch

from nudge_dsl.bindings import FILE_MODULE_PREFIX
from nudge_dsl.errors import UserError

from .grounding import AtomTable
from .ir import Predicate, TypedProgram


class ValuationError(UserError, ValueError):
    """A valuation function returned something unusable; the message says what and where."""


@dataclass(frozen=True)
class ValuationCall:
    predicate: Predicate
    function: Callable
    arguments: tuple[np.ndarray, ...]  # constant indices per argument, one per grounding
    groundings: int
    location: str
    names: tuple[tuple[str, ...], ...] | None = None  # per argument, its type's constants

    def describe(self) -> str:
        name = getattr(self.function, "__qualname__", repr(self.function))
        module = getattr(self.function, "__module__", None) or "?"
        code = getattr(self.function, "__code__", None)
        if module.startswith(FILE_MODULE_PREFIX) and code is not None:
            module = Path(code.co_filename).name  # a file the rule file binds: name the file
        return f"{self.location}: valuation `{self.predicate.indicator}` ({module}:{name})"


def plan_valuations(program: TypedProgram, atoms: AtomTable) -> list[ValuationCall]:
    """The calls of the valuations some rule reads, over the atom table's groundings."""
    return [
        valuation_call(program, predicate, atoms.shapes[predicate.name])
        for predicate in program.of_kind("valuation")
        if predicate.name in atoms.offsets  # no rule reads the rest
    ]


def valuation_call(program: TypedProgram, predicate: Predicate, shape: tuple) -> ValuationCall:
    """The call of one valuation over every grounding of `shape` (its types' sizes)."""
    grid = np.indices(shape, dtype=np.int64).reshape(len(shape), -1) if shape else ()
    count = int(np.prod(shape)) if shape else 1
    location = f"{program.source.name}:{predicate.span.line}:{predicate.span.column}"
    function = program.functions[predicate.name]
    names = tuple(program.types[t] for t in predicate.arg_types)
    return ValuationCall(
        predicate, function, tuple(grid), count, location, names if takes_names(function) else None
    )


def takes_names(function: Callable) -> bool:
    """Whether the function asks for its arguments' constant names (`*, names`)."""
    try:
        parameter = inspect.signature(function).parameters.get("names")
    except (TypeError, ValueError):
        return False
    return parameter is not None and parameter.kind is parameter.KEYWORD_ONLY


def evaluate(
    call: ValuationCall,
    obs: torch.Tensor,
    arguments: tuple[torch.Tensor, ...],
    dtype: torch.dtype,
    debug: bool,
    boolean_truth: tuple[float, float],
) -> torch.Tensor:
    """The (B, K) truth values of one valuation predicate's K groundings."""
    batch = obs.shape[0]
    try:
        if call.names is None:
            result = call.function(obs, *arguments)
        else:
            result = call.function(obs, *arguments, names=call.names)
    except UserError:
        raise
    except Exception as error:  # a user's function failed: say which, where and why
        raise ValuationError(f"{call.describe()} raised {type(error).__name__}: {error}") from error
    if not isinstance(result, torch.Tensor):
        raise ValuationError(f"{call.describe()} returned {type(result).__name__}, not a tensor")
    if result.dtype == torch.bool:
        high, low = boolean_truth
        result = torch.where(result, high, low)
    if result.shape == (batch,) and call.groundings == 1:
        result = result.unsqueeze(1)
    if result.shape != (batch, call.groundings):
        expected = f"({batch}, {call.groundings})" + (
            f" or ({batch},)" if call.groundings == 1 else ""
        )
        raise ValuationError(
            f"{call.describe()} returned shape {tuple(result.shape)}, expected {expected}: "
            "one value per batch element and grounding"
        )
    result = result.to(dtype)
    if debug:
        _check_values(call, result)
    return result


ROUNDING = 1e-6  # how far float error may take a valuation past 0 or 1


def check_range(
    calls: list[ValuationCall], blocks: list[torch.Tensor], together: torch.Tensor
) -> bool:
    """Raise if any valuation value is NaN or outside [0, 1] by more than float error,
    naming the valuation; return whether some value is past 0 or 1 by float error.

    One reduction and one read over all valuation atoms: the soft-or of a negative
    value is NaN, so an out-of-range valuation must not pass silently.
    """
    if together.numel() == 0:
        return False
    low, high = (float(bound) for bound in torch.aminmax(together.detach()))
    if low >= -ROUNDING and high <= 1.0 + ROUNDING:  # False for NaN too
        return low < 0.0 or high > 1.0
    for call, block in zip(calls, blocks, strict=True):
        _check_values(call, block.detach())
    raise AssertionError("a valuation block is out of range, but none was found")


def _check_values(call: ValuationCall, values: torch.Tensor) -> None:
    if torch.isnan(values).any():
        rows = torch.isnan(values).any(dim=1).nonzero().flatten()[:5].tolist()
        raise ValuationError(f"{call.describe()} returned NaN (batch rows {rows})")
    low, high = values.min().item(), values.max().item()
    if low < -ROUNDING or high > 1.0 + ROUNDING:
        raise ValuationError(
            f"{call.describe()} returned values in [{low:.9g}, {high:.9g}], outside [0, 1]; "
            "truth values must be probabilities"
        )
