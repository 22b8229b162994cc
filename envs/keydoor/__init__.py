"""KeyDoor: fetch a key, unlock a door, reach the goal; three stages, one sparse reward."""

from nudge_dsl.environments import EnvironmentInfo, KeywordSpec

ACTIONS = ("north", "east", "south", "west", "pickup", "open")

ENVIRONMENT = EnvironmentInfo(
    name="keydoor",
    actions=ACTIONS,
    valuation_module="nudge_dsl.envs.keydoor.valuations",
    keywords=(
        KeywordSpec("width", int, "cells across, walls included (at least 7)"),
        KeywordSpec("height", int, "cells down, walls included (at least 4)"),
        KeywordSpec("max_steps", int, "the step at which an episode is truncated"),
    ),
    gym_id="nudge/KeyDoor-v0",
)

__all__ = ["ACTIONS", "ENVIRONMENT"]
