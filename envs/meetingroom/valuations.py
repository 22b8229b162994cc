"""Valuation functions for MeetingRoom rule files (thesis Figures 4.3 and 4.4).

Each function takes the observation batch `(B, 58)` and the constant indices of its
argument (the single `agent` object, unused), and returns truth values of shape `(B,)`.
Deltas are target − position and y grows southward, as in the reference.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .observation import LAYOUT

if TYPE_CHECKING:  # tensor methods only at run time: `nudge check` never imports torch
    import torch

_BUILDING, _FLOOR, _X, _Y = range(4)


def _truth(condition: torch.Tensor) -> torch.Tensor:
    return condition.float()


def _target(obs: torch.Tensor, axis: int) -> torch.Tensor:
    return obs[:, LAYOUT.target_delta.start + axis]


def _elevator(obs: torch.Tensor, axis: int) -> torch.Tensor:
    return obs[:, LAYOUT.elevator_delta.start + axis]


def on_target_floor(obs: torch.Tensor, agent: torch.Tensor) -> torch.Tensor:
    return _truth((_target(obs, _BUILDING) == 0) & (_target(obs, _FLOOR) == 0))


def not_on_target_floor(obs: torch.Tensor, agent: torch.Tensor) -> torch.Tensor:
    return 1.0 - on_target_floor(obs, agent)


def below_target(obs: torch.Tensor, agent: torch.Tensor) -> torch.Tensor:
    return _truth(_target(obs, _FLOOR) > 0)


def above_target(obs: torch.Tensor, agent: torch.Tensor) -> torch.Tensor:
    return _truth(_target(obs, _FLOOR) < 0)


def in_target_building(obs: torch.Tensor, agent: torch.Tensor) -> torch.Tensor:
    return _truth(_target(obs, _BUILDING) == 0)


def at_target(obs: torch.Tensor, agent: torch.Tensor) -> torch.Tensor:
    delta = obs[:, LAYOUT.target_delta]
    return _truth((delta == 0).all(dim=1))


def in_elevator(obs: torch.Tensor, agent: torch.Tensor) -> torch.Tensor:
    return _truth((_elevator(obs, 0) == 0) & (_elevator(obs, 1) == 0))


def in_entrance(obs: torch.Tensor, agent: torch.Tensor) -> torch.Tensor:
    entrance = obs[:, LAYOUT.entrance_delta]
    return _truth((entrance[:, 0] == 0) & (entrance[:, 1] == 0))


def not_in_target_building(obs: torch.Tensor, agent: torch.Tensor) -> torch.Tensor:
    return 1.0 - in_target_building(obs, agent)


def left_of_target_building(obs: torch.Tensor, agent: torch.Tensor) -> torch.Tensor:
    """The target's building comes after this one in the ring (Δbuilding > 0)."""
    return _truth(_target(obs, _BUILDING) > 0)


def right_of_target_building(obs: torch.Tensor, agent: torch.Tensor) -> torch.Tensor:
    return _truth(_target(obs, _BUILDING) < 0)


def on_ground_floor(obs: torch.Tensor, agent: torch.Tensor) -> torch.Tensor:
    return _truth(obs[:, LAYOUT.floor] == 0)


def not_on_ground_floor(obs: torch.Tensor, agent: torch.Tensor) -> torch.Tensor:
    return 1.0 - on_ground_floor(obs, agent)


def at_entrance(obs: torch.Tensor, agent: torch.Tensor) -> torch.Tensor:
    """The reference's name for `in_entrance`."""
    return in_entrance(obs, agent)


def _entrance(obs: torch.Tensor, axis: int) -> torch.Tensor:
    return obs[:, LAYOUT.entrance_delta.start + axis]


def north_of_entrance(obs: torch.Tensor, agent: torch.Tensor) -> torch.Tensor:
    return _truth(_entrance(obs, 1) > 0)


def south_of_entrance(obs: torch.Tensor, agent: torch.Tensor) -> torch.Tensor:
    return _truth(_entrance(obs, 1) < 0)


def east_of_entrance(obs: torch.Tensor, agent: torch.Tensor) -> torch.Tensor:
    return _truth(_entrance(obs, 0) < 0)


def west_of_entrance(obs: torch.Tensor, agent: torch.Tensor) -> torch.Tensor:
    return _truth(_entrance(obs, 0) > 0)


def north_of_target(obs: torch.Tensor, agent: torch.Tensor) -> torch.Tensor:
    return _truth(_target(obs, _Y) > 0)


def south_of_target(obs: torch.Tensor, agent: torch.Tensor) -> torch.Tensor:
    return _truth(_target(obs, _Y) < 0)


def east_of_target(obs: torch.Tensor, agent: torch.Tensor) -> torch.Tensor:
    return _truth(_target(obs, _X) < 0)


def west_of_target(obs: torch.Tensor, agent: torch.Tensor) -> torch.Tensor:
    return _truth(_target(obs, _X) > 0)


def north_of_elevator(obs: torch.Tensor, agent: torch.Tensor) -> torch.Tensor:
    return _truth(_elevator(obs, 1) > 0)


def south_of_elevator(obs: torch.Tensor, agent: torch.Tensor) -> torch.Tensor:
    return _truth(_elevator(obs, 1) < 0)


def east_of_elevator(obs: torch.Tensor, agent: torch.Tensor) -> torch.Tensor:
    return _truth(_elevator(obs, 0) < 0)


def west_of_elevator(obs: torch.Tensor, agent: torch.Tensor) -> torch.Tensor:
    return _truth(_elevator(obs, 0) > 0)


def wall_north(obs: torch.Tensor, agent: torch.Tensor) -> torch.Tensor:
    return LAYOUT.neighbour(obs, -1, 0)


def wall_south(obs: torch.Tensor, agent: torch.Tensor) -> torch.Tensor:
    return LAYOUT.neighbour(obs, 1, 0)


def wall_east(obs: torch.Tensor, agent: torch.Tensor) -> torch.Tensor:
    return LAYOUT.neighbour(obs, 0, 1)


def wall_west(obs: torch.Tensor, agent: torch.Tensor) -> torch.Tensor:
    return LAYOUT.neighbour(obs, 0, -1)


def north_free(obs: torch.Tensor, agent: torch.Tensor) -> torch.Tensor:
    return 1.0 - wall_north(obs, agent)


def south_free(obs: torch.Tensor, agent: torch.Tensor) -> torch.Tensor:
    return 1.0 - wall_south(obs, agent)


def east_free(obs: torch.Tensor, agent: torch.Tensor) -> torch.Tensor:
    return 1.0 - wall_east(obs, agent)


def west_free(obs: torch.Tensor, agent: torch.Tensor) -> torch.Tensor:
    return 1.0 - wall_west(obs, agent)
