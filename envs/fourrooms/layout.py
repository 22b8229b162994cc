"""The fixed FourRooms map, its rooms, and the named observation layout."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

MAP = (
    "#############",
    "#     #     #",
    "#     #     #",
    "#           #",
    "#     #     #",
    "#     #     #",
    "## ####     #",
    "#     ### ###",
    "#     #     #",
    "#     #     #",
    "#           #",
    "#     #     #",
    "#############",
)
WALLS = np.array([[cell == "#" for cell in row] for row in MAP])
SIZE = WALLS.shape[0]
ROOMS = ("nw", "ne", "se", "sw")  # clockwise
HALLWAYS = {(6, 3): (0, 1), (9, 7): (1, 2), (6, 10): (2, 3), (2, 6): (3, 0)}  # (x, y): rooms


def _room_masks() -> np.ndarray:
    """(4, 13, 13): which rooms each cell belongs to; a hallway belongs to the two it joins."""
    masks = np.zeros((4, SIZE, SIZE), bool)
    y, x = np.mgrid[0:SIZE, 0:SIZE]
    free = ~WALLS
    masks[0] = free & (x < 6) & (y < 6)
    masks[1] = free & (x > 6) & (y < 7)
    masks[2] = free & (x > 6) & (y > 7)
    masks[3] = free & (x < 6) & (y > 6)
    for (hx, hy), joined in HALLWAYS.items():
        masks[:, hy, hx] = False
        for room in joined:
            masks[room, hy, hx] = True
    return masks


ROOM_MASKS = _room_masks()


@dataclass(frozen=True)
class ObservationLayout:
    """Named slices of the 13-value float32 observation."""

    goal_delta = slice(0, 2)  # goal − position: x, y
    position = slice(2, 4)  # x, y
    view = slice(4, 13)  # the 3×3 wall view around the agent, row-major
    size = 13


LAYOUT = ObservationLayout()
