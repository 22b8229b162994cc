"""An object-centric observation of any MiniGrid env: the agent, then a fixed set of object
slots (keys, doors, balls, boxes, the goal) with positions, colours and states, then the
agent's 7×7 view of blocked cells and lava.

`ObjectView` is a `gymnasium.ObservationWrapper`: name it as the `features` of a MiniGrid
id, `:- env gym("MiniGrid-DoorKey-6x6-v0") with features = "nudge_dsl.envs.minigrid:ObjectView".`
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import gymnasium as gym
import minigrid  # noqa: F401  (registers the MiniGrid ids)
import numpy as np
from minigrid.core.constants import COLOR_NAMES, DIR_TO_VEC, OBJECT_TO_IDX

ACTIONS = ("left", "right", "forward", "pickup", "drop", "toggle", "done")
KINDS = ("key", "door", "ball", "box", "goal")
SLOTS = {"key": 2, "door": 4, "ball": 2, "box": 2, "goal": 1}  # objects seen per kind
CARRIED = ("key", "ball", "box")
FRONT = ("empty", "wall", "door", "key", "ball", "box", "goal", "lava")
COLOURS = tuple(COLOR_NAMES)  # MiniGrid's order: blue, green, grey, purple, red, yellow


@dataclass(frozen=True)
class SlotLayout:
    """The fields of one object slot, as offsets from the slot's start."""

    present = 0
    delta = slice(1, 3)  # object − agent, x and y, in cells
    colour = slice(3, 3 + len(COLOURS))  # one-hot
    open = 3 + len(COLOURS)  # a door: open
    locked = 4 + len(COLOURS)  # a door: locked
    same_room = 5 + len(COLOURS)  # reachable from the agent without passing a door
    adjacent = 6 + len(COLOURS)  # one step north, east, south or west of the agent
    facing = 7 + len(COLOURS)  # in the cell the agent faces
    at = 8 + len(COLOURS)  # in the agent's cell
    size = 9 + len(COLOURS)


SLOT = SlotLayout()


@dataclass(frozen=True)
class ObservationLayout:
    direction = slice(0, 4)  # one-hot: east, south, west, north (MiniGrid's 0–3)
    carrying = slice(4, 4 + len(CARRIED))  # one-hot kind of the carried object, if any
    carrying_colour = slice(7, 7 + len(COLOURS))
    front = slice(13, 13 + len(FRONT))  # one-hot kind of the cell ahead
    slots_start = 21
    slot_count = sum(SLOTS.values())
    view_start = slots_start + slot_count * SLOT.size
    view_blocked = slice(view_start, view_start + 49)  # the 7×7 partial view: 1 = blocked
    view_lava = slice(view_start + 49, view_start + 98)
    size = view_start + 98

    def slot(self, kind: str, index: int) -> int:
        """Where slot `index` of objects of `kind` starts."""
        before = sum(SLOTS[k] for k in KINDS[: KINDS.index(kind)])
        return self.slots_start + (before + index) * SLOT.size


LAYOUT = ObservationLayout()
_BLOCKING = {OBJECT_TO_IDX["wall"]}
_DOOR, _LAVA = OBJECT_TO_IDX["door"], OBJECT_TO_IDX["lava"]


class ObjectView(gym.ObservationWrapper):
    """MiniGrid's grid as objects: what the MiniGrid valuation library reads."""

    action_names = ACTIONS
    valuation_module = "nudge_dsl.envs.minigrid.valuations"

    def __init__(self, env: gym.Env):
        super().__init__(env)
        reach = max(env.unwrapped.width, env.unwrapped.height)
        low, high = np.zeros(LAYOUT.size, np.float32), np.ones(LAYOUT.size, np.float32)
        for start in range(LAYOUT.slots_start, LAYOUT.view_start, SLOT.size):
            low[start + SLOT.delta.start : start + SLOT.delta.stop] = -reach
            high[start + SLOT.delta.start : start + SLOT.delta.stop] = reach
        self.observation_space = gym.spaces.Box(low, high, dtype=np.float32)

    def observation(self, observation) -> np.ndarray:
        return encode(self.env.unwrapped, observation["image"])

    def render_text(self) -> str:
        """The grid as MiniGrid's letters, for `nudge play`."""
        return self.env.unwrapped.pprint_grid()


def encode(world, image: np.ndarray) -> np.ndarray:
    """The object-centric vector of one MiniGrid state (`world` is the unwrapped env)."""
    out = np.zeros(LAYOUT.size, np.float32)
    ax, ay = (int(v) for v in world.agent_pos)
    out[LAYOUT.direction.start + int(world.agent_dir)] = 1
    carried = world.carrying
    if carried is not None and carried.type in CARRIED:
        out[LAYOUT.carrying.start + CARRIED.index(carried.type)] = 1
        out[LAYOUT.carrying_colour.start + COLOURS.index(carried.color)] = 1
    fx, fy = ax + int(DIR_TO_VEC[world.agent_dir][0]), ay + int(DIR_TO_VEC[world.agent_dir][1])
    ahead = world.grid.get(fx, fy)
    front = "empty" if ahead is None or ahead.type == "floor" else ahead.type
    out[LAYOUT.front.start + (FRONT.index(front) if front in FRONT else 0)] = 1
    room = _room(world.grid, ax, ay)
    seen = dict.fromkeys(KINDS, 0)
    grid = world.grid
    for y in range(grid.height):
        for x in range(grid.width):
            thing = grid.get(x, y)
            if thing is None or thing.type not in SLOTS or seen[thing.type] >= SLOTS[thing.type]:
                continue
            start = LAYOUT.slot(thing.type, seen[thing.type])
            seen[thing.type] += 1
            distance = abs(x - ax) + abs(y - ay)
            out[start + SLOT.present] = 1
            out[start + SLOT.delta.start : start + SLOT.delta.stop] = (x - ax, y - ay)
            out[start + SLOT.colour.start + COLOURS.index(thing.color)] = 1
            if thing.type == "door":
                out[start + SLOT.open] = float(thing.is_open)
                out[start + SLOT.locked] = float(thing.is_locked)
                reached = any(_neighbour_in(room, x, y, grid))
            else:
                reached = room[y, x]
            out[start + SLOT.same_room] = float(reached)
            out[start + SLOT.adjacent] = float(distance == 1)
            out[start + SLOT.facing] = float((x, y) == (fx, fy))
            out[start + SLOT.at] = float(distance == 0)
    kinds, states = image[:, :, 0].T, image[:, :, 2].T  # MiniGrid's image is (x, y, channel)
    blocked = np.isin(kinds, list(_BLOCKING)) | ((kinds == _DOOR) & (states > 0))
    out[LAYOUT.view_blocked] = blocked.ravel()
    out[LAYOUT.view_lava] = (kinds == _LAVA).ravel()
    return out


def _room(grid, ax: int, ay: int) -> np.ndarray:
    """(height, width) bool: the cells reachable from the agent without crossing a wall or
    a door, open or not."""
    room = np.zeros((grid.height, grid.width), bool)
    room[ay, ax] = True
    frontier = deque([(ax, ay)])
    while frontier:
        x, y = frontier.popleft()
        for nx, ny in ((x + 1, y), (x - 1, y), (x, y + 1), (x, y - 1)):
            if not (0 <= nx < grid.width and 0 <= ny < grid.height) or room[ny, nx]:
                continue
            thing = grid.get(nx, ny)
            if thing is not None and thing.type in ("wall", "door"):
                continue
            room[ny, nx] = True
            frontier.append((nx, ny))
    return room


def _neighbour_in(room: np.ndarray, x: int, y: int, grid):
    for nx, ny in ((x + 1, y), (x - 1, y), (x, y + 1), (x, y - 1)):
        if 0 <= nx < grid.width and 0 <= ny < grid.height:
            yield bool(room[ny, nx])
