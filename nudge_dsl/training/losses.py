"""The PPO losses of option-PPO (thesis Definition 3.2.3, Algorithms 2 and 3).

`actor_critic_loss` and `terminator_loss` are each one autograd node with the gradient
written out: a minibatch is a few hundred rows, so a loss costs what its operations
cost to record and replay, not arithmetic. tests/test_training_losses.py checks their
values and gradients against the plain formulas below (`clipped`, `entropy`, ...).
"""

from __future__ import annotations

import torch

LOG_ZERO = -1e9  # stands for log 0, so p·log p is 0 with a finite gradient
EDGE = 1e-6  # β is kept in [EDGE, 1 − EDGE] for ratios and entropies


# --- the formulas ---------------------------------------------------------------------


def clipped(ratio: torch.Tensor, advantage: torch.Tensor, clip: float) -> torch.Tensor:
    """PPO(x, y) = min(x·y, clip(x, 1 − ε, 1 + ε)·y), per sample."""
    return torch.minimum(ratio * advantage, ratio.clamp(1 - clip, 1 + clip) * advantage)


def entropy(log_probs: torch.Tensor) -> torch.Tensor:
    """Per row, from (B, C) log-probabilities; a choice of probability 0 adds nothing."""
    finite = log_probs.clamp_min(LOG_ZERO)
    return -(finite.exp() * finite).sum(dim=1)


def bernoulli_entropy(p: torch.Tensor) -> torch.Tensor:
    p = p.clamp(EDGE, 1 - EDGE)
    return -(p * torch.log(p) + (1 - p) * torch.log1p(-p))


def scaled(x: torch.Tensor) -> torch.Tensor:
    """Divided by its standard deviation, not centred: a zero stays zero."""
    if x.numel() < 2:
        return x
    return x / (x.std(correction=0) + 1e-8)


def normalized(x: torch.Tensor) -> torch.Tensor:
    if x.numel() < 2:
        return x
    std, mean = torch.std_mean(x, correction=0)
    return (x - mean) / (std + 1e-8)


# --- the losses, one node each --------------------------------------------------------


class _ActorCritic(torch.autograd.Function):
    @staticmethod
    def forward(ctx, log_probs, value, choice, old_logp, advantage, target, weights, coefficients):
        clip, value_weight, entropy_weight = coefficients
        rows, picked = len(log_probs), choice.unsqueeze(1)
        ratio = torch.exp(log_probs.gather(1, picked).squeeze(1) - old_logp)
        unclipped = ratio * advantage
        surrogate = torch.minimum(unclipped, ratio.clamp(1 - clip, 1 + clip) * advantage)
        finite = log_probs.clamp_min(LOG_ZERO)
        p = finite.exp()  # exactly 0 where log π = −inf, so those entries get no gradient
        error = value - target
        # d/dlogπ of Σ p log p is p (1 + log p); of PPO, A·ratio where unclipped is smaller
        slope = torch.addcmul(p, p, finite).mul_(entropy_weight / rows)
        policy = torch.where(unclipped <= surrogate, unclipped, 0.0).mul_(-1 / rows)  # no inf·0
        value_slope = error.mul(2 * value_weight / rows)
        if weights is None:
            negative_entropy = torch.vdot(p.reshape(-1), finite.reshape(-1))
            squared_error = torch.vdot(error, error)
            surrogate_sum = surrogate.sum()
        else:  # each row's whole loss scaled by its weight
            slope.mul_(weights.unsqueeze(1))
            policy.mul_(weights)
            value_slope.mul_(weights)
            negative_entropy = torch.vdot((p * finite).sum(dim=1), weights)
            squared_error = torch.vdot(error * error, weights)
            surrogate_sum = torch.vdot(surrogate, weights)
        slope.scatter_add_(1, picked, policy.unsqueeze(1))
        ctx.save_for_backward(slope, value_slope)
        return (
            squared_error * value_weight - surrogate_sum + negative_entropy * entropy_weight
        ) / rows

    @staticmethod
    def backward(ctx, grad):
        log_probs_slope, value_slope = ctx.saved_tensors
        return grad * log_probs_slope, grad * value_slope, None, None, None, None, None, None


def actor_critic_loss(
    log_probs: torch.Tensor,  # (B, C) of the current policy
    value: torch.Tensor,  # (B,) of the current critic
    choice: torch.Tensor,  # (B,) what was chosen
    old_logp: torch.Tensor,  # (B,) its log-probability when it was chosen
    advantage: torch.Tensor,
    target: torch.Tensor,  # the critic's target
    clip: float,
    value_weight: float,
    entropy_weight: float,
    weights: torch.Tensor | None = None,  # (B,): each row's share, 1 for all by default
) -> torch.Tensor:
    """mean(w·(−PPO(π/π_old, A) + c_v·(V − target)² − c_e·H(π))), w = 1 by default."""
    coefficients = (clip, value_weight, entropy_weight)
    return _ActorCritic.apply(
        log_probs, value, choice, old_logp, advantage, target, weights, coefficients
    )


class _Terminator(torch.autograd.Function):
    @staticmethod
    def forward(ctx, beta, old_beta, advantage, coefficients):
        clip, entropy_weight = coefficients
        rows = len(beta)
        scale = old_beta.clamp_min(EDGE).reciprocal()
        ratio = beta * scale
        unclipped = ratio * advantage
        surrogate = torch.minimum(unclipped, ratio.clamp(1 - clip, 1 + clip) * advantage)
        p = beta.clamp(EDGE, 1 - EDGE)
        entropy = torch.special.entr(p) + torch.special.entr(1 - p)
        # dH/dβ = −logit β inside the clamp (0 outside); d PPO/dβ = A/β_old where unclipped
        policy = (unclipped <= surrogate) * advantage * scale
        slope = torch.logit(p).mul_(p == beta).mul_(entropy_weight).sub_(policy).mul_(1 / rows)
        ctx.save_for_backward(slope)
        return -(surrogate.sum() + entropy.sum() * entropy_weight) / rows

    @staticmethod
    def backward(ctx, grad):
        (slope,) = ctx.saved_tensors
        return grad * slope, None, None, None


def terminator_loss(
    beta: torch.Tensor,  # (B,) β(s') of the current terminator
    old_beta: torch.Tensor,  # β(s') when the rollout ran
    continuation_advantage: torch.Tensor,  # A = V_ω(s') − W(s')
    regularizer: float,  # ξ
    clip: float,
    entropy_weight: float,
) -> torch.Tensor:
    """mean(−PPO(β/β_old, −(A + ξ)) − c_e·H(β)): terminate more where continuing is worse
    than the level above's value (A < −ξ); ξ > 0 lengthens options."""
    advantage = -(continuation_advantage + regularizer)
    return _Terminator.apply(beta, old_beta, advantage, (clip, entropy_weight))
