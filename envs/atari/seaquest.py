"""Seaquest: a submarine shoots sharks and enemy subs, rescues divers, and surfaces for air.

    :- env gym("ALE/Seaquest-v5") with features = "nudge_dsl.envs.atari:Seaquest".

Objects: `player`, `shark1` … `shark12`, `submarine1` … `submarine12`, `diver1` …
`diver4`, `enemy_missile1` … `enemy_missile4`, `surface_submarine`, `player_missile`,
`oxygen_bar`, `collected_diver1` … `collected_diver6` (or `obj1` … `obj42` in slot
order). The names NUDGE's Seaquest rule sets use are here; an "enemy" is a shark or a
submarine. `at_surface` and `has_diver` serve ω-NUDGE's rule file.
"""

from __future__ import annotations

from .geometry import objects, objects_at, truth
from .objects import ObjectSlots, layout_of

LAYOUT = layout_of("seaquest")
CLOSE = 40.0  # pixels between centres that count as close by
SAME_DEPTH = 6.0  # pixels between centres' heights that count as one depth
OXYGEN_LOW = 16.0  # the oxygen bar's width, in pixels, below which air runs low (full: 63)
SURFACE = 46.0  # the player's top edge when it is surfaced


class Seaquest(ObjectSlots):
    """Seaquest's objects; an episode succeeds at 200 points (a random agent scores ~60)."""

    valuation_module = "nudge_dsl.envs.atari.seaquest"
    success_score = 200.0


def _pair(obs, a, b, names):
    return objects(obs, LAYOUT, names[0], a), objects(obs, LAYOUT, names[1], b)


def _visible(obs, thing, *, names):
    return objects(obs, LAYOUT, names[0], thing).present


def _left_of(obs, player, other, *, names):
    p, o = _pair(obs, player, other, names)
    return truth(p.cx < o.cx, p.present, o.present)


def _right_of(obs, player, other, *, names):
    p, o = _pair(obs, player, other, names)
    return truth(p.cx > o.cx, p.present, o.present)


def _close_by(obs, player, other, *, names):
    p, o = _pair(obs, player, other, names)
    return truth(((p.cx - o.cx) ** 2 + (p.cy - o.cy) ** 2).sqrt() < CLOSE, p.present, o.present)


def _higher_than(obs, player, other, *, names):
    p, o = _pair(obs, player, other, names)
    return truth(p.cy < o.cy - SAME_DEPTH, p.present, o.present)


def _deeper_than(obs, player, other, *, names):
    p, o = _pair(obs, player, other, names)
    return truth(p.cy > o.cy + SAME_DEPTH, p.present, o.present)


def _same_depth(obs, player, other, *, names):
    p, o = _pair(obs, player, other, names)
    return truth((p.cy - o.cy).abs() <= SAME_DEPTH, p.present, o.present)


_one, _two = objects_at(LAYOUT, 0), objects_at(LAYOUT, 0, 1)
visible_enemy = visible_diver = visible_missile = _one(_visible)
left_of_enemy = left_of_diver = _two(_left_of)
right_of_enemy = right_of_diver = _two(_right_of)
close_by_enemy = close_by_diver = close_by_missile = _two(_close_by)
higher_than_enemy = higher_than_diver = _two(_higher_than)
deeper_than_enemy = deeper_than_diver = _two(_deeper_than)
same_depth_enemy = same_depth_diver = same_depth_missile = _two(_same_depth)


@objects_at(LAYOUT, 0)
def facing_left(obs, player, *, names):
    return truth(
        objects(obs, LAYOUT, names[0], player).facing < 0, _visible(obs, player, names=names)
    )


@objects_at(LAYOUT, 0)
def facing_right(obs, player, *, names):
    return truth(
        objects(obs, LAYOUT, names[0], player).facing > 0, _visible(obs, player, names=names)
    )


@objects_at(LAYOUT, 0)
def oxygen_low(obs, bar, *, names):
    """`oxygen_low(B)`: the oxygen bar B is under a quarter full (16 of 63 pixels). OCAtari
    removes the bar when the air is at 0, so an absent bar is empty: low, as in NUDGE."""
    b = objects(obs, LAYOUT, names[0], bar)
    return ((b.width < OXYGEN_LOW) | (b.present == 0)).to(obs.dtype)


@objects_at(LAYOUT, 0)
def at_surface(obs, player, *, names):
    p = objects(obs, LAYOUT, names[0], player)
    return truth(p.top <= SURFACE + 1, p.present)


@objects_at(LAYOUT, 0)
def has_diver(obs, player, *, names):
    """`has_diver(P)`: the submarine carries at least one rescued diver."""
    start = LAYOUT.start("CollectedDiver")
    return truth(obs[:, start : start + 1] > 0, _visible(obs, player, names=names))


def true_predicate(obs, player):
    return obs.new_ones(obs.shape[0], player.shape[0])


def false_predicate(obs, player):
    return obs.new_zeros(obs.shape[0], player.shape[0])
