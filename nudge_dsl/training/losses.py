"""The PPO losses of option-PPO (thesis Definition 3.2.3, Algorithms 2 and 3)."""

from __future__ import annotations

import torch

LOG_ZERO = -1e9  # stands for log 0, so p·log p is 0 with a finite gradient


def entropy(log_probs: torch.Tensor) -> torch.Tensor:
    """Per row, from (B, C) log-probabilities; a choice of probability 0 adds nothing."""
    finite = log_probs.clamp_min(LOG_ZERO)
    return -(finite.exp() * finite).sum(dim=1)


def chosen(log_probs: torch.Tensor, index: torch.Tensor):
    """log π(index) and the entropy, per row, from (B, C) log-probabilities."""
    return log_probs.gather(1, index.unsqueeze(1)).squeeze(1), entropy(log_probs)


def clipped(ratio: torch.Tensor, advantage: torch.Tensor, clip: float) -> torch.Tensor:
    """PPO(x, y) = min(x·y, clip(x, 1 − ε, 1 + ε)·y), per sample."""
    return torch.minimum(ratio * advantage, ratio.clamp(1 - clip, 1 + clip) * advantage)


def policy_loss(new_logp, old_logp, advantage, clip: float) -> torch.Tensor:
    return -clipped(torch.exp(new_logp - old_logp), advantage, clip).mean()


def terminator_loss(beta, old_beta, continuation_advantage, regularizer: float, clip: float):
    """−PPO(β/β_old, −(A + ξ)): terminate more where continuing is worse than the meta's
    value (A = V_ω − V_meta < −ξ); ξ > 0 lengthens options."""
    ratio = beta / old_beta.clamp_min(1e-6)
    return -clipped(ratio, -(continuation_advantage + regularizer), clip).mean()


def bernoulli_entropy(p: torch.Tensor) -> torch.Tensor:
    p = p.clamp(1e-6, 1 - 1e-6)
    return -(p * torch.log(p) + (1 - p) * torch.log(1 - p))


def normalized(x: torch.Tensor) -> torch.Tensor:
    return (x - x.mean()) / (x.std(unbiased=False) + 1e-8) if x.numel() > 1 else x
