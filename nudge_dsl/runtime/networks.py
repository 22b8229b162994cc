"""Neural building blocks: MLPs, batched MLPs for sets of options, running normalisers."""

from __future__ import annotations

import itertools
import math

import torch
import torch.nn.functional as F
from torch import nn


class MLP(nn.Sequential):
    """Linear layers with tanh between them. The forward calls the functions directly:
    one module call instead of one per layer (the layers are tiny, the calls are not)."""

    def __init__(self, *layers: nn.Module) -> None:
        super().__init__(*layers)
        self.linears = tuple(layer for layer in layers if isinstance(layer, nn.Linear))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        for index, layer in enumerate(self.linears):
            x = F.linear(torch.tanh(x) if index else x, layer.weight, layer.bias)
        return x


def mlp(inputs: int, hidden: tuple[int, ...], outputs: int) -> MLP:
    layers: list[nn.Module] = []
    sizes = (inputs, *hidden)
    for a, b in itertools.pairwise(sizes):
        layers += [nn.Linear(a, b), nn.Tanh()]
    layers.append(nn.Linear(sizes[-1], outputs))
    return MLP(*layers)


class OptionMLPs(nn.Module):
    """K MLPs of one shape evaluated together: (B, inputs) → (B, K, outputs).

    Each layer is one (K, in, out) parameter, so all options run as one batched matrix
    product per layer (the input broadcast to every net, with no copies or transposes);
    an option is frozen by masking its slice of the gradient.
    """

    def __init__(self, count: int, inputs: int, hidden: tuple[int, ...], outputs: int) -> None:
        super().__init__()
        sizes = (inputs, *hidden, outputs)
        self.weights, self.biases = nn.ParameterList(), nn.ParameterList()
        for a, b in itertools.pairwise(sizes):
            layers = [nn.Linear(a, b) for _ in range(count)]
            self.weights.append(nn.Parameter(torch.stack([m.weight.detach().T for m in layers])))
            self.biases.append(nn.Parameter(torch.stack([m.bias.detach() for m in layers])))
        self.count = count
        self.register_buffer("trainable", torch.ones(count), persistent=False)

    def freeze(self, option: int) -> None:
        if self.trainable.all():  # the first frozen option: mask gradients from now on
            for weight, bias in zip(self.weights, self.biases, strict=True):
                weight.register_hook(lambda grad: grad * self.trainable.view(-1, 1, 1))
                bias.register_hook(lambda grad: grad * self.trainable.view(-1, 1))
        self.trainable[option] = 0.0
        if not self.trainable.any():
            for parameter in self.parameters():
                parameter.requires_grad_(False)

    def slices_of(self, option: int) -> list[torch.Tensor]:
        """Views of one option's weights then biases, layer by layer."""
        return [w[option] for w in self.weights] + [b[option] for b in self.biases]

    def forward(self, x: torch.Tensor, nets: slice = slice(None)) -> torch.Tensor:
        """(B, inputs) → (B, K', outputs) for the nets in `nets` (all by default)."""
        weights = [weight[nets] for weight in self.weights]
        biases = [bias[nets] for bias in self.biases]
        out = x.expand(len(weights[0]), *x.shape)  # (K', B, inputs): a view, not a copy
        for layer, (weight, bias) in enumerate(zip(weights, biases, strict=True)):
            out = torch.baddbmm(bias.unsqueeze(1), torch.tanh(out) if layer else out, weight)
        return out.transpose(0, 1)

    def own(self, x: torch.Tensor, group: torch.Tensor, nets: slice, parts: int) -> torch.Tensor:
        """Each row through its own group's nets only: (B, inputs) → (B, parts, outputs).

        `nets` holds parts·G nets, part by part (part p of group g is net p·G + g), and
        row i belongs to group `group[i]`. The rows are packed group by group, padded to
        the largest group, so a layer costs parts·G·(largest group) rows, not parts·G·B.
        """
        weights = [weight[nets] for weight in self.weights]
        biases = [bias[nets] for bias in self.biases]
        groups = len(weights[0]) // parts
        counts = torch.bincount(group, minlength=groups)
        order = torch.argsort(group, stable=True)
        rank = torch.empty_like(group)
        arange = torch.arange(len(group), device=group.device)
        rank[order] = arange - (counts.cumsum(0) - counts)[group[order]]
        packed = x.new_zeros(groups, int(counts.max()) if len(group) else 0, x.shape[1])
        packed[group, rank] = x
        out = packed.repeat(parts, 1, 1)  # (parts·G, M, inputs): every part sees its rows
        for layer, (weight, bias) in enumerate(zip(weights, biases, strict=True)):
            out = torch.baddbmm(bias.unsqueeze(1), torch.tanh(out) if layer else out, weight)
        out = out.view(parts, groups, *out.shape[1:])
        return out[:, group, rank].transpose(0, 1)


class RunningNorm(nn.Module):
    """Running mean and variance of its inputs; normalises and clips to ±clip."""

    def __init__(self, size: int | tuple = (), clip: float = 10.0) -> None:
        super().__init__()
        shape = (size,) if isinstance(size, int) else size
        self.register_buffer("mean", torch.zeros(shape, dtype=torch.float64))
        self.register_buffer("var", torch.ones(shape, dtype=torch.float64))
        self.register_buffer("count", torch.tensor(1e-4, dtype=torch.float64))
        self.clip = clip
        self._refresh()

    def _refresh(self) -> None:
        """float32 copies for the forward, so it converts nothing per call."""
        self._shift = self.mean.float()
        self._scale = torch.rsqrt(self.var + 1e-8).float()

    @torch.no_grad()
    def set_statistics(self, mean: torch.Tensor, var: torch.Tensor) -> None:
        self.mean.copy_(mean)
        self.var.copy_(var)
        self._refresh()

    def _load_from_state_dict(self, *args, **kwargs) -> None:
        super()._load_from_state_dict(*args, **kwargs)
        self._refresh()

    @torch.no_grad()
    def update(self, x: torch.Tensor) -> None:
        x = x.double().reshape(-1, *self.mean.shape)
        if x.shape[0] == 0:  # e.g. a step where every environment was resetting
            return
        batch_mean, batch_var, n = x.mean(0), x.var(0, unbiased=False), x.shape[0]
        delta, total = batch_mean - self.mean, self.count + n
        self.mean += delta * n / total
        self.var.copy_(
            (self.var * self.count + batch_var * n + delta**2 * self.count * n / total) / total
        )
        self.count.fill_(float(total))
        self._refresh()

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return ((x - self._shift) * self._scale).clamp(-self.clip, self.clip)

    def scale(self, x: torch.Tensor) -> torch.Tensor:
        """Divide by the running standard deviation only (for rewards)."""
        return x / math.sqrt(float(self.var) + 1e-8)
