"""`KeyDoor`: two rooms split by a wall with a locked door. The agent starts in the left
room with the key somewhere there; the goal is in the right room.

Actions: north, east, south, west, pickup (takes the key when standing on it), open
(unlocks the door when holding the key and standing next to it). The only reward is 1 on
reaching the goal, which ends the episode; it is truncated after `max_steps`. A flat
agent must find a five-part sequence (walk, pick up, walk, open, walk) from that one
reward; the stages are what options with goals are for.
"""

from __future__ import annotations

from typing import ClassVar

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from .layout import LAYOUT

_MOVES = ((0, -1), (1, 0), (0, 1), (-1, 0))  # north, east, south, west; y grows southward
PICKUP, OPEN = 4, 5


class KeyDoor(gym.Env):
    metadata: ClassVar[dict] = {"render_modes": ["ansi"], "render_fps": 8}

    def __init__(
        self, width: int = 11, height: int = 7, max_steps: int = 150, render_mode=None
    ) -> None:
        if width < 7 or height < 4 or max_steps < 1:
            raise ValueError("width must be at least 7, height at least 4, max_steps at least 1")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be one of {self.metadata['render_modes']}")
        self.width, self.height, self.max_steps = width, height, max_steps
        self.render_mode = render_mode
        self.wall_x = width // 2
        span = max(width, height) - 1
        low = np.array([-span] * 6 + [0] * 4 + [0] * 9, np.float32)
        high = np.array([span] * 6 + [width - 1, height - 1, 1, 1] + [1] * 9, np.float32)
        self.observation_space = spaces.Box(low, high, dtype=np.float32)
        self.action_space = spaces.Discrete(len(_MOVES) + 2)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        rows = np.arange(1, self.height - 1)
        left = [(x, y) for x in range(1, self.wall_x) for y in rows]
        right = [(x, y) for x in range(self.wall_x + 1, self.width - 1) for y in rows]
        agent, key = self.np_random.choice(len(left), size=2, replace=False)
        self.agent, self.key = np.array(left[agent]), np.array(left[key])
        self.goal = np.array(right[self.np_random.integers(len(right))])
        self.door = np.array([self.wall_x, self.np_random.choice(rows)])
        self.has_key, self.door_open, self.steps = False, False, 0
        return self._observe(), {"is_success": False}

    def step(self, action):
        if not self.action_space.contains(action):
            raise ValueError(f"action must be an integer in [0, 6), not {action!r}")
        action = int(action)
        if action < len(_MOVES):
            target = self.agent + _MOVES[action]
            if not self._blocked(*target):
                self.agent = target
        elif action == PICKUP and not self.has_key and (self.agent == self.key).all():
            self.has_key = True
        elif action == OPEN and self.has_key and np.abs(self.agent - self.door).sum() == 1:
            self.door_open = True
        self.steps += 1
        success = bool((self.agent == self.goal).all())
        truncated = not success and self.steps >= self.max_steps
        return self._observe(), float(success), success, truncated, {"is_success": success}

    def _blocked(self, x: int, y: int) -> bool:
        if x <= 0 or y <= 0 or x >= self.width - 1 or y >= self.height - 1:
            return True
        if x == self.wall_x:
            return not (self.door_open and y == self.door[1])
        return False

    def _observe(self) -> np.ndarray:
        out = np.empty(LAYOUT.size, np.float32)
        out[LAYOUT.key_delta] = 0 if self.has_key else self.key - self.agent
        out[LAYOUT.door_delta] = self.door - self.agent
        out[LAYOUT.goal_delta] = self.goal - self.agent
        out[LAYOUT.position] = self.agent
        out[LAYOUT.has_key] = self.has_key
        out[LAYOUT.door_open] = self.door_open
        x, y = self.agent
        view = [self._blocked(x + dx, y + dy) for dy in (-1, 0, 1) for dx in (-1, 0, 1)]
        out[LAYOUT.view] = view
        return out

    def render(self):
        if self.render_mode != "ansi":
            return None
        grid = [
            ["#" if self._blocked(x, y) else " " for x in range(self.width)]
            for y in range(self.height)
        ]
        dx, dy = self.door
        grid[dy][dx] = "/" if self.door_open else "D"
        grid[self.goal[1]][self.goal[0]] = "G"
        if not self.has_key:
            grid[self.key[1]][self.key[0]] = "k"
        grid[self.agent[1]][self.agent[0]] = "A"
        status = "key held" if self.has_key else "no key"
        header = f"KeyDoor  step {self.steps}/{self.max_steps}  {status}"
        return "\n".join([header, *("".join(row) for row in grid)]) + "\n"
