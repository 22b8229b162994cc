"""The MeetingRoom grid probe: one world, the agent put on every free cell of every floor."""

from __future__ import annotations

import numpy as np

from nudge_dsl.environments import GridProbe

from .core import MeetingRoomBatch
from .world import Config


def grid_probe(keywords: dict, seed: int) -> GridProbe:
    config = Config(**{k: tuple(v) if k == "floor_shape" else v for k, v in keywords.items()})
    batch = MeetingRoomBatch(config, 1, prefetch=False)
    batch.seed([np.random.default_rng(seed)])
    batch.reset_rows(np.arange(1))
    worlds = batch.worlds
    titles, walls, cells, observations, landmarks = [], [], [], [], []
    tb, tf, tx, ty = (int(v) for v in worlds.target[0])
    for b in range(config.n_buildings):
        ex, ey = (int(v) for v in worlds.elevator[0, b])
        for f in range(config.n_floors):
            panel = len(titles)
            titles.append(f"building {b + 1}, floor {f + 1}")
            floor = worlds.walls[0, b, f]
            walls.append(floor)
            landmarks.append((panel, ey, ex, "E"))
            if f == 0:
                dx, dy = (int(v) for v in worlds.entrance[0, b])
                landmarks.append((panel, dy, dx, "D"))
            if (b, f) == (tb, tf):
                landmarks.append((panel, ty, tx, "T"))
            for y, x in zip(*np.nonzero(~floor), strict=True):
                batch.position[0] = (b, f, x, y)
                cells.append((panel, y, x))
                observations.append(batch.observe()[0].copy())
    return GridProbe(
        tuple(titles),
        np.stack(walls),
        np.array(cells, dtype=np.int64),
        np.stack(observations),
        tuple(landmarks),
    )
