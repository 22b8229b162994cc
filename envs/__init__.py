"""Environments and their valuation libraries (installed as `nudge_dsl.envs`).

Importing this package is cheap: the checker reads each environment's `ENVIRONMENT`
without gymnasium. `import nudge_dsl.envs.registration` registers `nudge/MeetingRoom-v0`
and `nudge/FourRooms-v0` with gymnasium, for `gymnasium.make` and `gymnasium.make_vec`.
"""
