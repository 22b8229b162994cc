"""Stage 5, forward chaining: the compiled program as a `torch.nn.Module`.

`TensorProgram(obs)` returns the truth value of every ground atom, shape (B, G). Each
layer gathers body atoms, multiplies them (soft-and), soft-ors rows within a group,
multiplies groups and the rule weight, and soft-ors instances into their head atom. The
soft-or is γ·log(1 + Σ(e^{x/γ} − 1)) per sample, by segment reductions: exactly 0 on
zeros and exact on crisp inputs. A recursive component's layer repeats until its heads
stop changing (per batch row, so rows stay independent), at most `recursion_steps`.

Rule weights (default semantics): one learnable logit per rule, weight = sigmoid(logit),
initialised from the rule's `w ::` or `default_weight`. A rule instance's value is
weight × Π group values. Negation is `1 - v`. Every soft-or result is clamped to at most
1, as several rows near 1 exceed it by up to γ·ln k.

`semantics="nsfr"` reproduces NSFR instead: W of shape (heads × rules) from N(0, 1),
each row softmaxed over all rules, clause values soft-or'ed (γ·logsumexp) over each
rule's joint substitutions, rows combined by soft-or and `V ← softor(V, r(V))` twice,
without NSFR's batch-coupled rescale. NSFR's dense (C, G, S, L) tensor pads body
positions with TRUE and missing substitutions with FALSE rows, and those pads read
V[TRUE] and V[FALSE], which drift from 1 and 0 after the first step; the sparse form adds
the same padding terms analytically, so the numbers agree without the dense tensor.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping

import numpy as np
import torch
from torch import nn

from .cost import check_budget, estimate, format_bytes
from .grounding import FALSE, TRUE, AtomNames, AtomTable, ground_rule, group_literals
from .ir import TypedProgram, lower_file
from .semantics import DEFAULT, NSFR_STEPS, SEMANTICS, CompileOptions
from .tensorize import LayerBuffers, LayerPlan, plan_layers, tensorize_layer
from .valuation import ValuationCall, check_range, evaluate, plan_valuations

WEIGHT_EPSILON = 1e-8  # `1.0 ::` starts at a logit whose float32 sigmoid is exactly 1


DIRECT_GAMMA = 1 / 700  # above it, e^{x/γ} of a truth value x ≤ 1 fits in float64
EXP_FLOOR = -80.0  # exp below about -87 is a float32 denormal: slow, and adds nothing to a sum


def _segment_peak(values: torch.Tensor, index: torch.Tensor, count: int) -> torch.Tensor:
    peak = torch.full(
        (values.shape[0], count), -math.inf, dtype=values.dtype, device=values.device
    ).scatter_reduce(1, index, values, reduce="amax", include_self=True)
    return peak.detach()  # the shift cancels out of the value and the gradient


def segment_softor(values: torch.Tensor, segment: torch.Tensor, count: int, gamma: float):
    """γ·log(1 + Σ (e^{x/γ} − 1)) over each segment, per sample: (B, N) → (B, count).

    Exactly 0 on a set of zeros and exactly x on a set of zeros and one x, so crisp
    inputs give crisp outputs; at least the maximum; gradient e^{(x − value)/γ} per row.
    """
    index = segment.unsqueeze(0).expand(values.shape[0], -1)
    return _SegmentSoftOr.apply(values, index, count, gamma)


class _SegmentSoftOr(torch.autograd.Function):
    """The soft-or with a hand-written backward, which keeps only the rows and the result
    (the rows are kept for the product's backward anyway). The forward sums in float64
    where e^{1/γ} fits, else shifted by each segment's maximum."""

    @staticmethod
    def forward(ctx, values, index, count, gamma):
        if gamma >= DIRECT_GAMMA:  # e^{1/γ} fits in float64: no shift needed
            wide = (values.double() / gamma).expm1_()
            total = wide.new_zeros(values.shape[0], count).scatter_add_(1, index, wide)
            result = total.log1p_().mul_(gamma).to(values.dtype)
            ctx.save_for_backward(values, index, result)
            ctx.gamma = gamma
            return result
        # shifted by the segment's maximum m: m + γ·log(Σ e^{(x−m)/γ}(1 − e^{−x/γ}) + e^{−m/γ}),
        # whose terms are all non-negative, so nothing cancels
        peak = _segment_peak(values, index, count)
        terms = (values - peak.gather(1, index)).div_(gamma).clamp_(min=EXP_FLOOR).exp_()
        terms.mul_((values / -gamma).expm1_().neg_())  # e^{(x−m)/γ}·(1 − e^{−x/γ})
        total = (peak / -gamma).clamp_(min=EXP_FLOOR).exp_().scatter_add_(1, index, terms)
        result = total.log_().mul_(gamma).add_(peak)  # m + γ·log(...): exactly m for one row
        ctx.save_for_backward(values, index, result)
        ctx.gamma = gamma
        return result

    @staticmethod
    def backward(ctx, grad):
        values, index, result = ctx.saved_tensors
        share = torch.exp(((values - result.gather(1, index)) / ctx.gamma).clamp(min=EXP_FLOOR))
        return grad.gather(1, index) * share, None, None, None


def segment_max(values: torch.Tensor, segment: torch.Tensor, count: int) -> torch.Tensor:
    """The maximum over each segment, per sample; its gradient goes to the largest rows."""
    index = segment.unsqueeze(0).expand(values.shape[0], -1)
    empty = values.new_zeros(values.shape[0], count)
    return empty.scatter_reduce(1, index, values, reduce="amax", include_self=False)


def segment_logsumexp(values: torch.Tensor, segment: torch.Tensor, count: int, gamma: float):
    """NSFR's soft-or γ·logsumexp(x/γ) over each segment, per sample: (B, N) → (B, count)."""
    index = segment.unsqueeze(0).expand(values.shape[0], -1)
    peak = _segment_peak(values, index, count)
    scaled = torch.exp(((values - peak.gather(1, index)) / gamma).clamp(min=EXP_FLOOR))
    total = torch.zeros_like(peak).scatter_add(1, index, scaled)
    return peak + gamma * torch.log(total)


def _gathered(values: torch.Tensor, index: torch.Tensor) -> torch.Tensor:
    """values[:, index] for a 2-D index, through index_select (its backward is cheaper)."""
    return values.index_select(1, index.view(-1)).view(values.shape[0], *index.shape)


class _Layer(nn.Module):
    def __init__(self, buffers: LayerBuffers) -> None:
        super().__init__()
        self.repeats = buffers.repeats
        self.recursive = buffers.recursive
        self.groups = buffers.groups
        self.single_row_groups = buffers.single_row_groups
        self.uses_negation = buffers.uses_negation
        self.rule_indices = buffers.rule_indices
        for name, array in buffers.arrays().items():
            self.register_buffer(name, torch.from_numpy(array.copy()), persistent=False)
        if buffers.recursive:  # each head's value from before the loop joins its instances
            carried = np.concatenate([buffers.instance_slot, np.arange(len(buffers.head_atoms))])
            self.register_buffer("carried_slot", torch.from_numpy(carried), persistent=False)
        # one group per instance, in order (no body-only variables, no facts)
        columns = buffers.instance_groups
        self.groups_are_instances = (
            columns.shape[1] == 1
            and buffers.groups == len(columns)  # a fact points at the padding column instead
            and np.array_equal(columns[:, 0], np.arange(len(columns)))
        )


class TensorProgram(nn.Module):
    """A compiled rule program: observations (B, ...) → atom truth values (B, G)."""

    def __init__(self, program: TypedProgram, options: CompileOptions = DEFAULT):
        super().__init__()
        if options.semantics not in SEMANTICS:
            raise ValueError(f"semantics must be one of {SEMANTICS}, not {options.semantics!r}")
        self.program = program
        self.options = options
        self.atoms = AtomTable.build(program)
        self.gamma = options.gamma
        self.debug = options.debug
        self.last_passes: tuple[int, ...] = ()  # passes per layer in the latest forward
        self.valuations: list[ValuationCall] = plan_valuations(program, self.atoms)
        for i, call in enumerate(self.valuations):
            for j, argument in enumerate(call.arguments):
                self.register_buffer(f"valuation_{i}_{j}", torch.from_numpy(argument.copy()), False)
        factorise = options.semantics == "default"
        if factorise:
            plans = plan_layers(program, options.recursion_steps)
        else:  # NSFR applies every clause to the same V in each step
            plans = [LayerPlan(program.rules, 1, False)]
        self.layers = nn.ModuleList()
        for plan in plans:
            ground = [
                ground_rule(rule, program, self.atoms, factorise, distinct_arguments=not factorise)
                for rule in plan.rules
            ]
            self.layers.append(_Layer(tensorize_layer(plan, ground, self.atoms)))
        if options.semantics == "default":
            initial = [
                rule.weight if rule.weight is not None else options.default_weight
                for rule in program.rules
            ]
            clipped = torch.tensor(initial, dtype=torch.float64).clamp(
                WEIGHT_EPSILON, 1 - WEIGHT_EPSILON
            )
            self.rule_logits = nn.Parameter(torch.logit(clipped).float())
        else:
            self._init_nsfr(options.seed)

    # --- parameters -------------------------------------------------------------------

    @property
    def rule_weights(self) -> torch.Tensor:
        """The weight of each rule in [0, 1], in rule-file order (default semantics).

        sigmoid(logit) in float64: a logit of 18.4 gives a weight that is exactly 1 in
        float32 and still a gradient (about 1e-8), where a float32 sigmoid gives 0.
        """
        return torch.sigmoid(self.rule_logits.double()).to(self.rule_logits.dtype)

    def _init_nsfr(self, seed: int) -> None:
        heads = list(dict.fromkeys(rule.head.predicate for rule in self.program.rules))
        self.nsfr_heads = tuple(heads)
        generator = torch.Generator().manual_seed(seed)
        self.nsfr_weights = nn.Parameter(
            torch.randn(len(heads), len(self.program.rules), generator=generator)
        )
        substitutions = [
            math.prod(
                shape.rows_per_instance for shape in group_literals(rule, self.program, False)
            )
            for rule in self.program.rules
        ]
        self.register_buffer(
            "nsfr_substitutions", torch.tensor(substitutions, dtype=torch.float64), False
        )

    # --- forward ----------------------------------------------------------------------

    def initial_values(self, obs: torch.Tensor) -> torch.Tensor:
        """V0: FALSE, TRUE, every valuation atom from its function, everything else 0."""
        dtype = obs.dtype if obs.is_floating_point() else torch.get_default_dtype()
        batch = obs.shape[0]
        truth = (0.99, 0.01) if self.options.semantics == "nsfr" else (1.0, 0.0)
        blocks = [
            torch.zeros(batch, 1, dtype=dtype, device=obs.device),
            torch.ones(batch, 1, dtype=dtype, device=obs.device),
        ]
        for i, call in enumerate(self.valuations):
            arguments = tuple(
                getattr(self, f"valuation_{i}_{j}") for j in range(len(call.arguments))
            )
            blocks.append(evaluate(call, obs, arguments, dtype, self.debug, truth))
        filled = sum(block.shape[1] for block in blocks)
        blocks.append(torch.zeros(batch, self.atoms.size - filled, dtype=dtype, device=obs.device))
        values = torch.cat(blocks, dim=1)
        if not self.debug:  # debug mode checked each block already
            if check_range(self.valuations, blocks[2:-1], values[:, 2:filled]):
                values = values.clamp(0.0, 1.0)  # float error only; more raised above
        elif any(bool((b < 0).any() or (b > 1).any()) for b in blocks[2:-1]):
            values = values.clamp(0.0, 1.0)
        return values

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        return self.reason(self.initial_values(obs))

    def reason(self, values: torch.Tensor) -> torch.Tensor:
        """Forward chaining from V0; V0 depends on no parameter, so callers may cache it."""
        if self.options.semantics == "nsfr":
            return self._nsfr_forward(values)
        weights = self.rule_weights.to(values.dtype)
        passes = []
        for layer in self.layers:
            if layer.recursive:
                values, count = self._fixpoint(layer, values, weights)
                passes.append(count)
            else:
                values = values.index_copy(1, layer.head_atoms, self._heads(layer, values, weights))
                passes.append(1)
        self.last_passes = tuple(passes)
        return values

    def _fixpoint(self, layer: _Layer, values: torch.Tensor, weights: torch.Tensor):
        """Repeat a recursive layer until no head atom changes by more than the tolerance.

        Each pass takes the maximum of the layer's instances and the heads' values from
        before the loop, which the component's other rules set. A batch row that has
        converged keeps its values, so a row's result does not depend on the others. On
        crisp inputs the pass count is the longest derivation plus one.
        """
        before = values.index_select(1, layer.head_atoms)
        current = before
        settled = torch.zeros(len(values), 1, dtype=torch.bool, device=values.device)
        count = 0
        while count < layer.repeats:
            count += 1
            heads = self._heads(layer, values, weights, carried=before)
            heads = torch.where(settled, current, heads)
            moved = (heads - current).abs().amax(dim=1, keepdim=True)
            settled = settled | (moved <= self.options.fixpoint_tolerance)
            values = values.index_copy(1, layer.head_atoms, heads)
            current = heads
            if bool(settled.all()):
                break
        return values, count

    def _heads(self, layer: _Layer, values: torch.Tensor, weights: torch.Tensor, carried=None):
        """(B, H): the layer's head atoms over their instances (and `carried`): a soft-or,
        or in a recursive layer the maximum (idempotent, so a cycle cannot lift itself)."""
        extended = torch.cat([values, 1 - values], dim=1) if layer.uses_negation else values
        rows = _gathered(extended, layer.row_atoms).prod(dim=-1)
        combine = segment_max if layer.recursive else self._softor
        groups = rows if layer.single_row_groups else combine(rows, layer.row_group, layer.groups)
        if not layer.groups_are_instances:
            groups = torch.cat([groups, groups.new_ones(len(groups), 1)], dim=1)  # the padding 1
            groups = _gathered(groups, layer.instance_groups).prod(dim=-1)
        instances = groups * weights[layer.instance_rule]
        slots = layer.instance_slot
        if carried is not None:
            instances = torch.cat([instances, carried], dim=1)
            slots = layer.carried_slot
        return combine(instances, slots, len(layer.head_atoms))

    def _softor(self, values: torch.Tensor, segment: torch.Tensor, count: int) -> torch.Tensor:
        return segment_softor(values, segment, count, self.gamma).clamp(max=1)

    def _nsfr_forward(self, values: torch.Tensor) -> torch.Tensor:
        (layer,) = self.layers
        if self.nsfr_substitutions.numel() == 0:  # no clauses: nothing is ever derived
            return values
        gamma = self.gamma
        mixing = torch.softmax(self.nsfr_weights.to(values.dtype), dim=1)  # (m, C)
        substitutions = self.nsfr_substitutions.to(values.dtype)  # S_c per clause
        padded_rows = substitutions.max().clamp(min=1)  # S of the dense tensor, at least a pad
        width = layer.row_atoms.shape[1]  # L of the dense tensor
        missing = torch.log(padded_rows - substitutions[layer.instance_rule])  # -inf when none
        heads = layer.head_atoms[layer.instance_slot]
        for _ in range(NSFR_STEPS):
            extended = torch.cat([values, 1 - values], dim=1) if layer.uses_negation else values
            rows = extended[:, layer.row_atoms].prod(dim=-1)
            real = segment_logsumexp(rows, layer.row_group, layer.groups, gamma)
            real = real[:, layer.instance_groups[:, 0]]  # (B, I): one group per instance
            false_row = values[:, FALSE] ** width  # a padding row of FALSE atoms
            clause = gamma * torch.logaddexp(real / gamma, missing + false_row[:, None] / gamma)
            absent = false_row + gamma * torch.log(padded_rows)  # C_c[g], g not a head of c
            offsets = mixing[:, layer.instance_rule].unsqueeze(0) * (
                clause - absent[:, None]
            ).unsqueeze(1)
            rows_by_head = absent.view(-1, 1, 1).expand(-1, mixing.shape[0], self.atoms.size)
            rows_by_head = rows_by_head.index_add(2, heads, offsets)  # (B, m, G)
            reasoned = gamma * torch.logsumexp(rows_by_head / gamma, dim=1)
            values = gamma * torch.logaddexp(values / gamma, reasoned / gamma)
        return values

    # --- reading results --------------------------------------------------------------

    def values_of(self, values: torch.Tensor, predicate: str) -> torch.Tensor:
        """The (B, K) columns of one predicate's ground atoms."""
        atoms = self.atoms.atoms_of(predicate)
        return values[:, atoms.start : atoms.stop]

    def atom_names(self) -> AtomNames:
        """Every atom's name, `p(a, b)`, by index; each is made when it is read."""
        return AtomNames(self.atoms)


def compile_program(program: TypedProgram, **options) -> TensorProgram:
    return TensorProgram(program, CompileOptions(**options))


def compile_file(
    path: str,
    valuations: Mapping[str, Callable] | None = None,
    max_memory: int | None = None,
    batch_size: int = 1024,
    **options,
) -> TensorProgram:
    """Check, lower and compile a rule file.

    Errors in the file raise `CompileError` with its diagnostics; with `max_memory`, a
    program estimated to need more at `batch_size` raises `MemoryBudgetError` before
    anything is grounded.
    """
    program = lower_file(path, valuations)
    if max_memory is not None:
        semantics = options.get("semantics", "default")
        report = estimate(program, semantics, options.get("recursion_steps"))
        check_budget(report, max_memory, batch_size)
    return compile_program(program, **options)


def compiled_summary(program: TensorProgram, path, milliseconds: float) -> str:
    layers = program.layers
    instances = sum(len(layer.instance_rule) for layer in layers)
    index = sum(b.numel() * b.element_size() for b in program.buffers())
    return (
        f"compiled {path}: {program.atoms.size:,} atoms, {len(program.program.rules)} rules, "
        f"{instances:,} ground instances in {len(layers)} layer{'s' if len(layers) != 1 else ''}, "
        f"{format_bytes(index)} of index buffers, {milliseconds:.1f} ms"
    )


__all__ = ["FALSE", "TRUE", "CompileOptions", "TensorProgram", "compile_file", "segment_softor"]
