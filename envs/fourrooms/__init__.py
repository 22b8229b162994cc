"""FourRooms: Sutton, Precup and Singh's 13×13 four-room gridworld (1999)."""

from nudge_dsl.environments import EnvironmentInfo, KeywordSpec

ACTIONS = ("north", "east", "south", "west")

ENVIRONMENT = EnvironmentInfo(
    name="fourrooms",
    actions=ACTIONS,
    valuation_module="nudge_dsl.envs.fourrooms.valuations",
    keywords=(KeywordSpec("max_steps", int, "the step at which an episode is truncated"),),
    gym_id="nudge/FourRooms-v0",
)

__all__ = ["ACTIONS", "ENVIRONMENT"]
