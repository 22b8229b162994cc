"""The named layout of KeyDoor's 19-value float32 observation."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class ObservationLayout:
    key_delta = slice(0, 2)  # key − position, x and y; 0 once the key is held
    door_delta = slice(2, 4)  # door − position
    goal_delta = slice(4, 6)  # goal − position
    position = slice(6, 8)  # x, y
    has_key = 8
    door_open = 9
    view = slice(10, 19)  # the 3×3 blocked cells around the agent, row-major
    size = 19


LAYOUT = ObservationLayout()
