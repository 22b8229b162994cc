"""Advantages for option-PPO, vectorised over environments, looping over time only.

Meta policy (SMDP, GAE over its decisions): an arc runs from a meta decision to the end
of its option; its target is the discounted reward inside the arc (γ^k, not a plain sum)
plus γ^k times the λ-mix of the next arc's target and V(s_next), cut at termination and
bootstrapped on truncation and at the end of the rollout.

Options (GAEO): δ_t = r_t + γ U(s_{t+1}) − V_ω(s_t) with the value upon arrival
U = (1 − β(s')) V_ω(s') + β(s') V_meta(s'); A_t = δ_t + γλ A_{t+1} while the option runs.
Deeper down, V_meta is replaced by W(s'), what the parent option is worth when its child
stops: W = (1 − β_parent(s')) V_parent(s') + β_parent(s') W_parent(s').

Options over options: an option's pick is a child's whole execution, so its targets are
SMDP targets like the meta policy's, over the arcs of its children (`inner_option_targets`).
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


def inner_option_targets(
    rewards: torch.Tensor,  # (T, N)
    arrival: torch.Tensor,  # (T, N): U(s_{t+1}) = (1 − β) V_ω + β W, on s_{t+1}
    next_values: torch.Tensor,  # (T, N): V_ω(s_{t+1}), the bootstrap mid-arc at the end
    child_ends: torch.Tensor,  # (T, N) bool: the option's child stopped after t
    option_ends: torch.Tensor,  # (T, N) bool: the option itself stopped after t
    terminated: torch.Tensor,
    truncated: torch.Tensor,
    valid: torch.Tensor,
    gamma: float,
    lam: float,
) -> torch.Tensor:
    """Z_t for an option over options: rewards discounted inside a child's arc; at its end
    U(s'), λ-mixed with the option's next arc while the option runs on; 0 after termination."""
    steps = rewards.shape[0]
    targets = torch.zeros_like(rewards)
    following = arrival[steps - 1]  # bootstrap at the end of the rollout
    for t in reversed(range(steps)):
        over = terminated[t] | truncated[t]
        after_arc = torch.where(
            option_ends[t] | over, arrival[t], (1 - lam) * arrival[t] + lam * following
        )
        after_arc = torch.where(terminated[t], torch.zeros_like(after_arc), after_arc)
        inside = following if t < steps - 1 else next_values[t]
        continuation = torch.where(child_ends[t] | over, after_arc, inside)
        targets[t] = torch.where(valid[t], rewards[t] + gamma * continuation, 0.0)
        following = targets[t]
    return targets


# --- relabelling: every option with a goal learns from the other options' steps --------


def importance_weights(target_logp: torch.Tensor, behaviour_logp: torch.Tensor) -> torch.Tensor:
    """V-trace's truncated ratio ρ̄ = min(1, π(a|s) / μ(a|s)) of the action taken; exactly 1
    where the target policy is the behaviour, and 0 where it cannot take the action."""
    return torch.exp(target_logp - behaviour_logp).clamp(max=1.0)


def relabelled_targets(
    rewards: torch.Tensor,  # (T, N, K): each option's own reward on the step
    values: torch.Tensor,  # (T, N, K): V_k(s_t)
    next_values: torch.Tensor,  # (T, N, K): V_k(s_{t+1})
    goal: torch.Tensor,  # (T, N, K) bool: k's goal holds on s_{t+1}, which ends k
    terminated: torch.Tensor,  # (T, N) bool
    weights: torch.Tensor,  # (T, N, K): ρ̄ of the action under k against the behaviour
    gamma: float,
) -> tuple[torch.Tensor, torch.Tensor]:
    """One-step V-trace for option k on a step another option took: δ = r_k + γ V_k(s') − V_k(s)
    with V_k(s') = 0 where k's goal or the episode ends it; the critic's target V_k(s) + ρ̄δ
    and the actor's advantage ρ̄δ. (advantages, targets)"""
    ends = goal | terminated.unsqueeze(-1)
    delta = rewards + gamma * torch.where(ends, 0.0, next_values) - values
    advantage = weights * delta
    return advantage, values + advantage
