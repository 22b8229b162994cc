"""Valuation functions for KeyDoor rule files: each takes the observation batch
`(B, 19)` and the constant indices of its arguments (the single `agent`, unused; a
direction of the `dir` type, in the order n, e, s, w) and returns truth values, `(B,)`
or `(B, K)` for K directions."""

from __future__ import annotations

from typing import TYPE_CHECKING

from .layout import LAYOUT

if TYPE_CHECKING:  # tensor methods only at run time: `nudge check` never imports torch
    import torch


def has_key(obs: torch.Tensor, agent: torch.Tensor) -> torch.Tensor:
    return obs[:, LAYOUT.has_key]


def door_open(obs: torch.Tensor, agent: torch.Tensor) -> torch.Tensor:
    return obs[:, LAYOUT.door_open]


def at_goal(obs: torch.Tensor, agent: torch.Tensor) -> torch.Tensor:
    return (obs[:, LAYOUT.goal_delta] == 0).all(dim=1).float()


def on_key(obs: torch.Tensor, agent: torch.Tensor) -> torch.Tensor:
    held = obs[:, LAYOUT.has_key] > 0
    return ((obs[:, LAYOUT.key_delta] == 0).all(dim=1) & ~held).float()


def next_to_door(obs: torch.Tensor, agent: torch.Tensor) -> torch.Tensor:
    return (obs[:, LAYOUT.door_delta].abs().sum(dim=1) == 1).float()


def _direction(delta: torch.Tensor, direction: torch.Tensor) -> torch.Tensor:
    """(B, K): whether `delta` (B, 2) points north, east, south or west (0–3) at all."""
    dx, dy = delta[:, 0:1], delta[:, 1:2]
    import torch

    return torch.cat((dy < 0, dx > 0, dy > 0, dx < 0), dim=1)[:, direction].float()


def key_dir(obs: torch.Tensor, agent: torch.Tensor, direction: torch.Tensor) -> torch.Tensor:
    """`key_dir(agent, D)`: the key (not yet held) lies in direction D (n, e, s, w)."""
    return _direction(obs[:, LAYOUT.key_delta], direction)


def door_dir(obs: torch.Tensor, agent: torch.Tensor, direction: torch.Tensor) -> torch.Tensor:
    return _direction(obs[:, LAYOUT.door_delta], direction)


def goal_dir(obs: torch.Tensor, agent: torch.Tensor, direction: torch.Tensor) -> torch.Tensor:
    return _direction(obs[:, LAYOUT.goal_delta], direction)
