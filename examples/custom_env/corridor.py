"""Corridor: a tiny gymnasium environment of your own, used by `corridor.pl`.

The agent stands in a corridor of `length` cells; the goal waits at one end, chosen at
random. Moving onto the goal gives reward 1 and ends the episode.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
from gymnasium import spaces

AGENT, GOAL = "\x1b[1;32mA\x1b[0m", "\x1b[33mG\x1b[0m"  # ANSI colours: `nudge play` keeps them


class Corridor(gym.Env):
    action_names = ("left", "right")  # the rule file's action heads map to these names
    metadata = {"render_modes": ["ansi"]}  # noqa: RUF012

    def __init__(self, length: int = 8, max_steps: int = 50, render_mode: str | None = None):
        self.length, self.max_steps, self.render_mode = length, max_steps, render_mode
        self.action_space = spaces.Discrete(2)
        # observation: goal position − agent position, and the agent position
        self.observation_space = spaces.Box(
            np.array([-(length - 1), 0], np.float32), np.array([length - 1, length - 1], np.float32)
        )

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.goal = int(self.np_random.choice([0, self.length - 1]))
        self.position = int(self.np_random.integers(1, self.length - 1))
        self.steps = 0
        return self._observe(), {}

    def step(self, action):
        self.position = int(np.clip(self.position + (1 if action == 1 else -1), 0, self.length - 1))
        self.steps += 1
        success = self.position == self.goal
        return self._observe(), float(success), success, self.steps >= self.max_steps, {}

    def _observe(self):
        return np.array([self.goal - self.position, self.position], np.float32)

    def render(self):
        cells = [GOAL if i == self.goal else "." for i in range(self.length)]
        cells[self.position] = AGENT
        return "".join(cells)
