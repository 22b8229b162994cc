"""Parameters packed into one contiguous buffer per optimiser group.

A minibatch step touches about a dozen small tensors; zeroing, clipping and Adam cost
one operation's overhead per tensor, and that overhead, not the arithmetic, is the
price. Packed, each is one operation per group. The modules keep their parameters as
views into the buffer, so autograd, checkpoints and `load_state_dict` see no change.
"""

from __future__ import annotations

import torch
from torch import nn


def packed(parameters: list[nn.Parameter]) -> nn.Parameter:
    """One leaf holding every parameter's values, whose `.grad` holds every gradient;
    each parameter becomes a view of both (backward adds into the views in place)."""
    with torch.no_grad():
        flat = nn.Parameter(torch.cat([p.detach().reshape(-1) for p in parameters]))
    flat.grad = torch.zeros_like(flat)
    offset = 0
    for parameter in parameters:
        size = parameter.numel()
        parameter.data = flat.data[offset : offset + size].view_as(parameter)
        parameter.grad = flat.grad[offset : offset + size].view_as(parameter)
        offset += size
    return flat


def zero_gradients(flats: list[nn.Parameter]) -> None:
    """Zero in place: the parameters' gradients are views of these, so never set None."""
    for flat in flats:
        flat.grad.zero_()
