"""Advantages for option-PPO, vectorised over environments, looping over time only.

Meta policy (SMDP, GAE over its decisions): an arc runs from a meta decision to the end
of its option; its target is the discounted reward inside the arc (γ^k, not a plain sum)
plus γ^k times the λ-mix of the next arc's target and V(s_next), cut at termination and
bootstrapped on truncation and at the end of the rollout.

Options (GAEO): δ_t = r_t + γ U(s_{t+1}) − V_ω(s_t) with the value upon arrival
U = (1 − β(s')) V_ω(s') + β(s') V_meta(s'); A_t = δ_t + γλ A_{t+1} while the option runs.
"""

from __future__ import annotations

import torch


def smdp_targets(
    rewards: torch.Tensor,  # (T, N)
    values: torch.Tensor,  # (T + 1, N): V_meta(s_t), last row at s_T
    arc_ends: torch.Tensor,  # (T, N) bool: the arc ends after step t
    terminated: torch.Tensor,  # (T, N) bool
    truncated: torch.Tensor,  # (T, N) bool
    valid: torch.Tensor,  # (T, N) bool: false for the autoreset transition
    gamma: float,
    lam: float,
) -> torch.Tensor:
    """Z_t: the λ-return target of the arc containing step t, from step t on."""
    steps = rewards.shape[0]
    targets = torch.zeros_like(rewards)
    following = values[steps]  # bootstrap at the end of the rollout
    for t in reversed(range(steps)):
        next_value = values[t + 1]
        episode_over = terminated[t] | truncated[t]
        after_arc = torch.where(episode_over, next_value, (1 - lam) * next_value + lam * following)
        after_arc = torch.where(terminated[t], torch.zeros_like(after_arc), after_arc)
        inside = following if t < steps - 1 else next_value
        continuation = torch.where(arc_ends[t], after_arc, inside)
        targets[t] = torch.where(valid[t], rewards[t] + gamma * continuation, 0.0)
        following = targets[t]
    return targets


def option_advantages(
    rewards: torch.Tensor,  # (T, N)
    option_values: torch.Tensor,  # (T, N): V_ω of the option active at t, at s_t ...
    next_option_values: torch.Tensor,  # (T, N): ... and at s_{t+1}
    next_meta_values: torch.Tensor,  # (T, N): V_meta(s_{t+1})
    next_beta: torch.Tensor,  # (T, N): β_ω(s_{t+1})
    continues: torch.Tensor,  # (T, N) bool: the same option runs at t + 1
    terminated: torch.Tensor,
    valid: torch.Tensor,
    gamma: float,
    lam: float,
) -> torch.Tensor:
    arrival = (1 - next_beta) * next_option_values + next_beta * next_meta_values
    arrival = torch.where(terminated, torch.zeros_like(arrival), arrival)
    delta = rewards + gamma * arrival - option_values
    advantages = torch.zeros_like(rewards)
    running = torch.zeros_like(rewards[0])
    for t in reversed(range(rewards.shape[0])):
        running = delta[t] + gamma * lam * torch.where(continues[t], running, 0.0)
        running = torch.where(valid[t], running, 0.0)
        advantages[t] = running
    return advantages
