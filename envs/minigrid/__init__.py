"""MiniGrid out of the box (the `[minigrid]` extra): an object-centric observation of any
MiniGrid id and a valuation library over it.

    :- env gym("MiniGrid-DoorKey-6x6-v0") with features = "nudge_dsl.envs.minigrid:ObjectView".

Importing this package imports `minigrid`, which registers the MiniGrid ids.
"""

from .observation import ACTIONS, LAYOUT, ObjectView, encode

__all__ = ["ACTIONS", "LAYOUT", "ObjectView", "encode"]
