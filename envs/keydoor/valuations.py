"""Valuation functions for KeyDoor rule files: each takes the observation batch
`(B, 19)` and the `agent` index (unused) and returns truth values `(B,)`."""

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
