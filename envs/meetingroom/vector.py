"""`MeetingRoomVector`: N MeetingRoom environments stepped together in numpy."""

from __future__ import annotations

from typing import ClassVar

import gymnasium as gym
import numpy as np
import torch
from gymnasium import spaces
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from .core import VIEW_RADIUS, MeetingRoomBatch, observation_space
from .world import Config, Worlds

WORLD_FIELDS = tuple(Worlds.__dataclass_fields__)


class MeetingRoomVector(VectorEnv):
    """Steps `num_envs` MeetingRooms at once. Autoreset is NEXT_STEP: the step after an
    episode ends resets that environment, ignores its action and returns reward 0.
    Reset with `seed=s` seeds environment i with `s + i`, as N `MeetingRoom`s seeded so."""

    metadata: ClassVar[dict] = {"render_modes": [], "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(
        self,
        num_envs: int,
        n_buildings: int = 4,
        n_floors: int = 4,
        floor_shape: tuple[int, int] = (11, 11),
        max_steps: int = 100,
        goal: str = "target",
        walls_fixed: bool = False,
    ) -> None:
        self.config = Config(
            n_buildings, n_floors, tuple(floor_shape), max_steps, goal, walls_fixed
        )
        self.num_envs = num_envs
        self.single_observation_space = observation_space(self.config)
        self.single_action_space = spaces.Discrete(6)
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)
        self._batch = MeetingRoomBatch(self.config, num_envs)
        self._autoreset = np.zeros(num_envs, bool)
        self._seeded = False
        self._everyone = np.arange(num_envs)

    def reset(self, *, seed: int | list[int | None] | None = None, options: dict | None = None):
        if seed is not None or not self._seeded:
            seeds = (
                seed
                if isinstance(seed, list)
                else [None if seed is None else seed + i for i in range(self.num_envs)]
            )
            if len(seeds) != self.num_envs:
                raise ValueError(f"expected {self.num_envs} seeds, got {len(seeds)}")
            self._batch.seed([seeding.np_random(s)[0] for s in seeds])
            self._seeded = True
        self._batch.reset_rows(self._everyone)
        self._autoreset[:] = False
        return self._batch.observe(), self._info(np.zeros(self.num_envs, bool))

    def step(self, actions):
        actions = np.asarray(actions, dtype=np.int64)
        if actions.shape != (self.num_envs,) or ((actions < 0) | (actions >= 6)).any():
            raise ValueError(f"actions must be {self.num_envs} integers in [0, 6)")
        resetting = self._autoreset
        active = ~resetting
        reward, terminated, truncated, success = self._batch.step(actions, active)
        if resetting.any():
            self._batch.reset_rows(np.flatnonzero(resetting))
        self._autoreset = terminated | truncated
        return self._batch.observe(), reward, terminated, truncated, self._info(success)

    def _info(self, success: np.ndarray) -> dict:
        return {"is_success": success, "_is_success": np.ones(self.num_envs, bool)}

    @property
    def worlds(self):
        return self._batch.worlds

    def state_dict(self) -> dict:
        """Everything needed to continue exactly, as tensors and plain values."""
        batch = self._batch

        def tensors(worlds):
            if worlds is None:
                return None
            return {
                f: torch.from_numpy(np.ascontiguousarray(getattr(worlds, f))) for f in WORLD_FIELDS
            }

        return {
            "worlds": tensors(batch.worlds),
            "pending": tensors(batch.pending),
            "stale": torch.from_numpy(batch.stale.copy()),
            "position": torch.from_numpy(batch.position.copy()),
            "steps": torch.from_numpy(batch.steps.copy()),
            "autoreset": torch.from_numpy(self._autoreset.copy()),
            "generators": [g.bit_generator.state for g in batch.generators],
            "plans": [None if p is None else torch.from_numpy(p) for p in batch.plans],
        }

    def load_state_dict(self, state: dict) -> None:
        batch = self._batch

        def worlds(data):
            return None if data is None else Worlds(*(data[f].numpy().copy() for f in WORLD_FIELDS))

        batch.worlds, batch.pending = worlds(state["worlds"]), worlds(state["pending"])
        batch.stale = state["stale"].numpy().copy()
        batch.position = state["position"].numpy().copy()
        batch.steps = state["steps"].numpy().copy()
        self._autoreset = state["autoreset"].numpy().copy()
        generators = []
        for saved in state["generators"]:
            generator = np.random.Generator(np.random.PCG64())
            generator.bit_generator.state = saved
            generators.append(generator)
        batch.generators = generators
        batch.plans = [None if p is None else p.numpy().copy() for p in state["plans"]]
        r = VIEW_RADIUS
        batch.padded[:] = True
        batch.padded[:, :, :, r:-r, r:-r] = batch.worlds.walls
        self._seeded = True

    @property
    def position(self) -> np.ndarray:
        return self._batch.position.copy()


def make(num_envs: int, **kwargs) -> gym.vector.VectorEnv:
    return MeetingRoomVector(num_envs, **kwargs)
