"""MeetingRoom: FourRooms extended with floors joined by an elevator and buildings joined
by ground-floor entrances (thesis chapter 4.1)."""

from nudge_dsl.environments import EnvironmentInfo, KeywordSpec

from .actions import ACTIONS


def _probe(keywords: dict, seed: int):
    from .probe import grid_probe  # imported on use: the checker reads ENVIRONMENT cheaply

    return grid_probe(keywords, seed)


ENVIRONMENT = EnvironmentInfo(
    name="meetingroom",
    actions=ACTIONS,
    valuation_module="nudge_dsl.envs.meetingroom.valuations",
    keywords=(
        KeywordSpec("n_buildings", int, "the number of buildings, at least 1"),
        KeywordSpec("n_floors", int, "the number of floors per building, at least 1"),
        KeywordSpec("floor_shape", tuple, "the floor size as a list, e.g. `[11, 11]`"),
        KeywordSpec("max_steps", int, "the step at which an episode is truncated"),
        KeywordSpec("goal", str, 'the success cell: `"target"`, `"elevator"` or `"entrance"`'),
        KeywordSpec("walls_fixed", bool, "keep one floor plan per building for all episodes"),
    ),
    gym_id="nudge/MeetingRoom-v0",
    probe=_probe,
)

__all__ = ["ACTIONS", "ENVIRONMENT"]
