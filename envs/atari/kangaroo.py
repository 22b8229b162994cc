"""Kangaroo: the mother kangaroo climbs ladders from floor to floor to reach her child at
the top, punching the monkeys and the coconuts they throw (200 points each).

    :- env gym("ALE/Kangaroo-v5") with features = "nudge_dsl.envs.atari:Kangaroo".

Objects: `player`, `child`, `monkey1` … `monkey4`, `falling_coconut`, `thrown_coconut1`
… `thrown_coconut3`, `fruit1` … `fruit3`, `bell`, `ladder1` … `ladder6`, `platform1` …
`platform20` (or `obj1` … `obj40` in slot order). Floors are named `floor1` (the bottom)
to `floor4`. The names NUDGE's Kangaroo rule sets use are here; `on_floor`,
`monkey_close` and `coconut_above` serve ω-NUDGE's rule file.
"""

from __future__ import annotations

import re

from .geometry import objects, objects_at, truth
from .objects import ObjectSlots, layout_of

LAYOUT = layout_of("kangaroo")
GROUND = 172.0  # the bottom floor's top edge, where the player's feet rest
FLOOR_HEIGHT = 48.0  # pixels from one floor to the next
FLOORS = 4
CLOSE = 24.0  # pixels between centres that count as close by
FEET = 6.0  # pixels between feet and a platform's top that count as standing on it


class Kangaroo(ObjectSlots):
    """Kangaroo's objects; an episode succeeds at 200 points (one punch; random scores ~40)."""

    valuation_module = "nudge_dsl.envs.atari.kangaroo"
    success_score = 200.0


def _pair(obs, a, b, names):
    return objects(obs, LAYOUT, names[0], a), objects(obs, LAYOUT, names[1], b)


def _close(a, b):
    return truth(((a.cx - b.cx) ** 2 + (a.cy - b.cy) ** 2).sqrt() < CLOSE, a.present, b.present)


@objects_at(LAYOUT, 0, 1)
def on_ladder(obs, player, ladder, *, names):
    """`on_ladder(P, L)`: P stands in L's column, with its feet between L's ends."""
    p, ladder_ = _pair(obs, player, ladder, names)
    inside = ((p.cx - ladder_.cx).abs() < ladder_.width / 2 + 2) & (p.bottom >= ladder_.top)
    return truth(inside & (p.bottom <= ladder_.bottom + FEET), p.present, ladder_.present)


@objects_at(LAYOUT, 0, 1)
def left_of_ladder(obs, player, ladder, *, names):
    p, ladder_ = _pair(obs, player, ladder, names)
    return truth(p.cx < ladder_.cx, p.present, ladder_.present)


@objects_at(LAYOUT, 0, 1)
def right_of_ladder(obs, player, ladder, *, names):
    p, ladder_ = _pair(obs, player, ladder, names)
    return truth(p.cx > ladder_.cx, p.present, ladder_.present)


@objects_at(LAYOUT, 0, 1)
def on_pl_ladder(obs, ladder, platform, *, names):
    """`on_pl_ladder(L, PL)`: ladder L rises from platform PL."""
    ladder_, pl = _pair(obs, ladder, platform, names)
    return truth((ladder_.bottom - pl.top).abs() <= FEET, ladder_.present, pl.present)


@objects_at(LAYOUT, 0, 1)
def on_pl_player(obs, player, platform, *, names):
    """`on_pl_player(P, PL)`: P stands on platform PL (or climbs from it)."""
    p, pl = _pair(obs, player, platform, names)
    over = (p.cx >= pl.left) & (p.cx <= pl.right)
    height = pl.top - p.bottom
    return truth(over & (height >= -FEET) & (height < FLOOR_HEIGHT - FEET), p.present, pl.present)


@objects_at(LAYOUT, 0, 1)
def close_by_fruit(obs, player, fruit, *, names):
    return _close(*_pair(obs, player, fruit, names))


@objects_at(LAYOUT, 0, 1)
def close_by_monkey(obs, player, monkey, *, names):
    return _close(*_pair(obs, player, monkey, names))


monkey_close = close_by_monkey


@objects_at(LAYOUT, 0, 1)
def coconut_above(obs, player, coconut, *, names):
    """`coconut_above(P, C)`: coconut C falls or flies within 16 pixels of P's column, above it."""
    p, c = _pair(obs, player, coconut, names)
    return truth(((p.cx - c.cx).abs() < 16) & (c.cy < p.cy), p.present, c.present)


def _check_floors(names) -> str | None:
    problem = objects_at(LAYOUT, 0)(lambda: None).check_constants(names)
    bad = [name for name in names[1] if _floor_number(name) is None]
    if problem is None and bad:
        problem = f"`{bad[0]}` names no floor; write floor1 (the bottom) to floor{FLOORS}"
    return problem


def _floor_number(name: str) -> int | None:
    match = re.fullmatch(r"floor([1-9])", name)
    return int(match.group(1)) if match and int(match.group(1)) <= FLOORS else None


def on_floor(obs, player, floor, *, names):
    """`on_floor(P, F)`: P's feet are on floor F or climbing from it towards the next."""
    import torch

    p = objects(obs, LAYOUT, names[0], player)
    level = 1 + torch.floor((GROUND + FEET - p.bottom) / FLOOR_HEIGHT)
    wanted = torch.tensor([float(_floor_number(names[1][f]) or 0) for f in floor.tolist()])
    return truth(level == wanted, p.present)


on_floor.check_constants = _check_floors


def false_predicate(obs, player):
    return obs.new_zeros(obs.shape[0], player.shape[0])
