"""The MeetingRoom observation layout, shared by the environment and its valuations,
so that no valuation indexes a raw observation position by hand."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import torch


@dataclass(frozen=True)
class ObservationLayout:
    """Named slices of the flat float32 observation (58 values with a 7×7 view)."""

    view_size: int = 7

    target_delta = slice(0, 4)  # target − position: building, floor, x, y
    elevator_delta = slice(4, 6)  # elevator − position: x, y
    entrance_delta = slice(6, 8)  # entrance − position: x, y
    floor = 8

    @property
    def view(self) -> slice:
        return slice(9, 9 + self.view_size**2)

    @property
    def size(self) -> int:
        return 9 + self.view_size**2

    def view_grid(self, obs: torch.Tensor) -> torch.Tensor:
        """The local wall view as (B, rows, cols); rows grow southward, the agent is centred."""
        return obs[:, self.view].reshape(-1, self.view_size, self.view_size)

    def neighbour(self, obs: torch.Tensor, d_row: int, d_col: int) -> torch.Tensor:
        """The view cell at (d_row, d_col) from the agent: 1 where it is a wall."""
        centre = self.view_size // 2
        return self.view_grid(obs)[:, centre + d_row, centre + d_col]


LAYOUT = ObservationLayout()
