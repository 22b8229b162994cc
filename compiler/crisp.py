"""The crisp reading of a compiled program: valuations thresholded at 0.5, a subset of
rules kept with weight 1, Boolean forward chaining layer by layer (so negation reads a
finished lower layer), and per head atom the largest learned weight among the kept rule
instances that fire."""

from __future__ import annotations

import torch

from .reasoner import TensorProgram, _Layer

THRESHOLD = 0.5


def layer_bodies(layer: _Layer, values: torch.Tensor) -> torch.Tensor:
    """(B, I): each instance's body value, each group taken at its best row."""
    extended = torch.cat([values, 1 - values], dim=1)
    rows = extended[:, layer.row_atoms].prod(dim=-1)  # (B, R)
    index = layer.row_group.unsqueeze(0).expand(values.shape[0], -1)
    groups = torch.zeros(values.shape[0], layer.groups + 1, dtype=values.dtype)
    groups = groups.scatter_reduce(1, index, rows, reduce="amax", include_self=False)
    groups[:, layer.groups] = 1.0  # the padding column
    return groups[:, layer.instance_groups].prod(dim=-1)


def _column_max(target: torch.Tensor, columns: torch.Tensor, values: torch.Tensor):
    """target[:, columns[j]] = max(target[:, columns[j]], values[:, j]), repeats included."""
    index = columns.unsqueeze(0).expand(values.shape[0], -1)
    return target.scatter_reduce(1, index, values, reduce="amax", include_self=True)


@torch.no_grad()
def crisp_values(program: TensorProgram, initial: torch.Tensor, kept: torch.Tensor) -> torch.Tensor:
    """(B, G) Boolean truth values (as floats) of the kept rules on V0 thresholded."""
    values = (initial > THRESHOLD).to(torch.float32)
    for layer in program.layers:
        live = kept[layer.instance_rule]
        heads = layer.head_atoms[layer.instance_slot]
        for _ in range(layer.repeats):  # a recursive layer stops at its fixpoint
            fires = (layer_bodies(layer, values) > THRESHOLD) & live
            updated = _column_max(values, heads, fires.to(values.dtype))
            if torch.equal(updated, values):
                break
            values = updated
    return values


@torch.no_grad()
def firing_weights(
    program: TensorProgram, values: torch.Tensor, kept: torch.Tensor, atoms: list[int]
) -> torch.Tensor:
    """(B, len(atoms)): the largest weight of a kept instance firing into each atom, or 0."""
    weights = program.rule_weights.detach().to(values.dtype)
    best = torch.zeros(values.shape[0], program.atoms.size, dtype=values.dtype)
    for layer in program.layers:
        fires = (layer_bodies(layer, values) > THRESHOLD) & kept[layer.instance_rule]
        scores = torch.where(fires, weights[layer.instance_rule], torch.zeros(()))
        heads = layer.head_atoms[layer.instance_slot]
        best = _column_max(best, heads, scores)
    return best[:, atoms]
