"""Importing this module registers the project's environments with gymnasium.

`gymnasium.make("nudge_dsl.envs.registration:nudge/MeetingRoom-v0")` imports it on demand.
"""

import gymnasium

if "nudge/MeetingRoom-v0" not in gymnasium.registry:
    gymnasium.register(
        "nudge/MeetingRoom-v0",
        entry_point="nudge_dsl.envs.meetingroom.env:MeetingRoom",
        vector_entry_point="nudge_dsl.envs.meetingroom.vector:MeetingRoomVector",
        disable_env_checker=False,
    )

if "nudge/FourRooms-v0" not in gymnasium.registry:
    gymnasium.register("nudge/FourRooms-v0", entry_point="nudge_dsl.envs.fourrooms.env:FourRooms")

if "nudge/KeyDoor-v0" not in gymnasium.registry:
    gymnasium.register("nudge/KeyDoor-v0", entry_point="nudge_dsl.envs.keydoor.env:KeyDoor")
