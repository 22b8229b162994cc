"""Stage 7, the cost report: what a program will cost, counted before anything is allocated.

Counts come from the typed IR by arithmetic over domain sizes, layer by layer as
`tensorize` will lay them out: index bytes are exact, and
activation floats approximate what autograd keeps per batch element in a forward.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

from nudge_dsl.errors import UserError

from .grounding import (
    AtomTable,
    distinct_head_atoms,
    group_literals,
    head_assignments,
    instance_heads,
)
from .ir import Rule, TypedProgram
from .semantics import NSFR_STEPS
from .tensorize import plan_layers

INDEX_BYTES = 8  # int64
RUNTIME_BYTES = 16 * 2**20  # what compiling and a first backward keep whatever the program
FLOAT_BYTES = 4  # float32
_UNITS = {"": 1, "k": 2**10, "m": 2**20, "g": 2**30, "t": 2**40}


class MemoryBudgetError(UserError, ValueError):
    """The program would need more memory than `--max-memory` allows."""


@dataclass(frozen=True)
class RuleCost:
    rule: Rule
    instances: int
    rows: int
    index_bytes: int
    activation_floats: int


@dataclass(frozen=True)
class CostReport:
    source: str
    semantics: str
    atoms: int
    valuation_atoms: int
    layers: int
    rules: tuple[RuleCost, ...]
    index_bytes: int
    activation_bytes: int  # per batch element

    def total_bytes(self, batch_size: int) -> int:
        return RUNTIME_BYTES + self.index_bytes + batch_size * self.activation_bytes

    def most_expensive(self, count: int = 3) -> list[RuleCost]:
        key = lambda cost: cost.index_bytes + cost.activation_floats * FLOAT_BYTES  # noqa: E731
        return sorted(self.rules, key=key, reverse=True)[:count]


def estimate(program: TypedProgram, semantics: str = "default", recursion_steps=None) -> CostReport:
    """What `compile_program(program, semantics=...)` will allocate, counted in advance.

    Activations are the floats one batch element keeps through a forward and its
    backward; a recursive layer counts at its cap of passes (an upper bound).
    """
    atoms = AtomTable.build(program)
    valuations = [p for p in program.of_kind("valuation") if p.name in atoms.offsets]
    index = sum(atoms.count(p.name) * p.arity * INDEX_BYTES for p in valuations)
    # V0, its valuation blocks, and V0's gradient (valuations may be neural)
    activation = 2 * atoms.size + sum(atoms.count(p.name) for p in valuations)
    if semantics == "default":
        costs, layer_index, layer_floats = _default_costs(program, atoms, recursion_steps)
        layers = len(plan_layers(program, recursion_steps))
    else:
        costs, layer_index, layer_floats = _nsfr_costs(program, atoms)
        layers = 1  # NSFR applies every clause to the same V in each step
    costs.sort(key=lambda cost: cost.rule.index)
    return CostReport(
        program.source.name,
        semantics,
        atoms.size,
        sum(atoms.count(p.name) for p in valuations),
        layers,
        tuple(costs),
        index + layer_index,
        (activation + layer_floats) * FLOAT_BYTES,
    )


def _default_costs(program: TypedProgram, atoms: AtomTable, recursion_steps):
    costs: list[RuleCost] = []
    index = floats_total = 0
    for plan in plan_layers(program, recursion_steps):
        shapes = {rule.index: group_literals(rule, program) for rule in plan.rules}
        width = max((len(g.literals) for s in shapes.values() for g in s), default=1) or 1
        depth = max((len(s) for s in shapes.values()), default=1) or 1
        negation = any(lit.negated for rule in plan.rules for lit in rule.body)
        single_row = all(g.rows_per_instance == 1 for s in shapes.values() for g in s)
        # per instance: its groups, rule and slot (and a carried slot); then each head atom
        per_instance = depth + (3 if plan.recursive else 2)
        heads = distinct_head_atoms(plan.rules, program, atoms)
        index += heads * INDEX_BYTES * (2 if plan.recursive else 1)
        # per pass: the negated copy and the new values, and the values' gradient
        per_pass = (2 * atoms.size if negation else 0) + 2 * atoms.size
        for rule in plan.rules:
            instances = head_assignments(rule, program)
            groups = instances * len(shapes[rule.index])
            rows = sum(instances * g.rows_per_instance for g in shapes[rule.index])
            rule_index = rows * (width + 1) + instances * per_instance
            floats = rows * (width + 1) + instances * (depth + 7) + groups
            if plan.recursive:  # the carried heads, the kept rows and the change
                floats += 4 * instances
            if not single_row:  # the segment soft-or's passing terms, and its gradient
                floats += 2 * rows + 4 * groups
            costs.append(
                RuleCost(rule, instances, rows, rule_index * INDEX_BYTES, floats * plan.repeats)
            )
            index += rule_index * INDEX_BYTES
            floats_total += floats * plan.repeats
        floats_total += per_pass * plan.repeats
    return costs, index, floats_total


def _nsfr_costs(program: TypedProgram, atoms: AtomTable):
    """NSFR's own tensors: joint substitutions per clause, each instance's share in every
    head's mixture, and a (heads, G) table per chaining step."""

    shapes = {rule.index: group_literals(rule, program, False) for rule in program.rules}
    width = max((len(g.literals) for s in shapes.values() for g in s), default=1) or 1
    heads = len({rule.head.predicate for rule in program.rules})
    negation = any(lit.negated for rule in program.rules for lit in rule.body)
    costs: list[RuleCost] = []
    index = len(program.rules) * 8  # the float64 substitution count of each clause
    index += distinct_head_atoms(program.rules, program, atoms, True) * INDEX_BYTES
    for rule in program.rules:
        instances = len(instance_heads(rule, program, atoms, distinct_arguments=True))
        groups = instances * len(shapes[rule.index])
        rows = sum(instances * g.rows_per_instance for g in shapes[rule.index])
        rule_index = rows * (width + 1) + instances * 3
        floats = rows * (width + 7) + 6 * groups + instances * (6 + heads)
        costs.append(RuleCost(rule, instances, rows, rule_index * INDEX_BYTES, floats * NSFR_STEPS))
        index += rule_index * INDEX_BYTES
    # per step, live at the peak: two (heads, G) tables (saved for the backward, then
    # their gradients) and V's soft-or with its gradients (measured: nsfr_memory.py)
    per_step = 2 * heads * atoms.size + 4 * atoms.size + (2 * atoms.size if negation else 0)
    floats = sum(c.activation_floats for c in costs) + per_step * NSFR_STEPS
    return costs, index, floats


def check_budget(report: CostReport, max_memory: int, batch_size: int) -> None:
    """Refuse a program whose estimated memory exceeds `max_memory` bytes."""
    needed = report.total_bytes(batch_size)
    if needed <= max_memory:
        return
    lines = [
        f"{report.source}: the compiled program needs about {format_bytes(needed)} at batch "
        f"size {batch_size}, over the budget of {format_bytes(max_memory)}. "
        "The most expensive rules:"
    ]
    for cost in report.most_expensive():
        span = cost.rule.span
        share = cost.index_bytes + batch_size * cost.activation_floats * FLOAT_BYTES
        lines.append(
            f"  {report.source}:{span.line}:{span.column}: {_one_line(cost.rule.text)}  "
            f"({cost.rows:,} row{'s' if cost.rows != 1 else ''}, {format_bytes(share)})"
        )
    lines.append(
        "Shrink the types these rules range over, replace a body-only variable by a "
        "constant, or split a join into separate rules; or raise --max-memory."
    )
    raise MemoryBudgetError("\n".join(lines))


def parse_size(text: str) -> int:
    """Bytes in `512MB`, `2GiB`, `1.5G` or `1000000` (K, M, G and T are powers of 1024)."""
    match = re.fullmatch(r"\s*(\d+(?:\.\d+)?)\s*([kmgt]?)(i?b)?\s*", text, re.IGNORECASE)
    if match is None:
        raise ValueError(f"`{text}` is not a size; write e.g. `512MB` or `2GiB`")
    return int(float(match.group(1)) * _UNITS[match.group(2).lower()])


def format_bytes(count: float) -> str:
    for unit in ("B", "KiB", "MiB", "GiB", "TiB"):
        if count < 1024 or unit == "TiB":
            return f"{count:.0f} {unit}" if unit == "B" else f"{count:.1f} {unit}"
        count /= 1024
    raise AssertionError


def _one_line(text: str) -> str:
    """A rule as the formatter may have spread it over lines, on one line."""
    return " ".join(text.split())


def render(report: CostReport, batch_size: int) -> str:
    """The cost report as fixed-width text."""
    texts = [_one_line(c.rule.text) for c in report.rules]
    width = min(max((len(text) for text in texts), default=10), 56)
    columns = ("line", 5), ("instances", 9), ("rows", 9), ("index", 10), ("floats/sample", 13)
    header = f"{'rule':<{width}}" + "".join(f"  {name:>{size}}" for name, size in columns)
    lines = [
        f"cost of {report.source} ({report.semantics} semantics), before compiling",
        f"atoms: {report.atoms:,} ({report.valuation_atoms:,} from valuations), "
        f"layers: {report.layers}, rules: {len(report.rules)}",
        "",
        header,
        "-" * len(header),
    ]
    for cost, text in zip(report.rules, texts, strict=True):
        text = text if len(text) <= width else text[: width - 3] + "..."
        lines.append(
            f"{text:<{width}}  {cost.rule.span.line:>5}  {cost.instances:>9,}  {cost.rows:>9,}  "
            f"{format_bytes(cost.index_bytes):>10}  {cost.activation_floats:>13,}"
        )
    total_rows = sum(c.rows for c in report.rules)
    total_instances = sum(c.instances for c in report.rules)
    lines += [
        "-" * len(header),
        f"{'total':<{width}}  {'':>5}  {total_instances:>9,}  {total_rows:>9,}  "
        f"{format_bytes(report.index_bytes):>10}  {report.activation_bytes // FLOAT_BYTES:>13,}",
        "",
        f"index memory: {format_bytes(report.index_bytes)}",
        f"activations:  {format_bytes(report.activation_bytes)} per batch element, "
        f"{format_bytes(report.activation_bytes * batch_size)} at batch size {batch_size}",
        f"runtime:      {format_bytes(RUNTIME_BYTES)} (compiler and autograd, any program)",
        f"estimated total at batch size {batch_size}: "
        f"{format_bytes(report.total_bytes(batch_size))}",
    ]
    return "\n".join(lines)


def dense_nsfr_bytes(program: TypedProgram, batch_size: int) -> tuple[int, int]:
    """Index and activation bytes of NSFR's dense (C, G, S, L) encoding, for comparison."""
    atoms = AtomTable.build(program)
    substitutions = max(
        (
            math.prod(g.rows_per_instance for g in group_literals(rule, program, False))
            for rule in program.rules
        ),
        default=1,
    )
    length = max((max(len(rule.body), 1) for rule in program.rules), default=1)
    entries = len(program.rules) * atoms.size * substitutions * length
    return entries * INDEX_BYTES, batch_size * entries * FLOAT_BYTES
