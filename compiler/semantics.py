"""What a compiled program means, without torch: the semantics it can follow and the
options of a compilation, read by the reasoner (which runs them) and by the cost model
(which sizes them)."""

from __future__ import annotations

from dataclasses import dataclass

SEMANTICS = ("default", "nsfr")
NSFR_STEPS = 2  # NSFR's forward: a fixed number of passes over every rule


@dataclass(frozen=True)
class CompileOptions:
    semantics: str = "default"
    gamma: float = 0.01
    recursion_steps: int | None = None  # the most passes of a recursive layer
    fixpoint_tolerance: float = 1e-6  # a recursive layer stops once no head moves more
    default_weight: float = 0.5
    debug: bool = False
    seed: int = 0


DEFAULT = CompileOptions()
