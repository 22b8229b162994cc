"""Valuation functions for `corridor.pl`: each takes the observation batch and one
index tensor per predicate argument, and returns truth values of shape (B,)."""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:  # tensor methods only: `nudge check` need not import torch
    import torch


def goal_left(obs: torch.Tensor, agent: torch.Tensor) -> torch.Tensor:
    return (obs[:, 0] < 0).float()


def goal_right(obs: torch.Tensor, agent: torch.Tensor) -> torch.Tensor:
    return (obs[:, 0] > 0).float()


def at_goal(obs: torch.Tensor, agent: torch.Tensor) -> torch.Tensor:
    return (obs[:, 0] == 0).float()
