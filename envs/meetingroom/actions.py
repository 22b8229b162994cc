"""MeetingRoom's primitive actions, in the order of its `Discrete(6)` action space."""

ACTIONS = ("north", "east", "south", "west", "next", "prev")
