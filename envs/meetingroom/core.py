"""The batched MeetingRoom state machine shared by the single and the vector environment.

Environment i draws its worlds from its own generator, in reset order, so N single
environments and one batch of N step identically from the same seeds. Worlds for the
next reset are generated ahead in bulk (`prefetch`), which keeps resets off the step
path without changing what any environment draws.
"""

from __future__ import annotations

import numpy as np
from gymnasium import spaces

from .world import (
    MOVE_X,
    MOVE_Y,
    NEXT,
    PREV,
    Config,
    Worlds,
    draw_plans,
    fixed_plans,
    generate,
)

VIEW_RADIUS = 3
_VIEW = 2 * VIEW_RADIUS + 1
_DY, _DX = (a.ravel() for a in np.mgrid[0:_VIEW, 0:_VIEW])
SUCCESS_REWARD = 1.0
DISTANCE_SCALE = 0.01
FLOOR_REWARD = 0.2
BUILDING_REWARD = 0.5


def observation_space(config: Config) -> spaces.Box:
    height, width = config.floor_shape
    # at least 1, so a single building or floor still gives a proper interval
    b, f = max(config.n_buildings - 1, 1), max(config.n_floors - 1, 1)
    high = np.array(
        [b, f, width - 1, height - 1, width - 1, height - 1, width - 1, height - 1, f]
        + [1] * _VIEW**2,
        np.float32,
    )
    low = -high
    low[8:] = 0
    return spaces.Box(low, high, dtype=np.float32)


class MeetingRoomBatch:
    def __init__(self, config: Config, count: int, prefetch: bool = True) -> None:
        self.config = config
        self.count = count
        self.prefetch = prefetch
        self.generators: list[np.random.Generator] = [np.random.default_rng() for _ in range(count)]
        self.plans: list[np.ndarray | None] = [None] * count
        self.worlds: Worlds | None = None
        self.pending: Worlds | None = None
        self.stale = np.ones(count, bool)
        self.position = np.zeros((count, 4), np.int64)  # building, floor, x, y
        self.steps = np.zeros(count, np.int64)
        height, width = config.floor_shape
        shape = (count, config.n_buildings, config.n_floors)
        self.padded = np.ones((*shape, height + 2 * VIEW_RADIUS, width + 2 * VIEW_RADIUS), bool)
        self._rows = np.arange(count)
        self._window = (_DY * self.padded.shape[-1] + _DX)[None, :]  # offsets within a floor

    # --- worlds -----------------------------------------------------------------------

    def seed(self, generators: list[np.random.Generator]) -> None:
        self.generators = list(generators)
        self.plans = [None] * self.count
        self.stale[:] = True
        self.pending = None

    def _draw(self, rows: np.ndarray) -> Worlds:
        """Fresh worlds for `rows`, each from its own generator."""
        config = self.config
        if not config.walls_fixed:
            uniforms = np.stack(
                [
                    self.generators[i].random(config.plan_draws + config.placement_draws)
                    for i in rows
                ]
            )
            return generate(config, uniforms)
        for i in rows:
            if self.plans[i] is None:
                single = Config(config.n_buildings, 1, config.floor_shape)
                draws = self.generators[i].random(single.plan_draws)[None]
                self.plans[i] = fixed_plans(config, draws)[0]
        placement = np.stack([self.generators[i].random(config.placement_draws) for i in rows])
        return generate(config, placement, np.stack([self.plans[i] for i in rows]))

    def _next_worlds(self, rows: np.ndarray) -> Worlds:
        if not self.prefetch:
            return self._draw(rows)
        if self.pending is None:
            self.pending = self._draw(self._rows)
            self.stale[:] = False
        needed = rows[self.stale[rows]]
        if len(needed):
            refill = np.flatnonzero(self.stale)
            self.pending.put(refill, self._draw(refill))
            self.stale[refill] = False
        worlds = self.pending.take(rows)
        self.stale[rows] = True
        if self.stale.sum() * 4 >= self.count:  # refill in bulk, off the reset path
            refill = np.flatnonzero(self.stale)
            self.pending.put(refill, self._draw(refill))
            self.stale[refill] = False
        return worlds

    def reset_rows(self, rows: np.ndarray) -> None:
        if self.worlds is None and len(rows) != self.count:
            raise RuntimeError("reset every environment before resetting some of them")
        worlds = self._next_worlds(rows)
        if self.worlds is None:
            self.worlds = worlds
        else:
            self.worlds.put(rows, worlds)
        self.position[rows] = worlds.start
        self.steps[rows] = 0
        r = VIEW_RADIUS
        self.padded[rows, :, :, r:-r, r:-r] = worlds.walls

    # --- observing and stepping ---------------------------------------------------------

    def observe(self) -> np.ndarray:
        w, rows, position = self.worlds, self._rows, self.position
        b, f, x, y = position.T
        out = np.empty((self.count, 9 + _VIEW**2), np.float32)
        out[:, 0:4] = w.target - position
        out[:, 4:6] = w.elevator[rows, b] - position[:, 2:]
        out[:, 6:8] = w.entrance[rows, b] - position[:, 2:]
        out[:, 8] = f
        _, buildings, floors, rows_padded, cols_padded = self.padded.shape
        corner = ((rows * buildings + b) * floors + f) * rows_padded + y
        corner = corner * cols_padded + x  # the view's top-left cell, in the flat array
        out[:, 9:] = np.take(self.padded.reshape(-1), corner[:, None] + self._window)
        return out

    def transition(self, position: np.ndarray, actions: np.ndarray) -> np.ndarray:
        """Where each environment's action leads from `position` (n, 4), without moving it."""
        config, w, rows = self.config, self.worlds, self._rows
        height, width = config.floor_shape
        b, f, x, y = position.T
        nx = np.clip(x + MOVE_X[actions], 0, width - 1)
        ny = np.clip(y + MOVE_Y[actions], 0, height - 1)
        moved_off_map = (x + MOVE_X[actions] != nx) | (y + MOVE_Y[actions] != ny)
        blocked = moved_off_map | w.walls[rows, b, f, ny, nx]
        nx, ny = np.where(blocked, x, nx), np.where(blocked, y, ny)
        direction = np.where(actions == NEXT, 1, np.where(actions == PREV, -1, 0))
        on_elevator = (x == w.elevator[rows, b, 0]) & (y == w.elevator[rows, b, 1])
        nf = np.where(on_elevator, np.clip(f + direction, 0, config.n_floors - 1), f)
        on_entrance = (f == 0) & (x == w.entrance[rows, b, 0]) & (y == w.entrance[rows, b, 1])
        hop = on_entrance & (direction != 0)
        nb = np.where(hop, (b + direction) % config.n_buildings, b)
        nx = np.where(hop, w.entrance[rows, nb, 0], nx)
        ny = np.where(hop, w.entrance[rows, nb, 1], ny)
        return np.stack([nb, nf, nx, ny], axis=1)

    def shortest_path_actions(self) -> np.ndarray:
        """For each environment, an action that lowers the distance to the goal most."""
        rows = self._rows
        distances = []
        for action in range(6):
            b, f, x, y = self.transition(self.position, np.full(self.count, action)).T
            distances.append(self.worlds.distance[rows, b, f, y, x])
        return np.argmin(np.stack(distances, axis=1), axis=1)

    def step(self, actions: np.ndarray, active: np.ndarray) -> tuple[np.ndarray, ...]:
        """Advance the `active` rows; returns reward, terminated, truncated, success."""
        config, w, rows = self.config, self.worlds, self._rows
        before = self.position.copy()
        b, f, x, y = before.T
        after = self.transition(before, actions)
        after = np.where(active[:, None], after, before)
        self.position = after
        self.steps += active
        nb, nf, nx, ny = after.T
        reward = (w.distance[rows, b, f, y, x] - w.distance[rows, nb, nf, ny, nx]) * DISTANCE_SCALE
        reward = reward + FLOOR_REWARD * (self._floor_gap(nb, f) - self._floor_gap(nb, nf))
        reward = reward + BUILDING_REWARD * (self._building_gap(b) - self._building_gap(nb))
        success = self._at_goal(after) & active
        reward = np.where(active, reward + SUCCESS_REWARD * success, 0.0)
        truncated = active & ~success & (self.steps >= config.max_steps)
        return reward.astype(np.float64), success, truncated, success

    def _at_goal(self, position: np.ndarray) -> np.ndarray:
        w, rows, goal = self.worlds, self._rows, self.config.goal
        b, f, x, y = position.T
        if goal == "target":
            return (position == w.target).all(axis=1)
        if goal == "elevator":
            return (x == w.elevator[rows, b, 0]) & (y == w.elevator[rows, b, 1])
        return (f == 0) & (x == w.entrance[rows, b, 0]) & (y == w.entrance[rows, b, 1])

    def _floor_gap(self, building: np.ndarray, floor: np.ndarray) -> np.ndarray:
        goal = self.config.goal
        if goal == "elevator":
            return np.zeros_like(floor)
        if goal == "entrance":
            return floor
        tb, tf = self.worlds.target[:, 0], self.worlds.target[:, 1]
        return np.where(building == tb, np.abs(floor - tf), floor)

    def _building_gap(self, building: np.ndarray) -> np.ndarray:
        if self.config.goal != "target":
            return np.zeros_like(building)
        apart = np.abs(building - self.worlds.target[:, 0])
        return np.minimum(apart, self.config.n_buildings - apart)


__all__ = ["MeetingRoomBatch", "draw_plans", "observation_space"]
