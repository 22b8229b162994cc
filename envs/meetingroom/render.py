"""Pictures of one MeetingRoom floor: a text map (`ansi`) and an image (`rgb_array`)."""

from __future__ import annotations

import numpy as np

from .world import Worlds

LEGEND = "A agent  T target  E elevator  D entrance  # wall"
_COLOURS = {
    "#": (60, 60, 70),
    ".": (245, 245, 240),
    "E": (240, 160, 40),
    "D": (150, 100, 60),
    "T": (60, 180, 75),
    "A": (40, 90, 220),
}


def floor_symbols(worlds: Worlds, row: int, position: np.ndarray) -> list[list[str]]:
    b, f, x, y = (int(v) for v in position)
    walls = worlds.walls[row, b, f]
    grid = [["#" if wall else "." for wall in line] for line in walls]
    ex, ey = worlds.elevator[row, b]
    grid[ey][ex] = "E"
    if f == 0:
        dx, dy = worlds.entrance[row, b]
        grid[dy][dx] = "D"
    tb, tf, tx, ty = worlds.target[row]
    if (tb, tf) == (b, f):
        grid[ty][tx] = "T"
    grid[y][x] = "A"
    return grid


def ansi(worlds: Worlds, row: int, position, steps: int, config) -> str:
    b, f = int(position[0]), int(position[1])
    tb, tf, tx, ty = (int(v) for v in worlds.target[row])
    header = (
        f"MeetingRoom  building {b + 1}/{config.n_buildings}  floor {f + 1}/{config.n_floors}  "
        f"step {steps}/{config.max_steps}"
    )
    where = f"target: building {tb + 1}, floor {tf + 1}, x {tx}, y {ty}"
    lines = [" ".join(line) for line in floor_symbols(worlds, row, position)]
    return "\n".join([header, where, *lines, LEGEND]) + "\n"


def rgb(worlds: Worlds, row: int, position, scale: int = 16) -> np.ndarray:
    grid = floor_symbols(worlds, row, position)
    image = np.array([[_COLOURS[s] for s in line] for line in grid], np.uint8)
    return np.kron(image, np.ones((scale, scale, 1), np.uint8))
