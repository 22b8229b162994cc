"""Neural building blocks: MLPs, batched MLPs for sets of options, running normalisers."""

from __future__ import annotations

import itertools
import math

import torch
from torch import nn


def mlp(inputs: int, hidden: tuple[int, ...], outputs: int) -> nn.Sequential:
    layers: list[nn.Module] = []
    sizes = (inputs, *hidden)
    for a, b in itertools.pairwise(sizes):
        layers += [nn.Linear(a, b), nn.Tanh()]
    layers.append(nn.Linear(sizes[-1], outputs))
    return nn.Sequential(*layers)


class OptionMLPs(nn.Module):
    """K MLPs of one shape evaluated together: (B, inputs) → (B, K, outputs).

    Each option keeps its own parameters (so each can be frozen or loaded alone); the
    forward stacks them and runs one batched matrix product per layer.
    """

    def __init__(self, count: int, inputs: int, hidden: tuple[int, ...], outputs: int) -> None:
        super().__init__()
        sizes = (inputs, *hidden, outputs)
        self.weights = nn.ParameterList()
        self.biases = nn.ParameterList()
        for a, b in itertools.pairwise(sizes):
            for _ in range(count):
                layer = nn.Linear(a, b)
                self.weights.append(nn.Parameter(layer.weight.detach().T.clone()))
                self.biases.append(nn.Parameter(layer.bias.detach().clone()))
        self.count, self.layers = count, len(sizes) - 1

    def parameters_of(self, option: int) -> list[nn.Parameter]:
        picks = [layer * self.count + option for layer in range(self.layers)]
        return [self.weights[i] for i in picks] + [self.biases[i] for i in picks]

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        out = x.unsqueeze(1).expand(-1, self.count, -1)  # (B, K, in)
        for layer in range(self.layers):
            span = range(layer * self.count, (layer + 1) * self.count)
            weight = torch.stack([self.weights[i] for i in span])  # (K, in, out)
            bias = torch.stack([self.biases[i] for i in span])  # (K, out)
            out = torch.einsum("bki,kio->bko", out, weight) + bias
            if layer < self.layers - 1:
                out = torch.tanh(out)
        return out


class RunningNorm(nn.Module):
    """Running mean and variance of its inputs; normalises and clips to ±clip."""

    def __init__(self, size: int | tuple = (), clip: float = 10.0) -> None:
        super().__init__()
        shape = (size,) if isinstance(size, int) else size
        self.register_buffer("mean", torch.zeros(shape, dtype=torch.float64))
        self.register_buffer("var", torch.ones(shape, dtype=torch.float64))
        self.register_buffer("count", torch.tensor(1e-4, dtype=torch.float64))
        self.clip = clip

    @torch.no_grad()
    def update(self, x: torch.Tensor) -> None:
        x = x.double().reshape(-1, *self.mean.shape)
        batch_mean, batch_var, n = x.mean(0), x.var(0, unbiased=False), x.shape[0]
        delta, total = batch_mean - self.mean, self.count + n
        self.mean += delta * n / total
        self.var = (
            self.var * self.count + batch_var * n + delta**2 * self.count * n / total
        ) / total
        self.count = total

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        scaled = (x - self.mean.to(x.dtype)) / torch.sqrt(self.var.to(x.dtype) + 1e-8)
        return scaled.clamp(-self.clip, self.clip)

    def scale(self, x: torch.Tensor) -> torch.Tensor:
        """Divide by the running standard deviation only (for rewards)."""
        return x / math.sqrt(float(self.var) + 1e-8)
