"""All trainable parameters packed into one contiguous buffer, gradients into another.

A minibatch step touches about a dozen small tensors, and zeroing, clipping and Adam
cost one operation's overhead per tensor: that overhead, not the arithmetic, is the
price. Packed, zeroing and clipping are one operation on the whole gradient and Adam
one per parameter group. The modules keep their parameters as views into the buffer,
so autograd, checkpoints and `load_state_dict` see no change.
"""

from __future__ import annotations

import torch
from torch import nn


class PackedParameters:
    def __init__(self, groups: list[list[nn.Parameter]]) -> None:
        """`groups[i]` become the views of `self.groups[i]`, one leaf per group."""
        members = [p for group in groups for p in group]
        with torch.no_grad():
            values = torch.cat([p.detach().reshape(-1) for p in members] or [torch.zeros(0)])
        self.gradient = torch.zeros_like(values)
        self.groups: list[nn.Parameter] = []
        offset = 0
        for group in groups:
            size = sum(p.numel() for p in group)
            leaf = nn.Parameter(values[offset : offset + size])
            leaf.grad = self.gradient[offset : offset + size]
            inner = 0
            for parameter in group:  # backward adds into these views in place
                count = parameter.numel()
                parameter.data = leaf.data[inner : inner + count].view_as(parameter)
                parameter.grad = leaf.grad[inner : inner + count].view_as(parameter)
                inner += count
            self.groups.append(leaf)
            offset += size
        self._group_gradients = [leaf.grad for leaf in self.groups]

    def zero_gradients(self) -> None:
        """In place: the parameters' gradients are views, so they are never set to None."""
        self.gradient.zero_()

    def clip_gradient_norm(self, max_norm: float) -> torch.Tensor:
        """Scale the whole gradient to at most `max_norm` (as `clip_grad_norm_` does)."""
        norm = torch.linalg.vector_norm(self.gradient)
        self.gradient.mul_((max_norm / (norm + 1e-6)).clamp(max=1.0))
        return norm

    def step(self, optimizer: torch.optim.Optimizer, reached: list[bool]) -> None:
        """`optimizer.step()` for the groups a loss reached this minibatch; the others sit
        out, as parameters without gradients do, instead of moving on Adam's momentum."""
        idle = [i for i, on in enumerate(reached) if not on]
        for i in idle:
            self.groups[i].grad = None
        optimizer.step()
        for i in idle:
            self.groups[i].grad = self._group_gradients[i]
