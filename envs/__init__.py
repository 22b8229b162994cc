"""Environments and their valuation libraries (installed as `nudge_dsl.envs`).

Importing this package registers `nudge/MeetingRoom-v0` and `nudge/FourRooms-v0` with
gymnasium, for `gymnasium.make` and `gymnasium.make_vec`.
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
