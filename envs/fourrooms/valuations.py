"""Valuation functions for FourRooms rule files.

Each takes the observation batch `(B, 13)` and the constant indices of its arguments
(one tensor per argument, one entry per grounding) and returns `(B, K)` truth values.
Rooms are the constants of the rule file's `room` type, in the order `nw, ne, se, sw`
(clockwise); a hallway cell lies in both rooms it joins. Hallways are the constants of a
`hallway` type, in the order `hn, he, hs, hw`: hallway h joins rooms h and h + 1.
"""

from __future__ import annotations

import functools
from typing import TYPE_CHECKING

from .layout import HALLWAYS, LAYOUT, ROOM_MASKS

if TYPE_CHECKING:
    import torch


@functools.cache
def _masks() -> torch.Tensor:
    """(4, 13, 13) room masks, made on first use: `nudge check` never imports torch."""
    import torch

    return torch.from_numpy(ROOM_MASKS).float()


def _rooms_at(xy: torch.Tensor) -> torch.Tensor:
    """(B, 4): which rooms each cell lies in."""
    x = xy[:, 0].long().clamp(0, 12)
    y = xy[:, 1].long().clamp(0, 12)
    return _masks()[:, y, x].T


def in_room(obs: torch.Tensor, agent: torch.Tensor, room: torch.Tensor) -> torch.Tensor:
    return _rooms_at(obs[:, LAYOUT.position])[:, room]


def goal_in(obs: torch.Tensor, room: torch.Tensor) -> torch.Tensor:
    goal = obs[:, LAYOUT.position] + obs[:, LAYOUT.goal_delta]
    return _rooms_at(goal)[:, room]


def clockwise_of(obs: torch.Tensor, room: torch.Tensor, other: torch.Tensor) -> torch.Tensor:
    """`clockwise_of(R, S)`: S is the room after R going clockwise."""
    related = ((room + 1) % 4 == other).float()
    return related.expand(obs.shape[0], -1)


def opposite(obs: torch.Tensor, room: torch.Tensor, other: torch.Tensor) -> torch.Tensor:
    related = ((room + 2) % 4 == other).float()
    return related.expand(obs.shape[0], -1)


def at_goal_side(obs: torch.Tensor, agent: torch.Tensor) -> torch.Tensor:
    """The goal is within the 3×3 view: one step or less away in each direction."""
    delta = obs[:, LAYOUT.goal_delta].abs()
    return ((delta[:, 0] <= 1) & (delta[:, 1] <= 1)).float()


@functools.cache
def _hallway_cells() -> torch.Tensor:
    """(4, 2): the (x, y) cell of each hallway, in the order hn, he, hs, hw."""
    import torch

    return torch.tensor(list(HALLWAYS), dtype=torch.float32)


def in_hallway(obs: torch.Tensor, agent: torch.Tensor, hallway: torch.Tensor) -> torch.Tensor:
    position = obs[:, None, LAYOUT.position]  # (B, 1, 2)
    return (position == _hallway_cells()[hallway]).all(dim=2).float()


def door(
    obs: torch.Tensor, hallway: torch.Tensor, room: torch.Tensor, other: torch.Tensor
) -> torch.Tensor:
    """`door(H, R, S)`: hallway H leads from room R into the adjacent room S."""
    forward = (room == hallway) & (other == (hallway + 1) % 4)
    backward = (other == hallway) & (room == (hallway + 1) % 4)
    return (forward | backward).float().expand(obs.shape[0], -1)


def at_goal(obs: torch.Tensor, agent: torch.Tensor) -> torch.Tensor:
    return (obs[:, LAYOUT.goal_delta] == 0).all(dim=1).float()


def goal_dir(obs: torch.Tensor, agent: torch.Tensor, direction: torch.Tensor) -> torch.Tensor:
    """`goal_dir(agent, D)`: the goal lies in direction D (the `dir` type: n, e, s, w)."""
    import torch

    dx, dy = obs[:, 0:1], obs[:, 1:2]  # goal − position
    return torch.cat((dy < 0, dx > 0, dy > 0, dx < 0), dim=1)[:, direction].float()
