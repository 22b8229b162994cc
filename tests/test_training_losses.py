"""The fused losses against the plain formulas they stand for: values and gradients."""

from __future__ import annotations

import pytest
import torch
from hypothesis import given, settings
from hypothesis import strategies as st

from nudge_dsl.training import losses

seeds = st.integers(min_value=0, max_value=2**31 - 1)


def reference_actor_critic(
    log_probs, value, choice, old, advantage, target, clip, cv, ce, weights=None
):
    logp = log_probs.gather(1, choice[:, None]).squeeze(1)
    ratio = torch.exp(logp - old)
    w = torch.ones_like(value) if weights is None else weights
    return (
        -(w * losses.clipped(ratio, advantage, clip)).mean()
        + cv * (w * (value - target) ** 2).mean()
        - ce * (w * losses.entropy(log_probs)).mean()
    )


def reference_terminator(beta, old_beta, continuation, regularizer, clip, ce):
    ratio = beta / old_beta.clamp_min(losses.EDGE)
    return (
        -losses.clipped(ratio, -(continuation + regularizer), clip).mean()
        - ce * losses.bernoulli_entropy(beta).mean()
    )


def value_and_gradients(function, inputs, *rest):
    leaves = [x.detach().clone().requires_grad_() for x in inputs]
    value = function(*leaves, *rest)
    value.backward()
    return value.detach(), [leaf.grad for leaf in leaves]


def actor_critic_case(seed: int, rows: int, choices: int, impossible: bool, same_policy: bool):
    generator = torch.Generator().manual_seed(seed)
    logits = torch.randn(rows, choices, generator=generator, dtype=torch.float64) * 2
    choice = torch.randint(0, choices, (rows,), generator=generator)
    if impossible and choices > 1:  # a choice of probability 0 that is never the one taken
        logits[torch.arange(rows), (choice + 1) % choices] = -torch.inf
    log_probs = torch.log_softmax(logits, dim=1)
    logp = log_probs.gather(1, choice[:, None]).squeeze(1)
    # ratios spread across the clip band, or exactly 1 (the first epoch)
    old = logp if same_policy else logp + torch.randn(rows, generator=generator) * 0.4
    value = torch.randn(rows, generator=generator, dtype=torch.float64)
    advantage = torch.randn(rows, generator=generator, dtype=torch.float64)
    target = torch.randn(rows, generator=generator, dtype=torch.float64)
    return log_probs, value, choice, old, advantage, target


@settings(max_examples=200, deadline=None)
@given(
    seeds,
    st.integers(1, 40),
    st.integers(1, 7),
    st.booleans(),
    st.booleans(),
    st.sampled_from([0.1, 0.2]),
    st.sampled_from([0.0, 0.0025, 0.5]),
    st.sampled_from([0.0, 1e-5, 0.1]),
    st.booleans(),
)
def test_actor_critic_loss_matches_the_formula(
    seed, rows, choices, impossible, same_policy, clip, cv, ce, weighted
) -> None:
    log_probs, value, choice, old, advantage, target = actor_critic_case(
        seed, rows, choices, impossible, same_policy
    )
    weights = torch.rand(rows, dtype=torch.float64) if weighted else None  # zeros too, some
    if weighted:
        weights[::3] = 0.0
    fixed = (choice, old, advantage, target, clip, cv, ce, weights)
    expected, expected_grads = value_and_gradients(
        reference_actor_critic, (log_probs, value), *fixed
    )
    found, found_grads = value_and_gradients(losses.actor_critic_loss, (log_probs, value), *fixed)
    torch.testing.assert_close(found, expected)
    for grad, reference in zip(found_grads, expected_grads, strict=True):
        assert torch.isfinite(grad).all()
        torch.testing.assert_close(grad, reference)


@settings(max_examples=200, deadline=None)
@given(
    seeds,
    st.integers(1, 40),
    st.booleans(),
    st.sampled_from([0.1, 0.2]),
    st.sampled_from([-0.2, 0.0, 0.3]),
    st.sampled_from([0.0, 0.1]),
)
def test_terminator_loss_matches_the_formula(seed, rows, edges, clip, regularizer, ce) -> None:
    generator = torch.Generator().manual_seed(seed)
    beta = torch.rand(rows, generator=generator, dtype=torch.float64)
    old_beta = (beta + torch.randn(rows, generator=generator) * 0.1).clamp(0, 1)
    if edges:  # β at and beyond the entropy's clamp, an old β of 0
        beta[0], old_beta[-1] = 0.0, 0.0
        beta[-1] = 1.0
    continuation = torch.randn(rows, generator=generator, dtype=torch.float64)
    fixed = (old_beta, continuation, regularizer, clip, ce)
    expected, (expected_grad,) = value_and_gradients(reference_terminator, (beta,), *fixed)
    found, (found_grad,) = value_and_gradients(losses.terminator_loss, (beta,), *fixed)
    torch.testing.assert_close(found, expected)
    torch.testing.assert_close(found_grad, expected_grad)


def test_clipped_surrogate_and_terminator_loss_by_hand() -> None:
    ratio, advantage = torch.tensor([0.5, 1.5]), torch.tensor([1.0, 1.0])
    assert losses.clipped(ratio, advantage, 0.2).tolist() == pytest.approx([0.5, 1.2])
    loss = losses.terminator_loss(
        torch.tensor([0.6]), torch.tensor([0.5]), torch.tensor([0.1]), -0.2, 0.2, 0.0
    )
    assert float(loss) == pytest.approx(-0.12)  # ratio 1.2, −(A + ξ) = 0.1


def test_actor_critic_loss_by_hand() -> None:
    log_probs = torch.log(torch.tensor([[0.5, 0.5], [0.25, 0.75]])).requires_grad_()
    value = torch.tensor([1.0, 0.0], requires_grad=True)
    choice, old = torch.tensor([0, 1]), torch.log(torch.tensor([0.5, 0.5]))
    advantage, target = torch.tensor([1.0, -1.0]), torch.tensor([0.0, 0.0])
    loss = losses.actor_critic_loss(log_probs, value, choice, old, advantage, target, 0.2, 0.5, 0.0)
    # ratios 1 and 1.5: PPO = 1·1 and min(−1.5, −1.2) = −1.5; value error² = 1 and 0
    assert float(loss.detach()) == pytest.approx((-(1.0 - 1.5) + 0.5 * 1.0) / 2)
    loss.backward()
    assert value.grad.tolist() == pytest.approx([0.5, 0.0])
    assert log_probs.grad[:, 0].tolist() == pytest.approx([-0.5, 0.0])
    assert log_probs.grad[1, 1].item() == pytest.approx(0.75)  # −(−1)·1.5 / 2
