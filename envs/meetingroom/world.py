"""MeetingRoom worlds, generated for many environments at once in numpy.

A reset consumes a fixed block of uniforms from the environment's own generator
(`uniforms_per_reset`), and every choice is derived from it vectorised, so one
environment and a batch of them draw identical worlds from identical seeds.

Floors are Sutton's four rooms: a full vertical wall at x = v, a west half-wall at
y = h0 and an east half-wall at y = h1, with four doorways joining the rooms NW, NE,
SE, SW into a ring. Every room is an obstacle-free rectangle, so the shortest path
between two cells is the Manhattan distance inside a room and through doorways between
rooms: distance maps are computed in closed form for every floor and every resetting
environment together (tests check them against breadth-first search).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

UNREACHABLE = 10_000
NORTH, EAST, SOUTH, WEST, NEXT, PREV = range(6)
MOVE_X = np.array([0, 1, 0, -1, 0, 0])
MOVE_Y = np.array([-1, 0, 1, 0, 0, 0])
GOALS = ("target", "elevator", "entrance")
_PLAN_DRAWS = 7  # v, h0, h1 and the four doorways


@dataclass(frozen=True)
class Config:
    n_buildings: int = 4
    n_floors: int = 4
    floor_shape: tuple[int, int] = (11, 11)  # (height, width)
    max_steps: int = 100
    goal: str = "target"
    walls_fixed: bool = False

    def __post_init__(self) -> None:
        height, width = self.floor_shape
        problems = []
        if self.n_buildings < 1 or self.n_floors < 1:
            problems.append("n_buildings and n_floors must be at least 1")
        if height < 5 or width < 5:
            problems.append("floor_shape must be at least (5, 5) for four rooms")
        if self.max_steps < 1:
            problems.append("max_steps must be at least 1")
        if self.goal not in GOALS:
            problems.append(f"goal must be one of {', '.join(GOALS)}, not {self.goal!r}")
        if problems:
            raise ValueError("; ".join(problems))

    @property
    def plan_draws(self) -> int:
        return _PLAN_DRAWS * self.n_buildings * self.n_floors

    @property
    def placement_draws(self) -> int:
        return 3 * self.n_buildings + 2  # elevator, entrance side and slot; start, target


@dataclass
class Worlds:
    """Everything fixed for an episode, for n environments (leading axis)."""

    plans: np.ndarray  # (n, B, F, 7) int: v, h0, h1, door_up_y, door_low_y, door_w_x, door_e_x
    walls: np.ndarray  # (n, B, F, H, W) bool, entrance opened on floor 0
    elevator: np.ndarray  # (n, B, 2) x, y
    entrance: np.ndarray  # (n, B, 2) x, y on the outer wall of floor 0
    start: np.ndarray  # (n, 4) building, floor, x, y
    target: np.ndarray  # (n, 4)
    distance: np.ndarray  # (n, B, F, H, W) int32 steps to the goal cell

    def take(self, rows: np.ndarray) -> Worlds:
        return Worlds(*(getattr(self, f)[rows] for f in self.__dataclass_fields__))

    def put(self, rows: np.ndarray, other: Worlds) -> None:
        for name in self.__dataclass_fields__:
            getattr(self, name)[rows] = getattr(other, name)


def draw_plans(config: Config, uniforms: np.ndarray) -> np.ndarray:
    """Floor plans from uniforms of shape (n, plan_draws) → (n, B, F, 7)."""
    height, width = config.floor_shape
    u = uniforms.reshape(len(uniforms), config.n_buildings, config.n_floors, _PLAN_DRAWS)
    v = _pick(u[..., 0], 2, width - 3)
    h0 = _pick(u[..., 1], 2, height - 3)
    h1 = _pick(u[..., 2], 2, height - 3)
    door_up = _pick(u[..., 3], 1, np.minimum(h0, h1) - 1)
    door_low = _pick(u[..., 4], np.maximum(h0, h1) + 1, height - 2)
    door_w = _pick(u[..., 5], 1, v - 1)
    door_e = _pick(u[..., 6], v + 1, width - 2)
    return np.stack([v, h0, h1, door_up, door_low, door_w, door_e], axis=-1)


def _pick(u: np.ndarray, low, high) -> np.ndarray:
    """An integer uniformly in [low, high] from a uniform in [0, 1)."""
    return (low + np.floor(u * (np.asarray(high) - low + 1))).astype(np.int16)


def fixed_plans(config: Config, uniforms: np.ndarray) -> np.ndarray:
    """`walls_fixed`: one plan per building, repeated on all of its floors."""
    single = Config(config.n_buildings, 1, config.floor_shape)
    plans = draw_plans(single, uniforms[:, : single.plan_draws])
    return np.repeat(plans, config.n_floors, axis=2)


def doors(plans: np.ndarray) -> np.ndarray:
    """Doorway cells (…, 4, 2) as (x, y); door j joins room j and room j + 1 of the ring."""
    v, h0, h1, up, low, west, east = np.moveaxis(plans, -1, 0)
    xs = np.stack([v, east, v, west], axis=-1)
    ys = np.stack([up, h1, low, h0], axis=-1)
    return np.stack([xs, ys], axis=-1)


def memberships(plans: np.ndarray, shape: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
    """Per cell (…, H, W): the ring rooms it belongs to (two for a doorway), -1 for walls."""
    height, width = shape
    v, h0, h1 = (plans[..., i, None, None] for i in range(3))
    y = np.arange(height, dtype=np.int16)[:, None]
    x = np.arange(width, dtype=np.int16)[None, :]
    inside = (x >= 1) & (x <= width - 2) & (y >= 1) & (y <= height - 2)
    room = np.full(np.broadcast_shapes(v.shape, (height, width)), -1, np.int8)
    room[inside & (x < v) & (y < h0)] = 0
    room[inside & (x > v) & (y < h1)] = 1
    room[inside & (x > v) & (y > h1)] = 2
    room[inside & (x < v) & (y > h0)] = 3
    first, second = room.copy(), room.copy()
    door = doors(plans)
    for j in range(4):
        at = (x == door[..., j, 0, None, None]) & (y == door[..., j, 1, None, None])
        first[at] = j
        second[at] = (j + 1) % 4
    return first, second


def floor_distances(
    plans: np.ndarray,
    member: tuple[np.ndarray, np.ndarray],
    source: np.ndarray,
    source_member: tuple[np.ndarray, np.ndarray],
) -> np.ndarray:
    """Shortest within-floor distances (…, H, W) from `source` (…, 2) to every cell.

    The source reaches each door by Manhattan distance if the door borders its room, and
    otherwise around the ring of doors; a cell is reached directly if it shares a room
    with the source, else through the cheaper door of its own room(s).
    """
    height, width = member[0].shape[-2:]
    door = doors(plans)  # (…, 4, 2)
    sa, sb = source_member
    ring = np.arange(4, dtype=np.int8)

    def borders(room: np.ndarray) -> np.ndarray:  # door j joins rooms j and j + 1
        return (ring == room) | ((ring + 1) % 4 == room)

    borders_source = borders(sa[..., None]) | borders(sb[..., None])
    sx, sy = source[..., 0, None], source[..., 1, None]
    to_door = np.abs(door[..., 0] - sx) + np.abs(door[..., 1] - sy)
    to_door = np.where(borders_source & (sa[..., None] >= 0), to_door, UNREACHABLE)
    hop = np.abs(door - np.roll(door, -1, axis=-2)).sum(-1)  # door j → door j + 1
    for _ in range(2):  # two rounds settle a ring of four
        forward = np.roll(to_door + hop, 1, axis=-1)
        backward = np.roll(to_door, -1, axis=-1) + hop
        to_door = np.minimum(to_door, np.minimum(forward, backward))
    y = np.arange(height, dtype=np.int16)[:, None]
    x = np.arange(width, dtype=np.int16)[None, :]
    rooms = ring[:, None, None]
    ca, cb = member[0][..., None, :, :], member[1][..., None, :, :]  # (…, 1, H, W)
    borders_cell = (ca == rooms) | (ca == (rooms + 1) % 4) | (cb == rooms) | (cb == (rooms + 1) % 4)
    from_door = np.abs(door[..., 0, None, None] - x) + np.abs(door[..., 1, None, None] - y)
    through = np.where(borders_cell, to_door[..., None, None] + from_door, UNREACHABLE).min(-3)
    a, b = member
    sa_, sb_ = sa[..., None, None], sb[..., None, None]
    same_room = (a >= 0) & ((a == sa_) | (a == sb_) | (b == sa_) | (b == sb_))
    direct = np.abs(x - source[..., 0, None, None]) + np.abs(y - source[..., 1, None, None])
    best = np.where(same_room, np.minimum(direct, through), through)
    return np.where(a >= 0, best, UNREACHABLE)


def generate(config: Config, uniforms: np.ndarray, plans: np.ndarray | None = None) -> Worlds:
    """Worlds for n environments from uniforms (n, placement_draws [+ plan_draws])."""
    n = len(uniforms)
    height, width = config.floor_shape
    buildings, floors = config.n_buildings, config.n_floors
    if plans is None:
        plans, uniforms = (
            draw_plans(config, uniforms[:, : config.plan_draws]),
            uniforms[:, config.plan_draws :],
        )
    first, second = memberships(plans, config.floor_shape)  # (n, B, F, H, W)
    free = first >= 0
    u_elevator = uniforms[:, :buildings]
    u_side = uniforms[:, buildings : 2 * buildings]
    u_slot = uniforms[:, 2 * buildings : 3 * buildings]
    u_start, u_target = uniforms[:, 3 * buildings], uniforms[:, 3 * buildings + 1]

    # the elevator: a cell free on every floor of its building
    everywhere = free.all(axis=2).reshape(n, buildings, -1)
    cell = _nth_true(everywhere, u_elevator)
    elevator = np.stack([cell % width, cell // width], axis=-1)

    # the entrance: an outer-wall cell of floor 0 whose inward neighbour is free
    side = np.floor(u_side * 4).astype(np.int64)  # 0 north, 1 east, 2 south, 3 west
    ground = free[:, :, 0]  # (n, B, H, W)
    length = max(width, height) - 2
    padded = np.zeros((n, buildings, 4, length), bool)  # inward cells along each side
    padded[:, :, 0, : width - 2] = ground[:, :, 1, 1:-1]
    padded[:, :, 1, : height - 2] = ground[:, :, 1:-1, -2]
    padded[:, :, 2, : width - 2] = ground[:, :, -2, 1:-1]
    padded[:, :, 3, : height - 2] = ground[:, :, 1:-1, 1]
    options = np.take_along_axis(padded, side[..., None, None], axis=2)[:, :, 0]
    slot = 1 + _nth_true(options, u_slot)
    ex = np.choose(side, [slot, np.full_like(slot, width - 1), slot, np.zeros_like(slot)])
    ey = np.choose(side, [np.zeros_like(slot), slot, np.full_like(slot, height - 1), slot])
    entrance = np.stack([ex, ey], axis=-1)
    inward_x = np.clip(ex, 1, width - 2)
    inward_y = np.clip(ey, 1, height - 2)
    rows = np.arange(n)[:, None]
    cols = np.arange(buildings)[None, :]
    walls = ~free
    walls[rows, cols, 0, ey, ex] = False
    first[rows, cols, 0, ey, ex] = first[rows, cols, 0, inward_y, inward_x]
    second[rows, cols, 0, ey, ex] = second[rows, cols, 0, inward_y, inward_x]

    # start and target: distinct free interior cells over all buildings and floors
    cells = free.reshape(n, -1)
    start_index = _nth_true(cells, u_start)
    count = cells.sum(-1)
    target_rank = np.floor(u_target * (count - 1)).astype(np.int64)
    start_rank = np.cumsum(cells, -1)[np.arange(n), start_index] - 1
    target_rank = target_rank + (target_rank >= start_rank)
    target_index = _nth_true(cells, None, rank=target_rank)
    start = _unravel(start_index, (buildings, floors, height, width))
    target = _unravel(target_index, (buildings, floors, height, width))

    distance = goal_distances(config, plans, (first, second), elevator, entrance, target)
    distance = np.where(walls, UNREACHABLE, distance).astype(np.int32)
    return Worlds(plans, walls, elevator, entrance, start, target, distance)


def _nth_true(mask: np.ndarray, uniform: np.ndarray | None, rank: np.ndarray | None = None):
    """Index along the last axis of the rank-th True (rank = floor(u · count))."""
    count = mask.sum(-1)
    if rank is None:
        rank = np.floor(uniform * count).astype(np.int64)
    position = np.cumsum(mask, -1)
    return np.argmax(position > rank[..., None], axis=-1)


def _unravel(index: np.ndarray, shape: tuple[int, ...]) -> np.ndarray:
    """(building, floor, x, y) of a flat index into (B, F, H, W)."""
    building, floor, y, x = np.unravel_index(index, shape)
    return np.stack([building, floor, x, y], axis=-1)


def goal_distances(config, plans, member, elevator, entrance, target) -> np.ndarray:
    """Shortest-path distance from every (b, f, x, y) to the goal cell, (n, B, F, H, W)."""
    n = len(plans)
    buildings, floors = config.n_buildings, config.n_floors
    rows = np.arange(n)
    first, second = member
    floor_index = np.arange(floors)

    every_b = np.broadcast_to(np.arange(buildings)[None, :, None], (n, buildings, floors))
    every_f = np.broadcast_to(floor_index[None, None, :], (n, buildings, floors))
    elevator_cells = np.broadcast_to(elevator[:, :, None, :], (n, buildings, floors, 2))
    em = (
        first[
            rows[:, None, None], every_b, every_f, elevator_cells[..., 1], elevator_cells[..., 0]
        ],
        second[
            rows[:, None, None], every_b, every_f, elevator_cells[..., 1], elevator_cells[..., 0]
        ],
    )
    from_elevator = floor_distances(plans, member, elevator_cells, em).astype(np.int32)
    ground = plans[:, :, 0]
    ground_member = (first[:, :, 0], second[:, :, 0])
    nm = (
        first[rows[:, None], np.arange(buildings)[None], 0, entrance[..., 1], entrance[..., 0]],
        second[rows[:, None], np.arange(buildings)[None], 0, entrance[..., 1], entrance[..., 0]],
    )
    from_entrance = floor_distances(ground, ground_member, entrance, nm).astype(np.int32)
    if config.goal == "elevator":
        return from_elevator
    elevator_to_entrance = from_entrance[
        rows[:, None], np.arange(buildings)[None], elevator[..., 1], elevator[..., 0]
    ]
    climb = every_f  # floors to ride down to the ground
    to_own_entrance = np.where(
        (every_f == 0)[..., None, None],
        from_entrance[:, :, None],
        from_elevator + (climb + elevator_to_entrance[:, :, None])[..., None, None],
    )
    if config.goal == "entrance":
        return to_own_entrance
    tb, tf, tx, ty = target.T
    target_plan = plans[rows, tb, tf]
    target_member = (first[rows, tb, tf], second[rows, tb, tf])
    tm = (target_member[0][rows, ty, tx], target_member[1][rows, ty, tx])
    from_target = floor_distances(target_plan, target_member, np.stack([tx, ty], -1), tm)
    from_target = from_target.astype(np.int32)  # (n, H, W)
    elevator_t = elevator[rows, tb]
    elevator_to_target = from_target[rows, elevator_t[:, 1], elevator_t[:, 0]]
    entrance_t = entrance[rows, tb]
    entrance_to_target = np.where(
        tf == 0,
        from_target[rows, entrance_t[:, 1], entrance_t[:, 0]],
        from_elevator[rows, tb, 0, entrance_t[:, 1], entrance_t[:, 0]] + tf + elevator_to_target,
    )
    in_target_building = (
        from_elevator[rows, tb]
        + (np.abs(floor_index[None, :] - tf[:, None]) + elevator_to_target[:, None])[
            ..., None, None
        ]
    )  # (n, F, H, W)
    in_target_building[rows, tf] = from_target
    apart = np.abs(np.arange(buildings)[None, :] - tb[:, None])
    hops = np.minimum(apart, buildings - apart)  # entrance to entrance, either way round
    elsewhere = to_own_entrance + (hops + entrance_to_target[:, None])[:, :, None, None, None]
    result = elsewhere.copy()
    result[rows, tb] = in_target_building
    return result
