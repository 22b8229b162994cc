"""`FourRooms`: reach a random goal in Sutton's four-room gridworld."""

from __future__ import annotations

from typing import ClassVar

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from .layout import LAYOUT, MAP, SIZE, WALLS

_MOVES = ((0, -1), (1, 0), (0, 1), (-1, 0))  # north, east, south, west; y grows southward
_FREE = np.argwhere(~WALLS)[:, ::-1]  # (x, y) of every free cell
_COLOURS = {"#": (60, 60, 70), " ": (245, 245, 240), "G": (60, 180, 75), "A": (40, 90, 220)}


class FourRooms(gym.Env):
    """Four actions (north, east, south, west); reward 1 on reaching the goal, which
    ends the episode; truncated after `max_steps`. Start and goal are random and differ."""

    metadata: ClassVar[dict] = {"render_modes": ["ansi", "rgb_array"], "render_fps": 8}

    def __init__(self, max_steps: int = 100, render_mode: str | None = None) -> None:
        if max_steps < 1:
            raise ValueError("max_steps must be at least 1")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be one of {self.metadata['render_modes']}")
        self.max_steps = max_steps
        self.render_mode = render_mode
        high = np.array([SIZE - 1] * 4 + [1] * 9, np.float32)
        low = np.array([-(SIZE - 1)] * 2 + [0] * 11, np.float32)
        self.observation_space = spaces.Box(low, high, dtype=np.float32)
        self.action_space = spaces.Discrete(4)
        self.agent = np.zeros(2, np.int64)
        self.goal = np.zeros(2, np.int64)
        self.steps = 0

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        first, second = self.np_random.choice(len(_FREE), size=2, replace=False)
        self.agent, self.goal = _FREE[first].copy(), _FREE[second].copy()
        self.steps = 0
        return self._observe(), {"is_success": False}

    def step(self, action):
        if not self.action_space.contains(action):
            raise ValueError(f"action must be an integer in [0, 4), not {action!r}")
        dx, dy = _MOVES[int(action)]
        x, y = self.agent[0] + dx, self.agent[1] + dy
        if not WALLS[y, x]:
            self.agent = np.array([x, y])
        self.steps += 1
        success = bool((self.agent == self.goal).all())
        truncated = not success and self.steps >= self.max_steps
        return self._observe(), float(success), success, truncated, {"is_success": success}

    def _observe(self) -> np.ndarray:
        x, y = self.agent
        out = np.empty(LAYOUT.size, np.float32)
        out[LAYOUT.goal_delta] = self.goal - self.agent
        out[LAYOUT.position] = self.agent
        out[LAYOUT.view] = WALLS[y - 1 : y + 2, x - 1 : x + 2].ravel()
        return out

    def _symbols(self) -> list[list[str]]:
        grid = [list(row) for row in MAP]
        grid[self.goal[1]][self.goal[0]] = "G"
        grid[self.agent[1]][self.agent[0]] = "A"
        return grid

    def render(self):
        if self.render_mode == "ansi":
            rows = ["".join(row) for row in self._symbols()]
            return "\n".join([f"FourRooms  step {self.steps}/{self.max_steps}", *rows]) + "\n"
        if self.render_mode == "rgb_array":
            image = np.array([[_COLOURS[c] for c in row] for row in self._symbols()], np.uint8)
            return np.kron(image, np.ones((16, 16, 1), np.uint8))
        return None
